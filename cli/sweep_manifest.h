#pragma once
// DIR/manifest.jsonl of `facemote sweep`: one JSON line per output that is complete on disk,
// appended and flushed as each lands (docs/sweep.md has the schema).
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>

#include "core_cpu/effort.h"

namespace facemote::cli {

// "xxh3-128:" and the 32 hex digits of XXH3-128 over `bytes`, as `xxhsum -H2` prints them.
std::string contentHash(std::string_view bytes);

// One finished job.
struct ManifestEntry {
  std::size_t job = 0;  // index in the sweep's job order
  std::string clip;     // input path as given or found in a directory
  Effort effort;        // the parameters it ran with
  std::string output;   // path relative to DIR
  std::string hash;     // contentHash of the written file
  int frames = 0;
};

// Appends entries to a manifest it creates; refuses one that already exists.
class ManifestWriter {
 public:
  // Creates `path` exclusively; throws std::runtime_error if it exists or cannot be created.
  explicit ManifestWriter(const std::string& path);
  // Writes one line and flushes it; throws std::runtime_error on an I/O error.
  void append(const ManifestEntry& entry);

 private:
  struct Close {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::string path_;
  std::unique_ptr<std::FILE, Close> file_;
};

}  // namespace facemote::cli
