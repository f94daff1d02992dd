#include "core_cpu/effort.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "core_cpu/error.h"
#include "core_cpu/text_format.h"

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
      throw InputError(what + ": " + name + " = " + numberText(v) + " is outside [-1, 1]");
    }
  }
}

namespace {

std::string_view trimBlanks(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// from_chars reports overflow and underflow alike; strtod's result tells them apart (HUGE_VAL,
// or 0 or a subnormal). `digits` is a whole number that from_chars found out of range.
bool underflows(std::string_view digits) {
  const std::string text(digits);
  errno = 0;
  const double v = std::strtod(text.c_str(), nullptr);
  return errno == ERANGE && std::fabs(v) < 1;
}

}  // namespace

double parseEffortValue(std::string_view item, std::string_view option) {
  const std::string_view text = trimBlanks(item);
  const auto fail = [&](const char* why) {
    return InputError(std::string(option) + ": '" + std::string(text) + "' " + why);
  };
  const bool plus = !text.empty() && text.front() == '+';
  const std::string_view digits = plus ? text.substr(1) : text;  // from_chars takes no '+'
  if (digits.empty() || (plus && digits.front() == '-')) throw fail("is not a number");  // "+-5"
  double value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  const bool whole = end == digits.data() + digits.size();
  if (ec == std::errc::result_out_of_range && whole) {
    throw fail(underflows(digits) ? "underflows: no double is that close to 0 (write 0)"
                                  : "is outside [-1, 1]");
  }
  if (ec != std::errc() || !whole || !std::isfinite(value)) throw fail("is not a number");
  if (value < -1 || value > 1) throw fail("is outside [-1, 1]");
  return value;
}

}  // namespace facemote
