#pragma once
// The four Effort parameters and the paper's Table 2 presets.
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace facemote {

// Each in [-1, 1]; the paper's sign convention (Table 2): Space -1 Indirect .. +1 Direct;
// Weight -1 Light .. +1 Strong; Time -1 Sustained .. +1 Quick; Flow -1 Free .. +1 Bound.
struct Effort {
  float space = 0.0f;
  float weight = 0.0f;
  float time = 0.0f;
  float flow = 0.0f;
  bool operator==(const Effort&) const = default;
  bool neutral() const { return space == 0 && weight == 0 && time == 0 && flow == 0; }
};

// The 8 Effort elements, two per parameter: the negative pole first.
enum Element : int {
  kIndirect = 0,
  kDirect,
  kLight,
  kStrong,
  kSustained,
  kQuick,
  kFree,
  kBound,
  kElementCount
};

// Names and values of the presets: neutral, indirect-sustained, direct-strong, free.
struct Preset {
  std::string_view name;
  Effort effort;
};
const std::array<Preset, 4>& presets();
// Throws InputError naming the known presets when `name` is not one.
Effort presetByName(std::string_view name);
// Throws InputError when a value is outside [-1, 1] or not a number; `what` names the source.
void validate(const Effort& effort, const std::string& what);
// One parameter value as given on the command line: a finite number in [-1, 1], surrounding
// blanks and one leading '+' allowed. Throws InputError naming `option` and the text: "is not a
// number" (also for "+-5", "nan", "inf"), "underflows" (1e-400: no double is that close to 0),
// "is outside [-1, 1]" (also 1e400).
double parseEffortValue(std::string_view text, std::string_view option);

}  // namespace facemote
