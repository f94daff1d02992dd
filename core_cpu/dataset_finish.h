#pragma once
// `facemote dataset finish DIR`: the last step of a sharded run (docs/sweep.md, "Shards";
// docs/datasets.md, "Resume and shards").
#include <cstddef>
#include <string>

namespace facemote {

struct FinishResult {
  std::size_t jobs = 0;
  std::size_t shards = 1;
};

// Checks that DIR's run (run.json) is complete: every job listed exactly once across the
// shards' manifests (manifest.K-of-N.jsonl, all N of them), or in manifest.jsonl, every output
// distinct and holding its hash. Only then merges the shards' manifests into manifest.jsonl (shard
// 0's lines first), writes complete.json and removes the shards' manifests, each step atomic, so a
// finish killed midway can be run again. For a NumPy dataset (DIR/.dataset-staging, or a complete
// dataset.json) the same checks run on the staged journals, each job's rows of outputs.npy
// holding its hash, and then the staged arrays and dataset.json are put in place
// (publishStaging, core_cpu/npy_staging.h); a complete dataset is finished already. Throws
// InputError naming the file and line, or the first missing job.
FinishResult finishDataset(const std::string& dir);

}  // namespace facemote
