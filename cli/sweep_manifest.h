#pragma once
// DIR/manifest.jsonl of `facemote sweep`: one JSON line per output that is complete on disk
// (docs/sweep.md has the schema; cmd_sweep.cpp appends the lines a batch at a time).
#include <cstddef>
#include <string>
#include <string_view>

#include "core_cpu/content_hash.h"
#include "core_cpu/effort.h"

namespace facemote::cli {

// The shortest decimal that reads back as `value` as a float (0.1, not 0.10000000149...), as a
// double for JSON.
double shortestDecimal(float value);

using facemote::contentHash;  // core_cpu/content_hash.h

// One finished job.
struct ManifestEntry {
  std::size_t job = 0;  // index in the sweep's job order
  std::string clip;     // input path as given or found in a directory
  Effort effort;        // the parameters it ran with
  std::string output;   // path relative to DIR
  std::string hash;     // contentHash of the written file
  int frames = 0;
  std::string backend;  // the backend that computed it ("cpu", "vulkan"): hashes depend on it
};

// The entry's line: one JSON object and "\n".
std::string manifestLine(const ManifestEntry& entry);

}  // namespace facemote::cli
