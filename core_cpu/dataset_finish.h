#pragma once
// `facemote dataset finish DIR`: the last step of a sharded run (docs/sweep.md, "Shards").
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
// finish killed midway can be run again. Throws InputError naming the file and line, or the first
// missing job.
FinishResult finishDataset(const std::string& dir);

}  // namespace facemote
