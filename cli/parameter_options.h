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

// Adds the four list options and --preset to `cmd`, filling `lists` (Effort order) and `presets`
// (which must outlive the parse).
void addParameterListOptions(CLI::App& cmd, std::array<std::optional<std::string>, 4>& lists,
                             std::vector<std::string>& presets);

}  // namespace facemote::cli
