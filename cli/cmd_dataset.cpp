// `facemote dataset finish DIR`: checks a (sharded) run's directory and marks it complete
// (docs/sweep.md, "Shards").
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "core_cpu/dataset_finish.h"

namespace facemote::cli {

void addDatasetCommand(CLI::App& app) {
  CLI::App* dataset =
      app.add_subcommand("dataset", "Work on the output directory of a sweep or augment");
  dataset->require_subcommand(1);
  auto dir = std::make_shared<std::string>();
  CLI::App* finish = dataset->add_subcommand(
      "finish",
      "Check that every job of the run in DIR is listed once and holds its hash (across all "
      "shards), then merge the shards' manifests and mark DIR complete (FAP files), or put the "
      "staged NumPy dataset in place, dataset.json last (--format npy)");
  finish->add_option("dir", *dir, "The run's output directory")->required();
  finish->callback([dir] {
    const FinishResult result = finishDataset(*dir);
    std::fprintf(stderr, "dataset finish: %s complete: %zu jobs from %zu shard%s\n", dir->c_str(),
                 result.jobs, result.shards, result.shards == 1 ? "" : "s");
  });
}

}  // namespace facemote::cli
