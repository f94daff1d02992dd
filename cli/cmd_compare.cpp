// `facemote compare A.fap B.fap`: per FAP the largest and mean difference and the frames where
// they differ. Exit 0 when the clips show the same values and masks on every frame, 1 when they
// differ, 2 for bad input (as cmp and diff do).
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "core_cpu/clip_compare.h"
#include "core_cpu/fap_io.h"

namespace facemote::cli {

void addCompareCommand(CLI::App& app) {
  auto files = std::make_shared<std::pair<std::string, std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Per FAP the largest and mean difference of two FAP files and where they differ "
      "(exit 0 same, 1 different, 2 bad input)");
  cmd->add_option("a", files->first, "First FAP file")->required();
  cmd->add_option("b", files->second, "Second FAP file")->required();
  cmd->callback([files] {
    const ClipDifference d = compareClipValues(readFap(files->first), readFap(files->second));
    std::fputs(formatDifference(d, files->first, files->second).c_str(), stdout);
    std::fflush(stdout);
    if (!d.same()) throw ClipsDiffer{};
  });
}

}  // namespace facemote::cli
