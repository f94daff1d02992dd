#include "cli/parameter_options.h"

#include <CLI/CLI.hpp>

#include "core_cpu/sweep_plan.h"

namespace facemote::cli {

void addParameterListOptions(CLI::App& cmd, std::array<std::optional<std::string>, 4>& lists,
                             std::vector<std::string>& presets) {
  const std::array<const char*, 4> help{"-1 Indirect .. +1 Direct", "-1 Light .. +1 Strong",
                                        "-1 Sustained .. +1 Quick", "-1 Free .. +1 Bound"};
  for (std::size_t p = 0; p < 4; ++p) {
    cmd.add_option(std::string(kSweepOptions[p]), lists[p],
                   std::string("Values a,b,c or start:stop:count; ") + help[p] + "; default 0");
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
