// `facemote info FILE...`: timing, dialect and per-FAP ranges of FAP files.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core_cpu/clip_summary.h"
#include "core_cpu/fap_io.h"

namespace facemote::cli {

void addInfoCommand(CLI::App& app) {
  auto files = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Show frames, fps, dialect and the animated FAPs (unit, min, max) of FAP files");
  cmd->add_option("files", *files, "FAP files")->required();
  cmd->callback([files] {
    for (size_t i = 0; i < files->size(); ++i) {
      const std::string& path = (*files)[i];
      // A bad file throws InputError: main prints it and exits 2 after the good ones shown.
      const std::string report = formatSummary(summarizeClip(readFap(path), path));
      std::printf("%s%s", i > 0 ? "\n" : "", report.c_str());
      std::fflush(stdout);
    }
  });
}

}  // namespace facemote::cli
