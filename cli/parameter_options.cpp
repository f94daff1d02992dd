#include "cli/parameter_options.h"

#include <CLI/CLI.hpp>

#include "core_cpu/sweep_plan.h"

namespace facemote::cli {

void addParameterListOptions(CLI::App& cmd, std::array<std::optional<std::string>, 4>& lists,
                             std::vector<std::string>& presets) {
  for (std::size_t p = 0; p < 4; ++p) {
    cmd.add_option(
        std::string(kSweepOptions[p]), lists[p],
        std::string("Values a,b,c or start:stop:count; ") + kEffortHelp[p] + "; default 0");
  }
  cmd.add_option("--preset", presets,
                 "Add a preset parameter set (repeatable, or a,b): neutral, indirect-sustained, "
                 "direct-strong, free")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->delimiter(',');
}

}  // namespace facemote::cli
