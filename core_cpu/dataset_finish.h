#pragma once
// `facemote dataset finish DIR`: the last step of a sharded run (docs/sweep.md, "Shards";
// docs/datasets.md, "Resume and shards").
#include <cstddef>
#include <string>

#include "core_cpu/npy_staging.h"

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
//
// `vouched`, from the unsharded run that wrote a NumPy dataset and finishes it in the same
// process: the (job, hash) pairs it wrote or its resume checked. When the staged journal lists
// every job once with exactly those pairs, its rows are not read and hashed again (they are the
// bytes hashed as they were written, synced before being listed); otherwise every job's rows are
// checked as without it.
FinishResult finishDataset(const std::string& dir, const JobHashTally* vouched = nullptr);

}  // namespace facemote
