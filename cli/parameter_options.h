#pragma once
// The parameter-set options of the commands that run many sets (`sweep`, `conform`):
// `--space LIST --weight LIST --time LIST --flow LIST` (a,b,c or start:stop:count) and
// `--preset NAME` (repeatable); core_cpu/sweep_plan.h's parameterSets turns them into sets.
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace facemote::cli {

// What each Effort parameter's poles mean, in Effort order, for the options' help.
inline constexpr std::array<const char*, 4> kEffortHelp{
    "-1 Indirect .. +1 Direct", "-1 Light .. +1 Strong", "-1 Sustained .. +1 Quick",
    "-1 Free .. +1 Bound"};

// Adds the four list options and --preset to `cmd`, filling `lists` (Effort order) and `presets`
// (which must outlive the parse).
void addParameterListOptions(CLI::App& cmd, std::array<std::optional<std::string>, 4>& lists,
                             std::vector<std::string>& presets);

}  // namespace facemote::cli
