#include "core_cpu/effort.h"

#include <cmath>

#include "core_cpu/error.h"

namespace facemote {

const std::array<Preset, 4>& presets() {
  static constexpr std::array<Preset, 4> kPresets{{
      {"neutral", {0.0f, 0.0f, 0.0f, 0.0f}},
      {"indirect-sustained", {-1.0f, 0.0f, -1.0f, 0.0f}},
      {"direct-strong", {0.5f, 1.0f, 0.0f, 0.0f}},
      {"free", {0.0f, 0.0f, 0.0f, -1.0f}},
  }};
  return kPresets;
}

Effort presetByName(std::string_view name) {
  std::string known;
  for (const Preset& p : presets()) {
    if (p.name == name) return p.effort;
    known += (known.empty() ? "" : ", ") + std::string(p.name);
  }
  throw InputError("unknown preset '" + std::string(name) + "'; expected one of: " + known);
}

void validate(const Effort& e, const std::string& what) {
  const std::array<std::pair<const char*, float>, 4> fields{
      {{"space", e.space}, {"weight", e.weight}, {"time", e.time}, {"flow", e.flow}}};
  for (auto [name, v] : fields) {
    if (!std::isfinite(v) || v < -1.0f || v > 1.0f) {
      throw InputError(what + ": " + name + " = " + std::to_string(v) + " is outside [-1, 1]");
    }
  }
}

}  // namespace facemote
