#pragma once
// Content hashes of outputs, as the manifests list them.
#include <string>
#include <string_view>

#include "core_cpu/clip.h"

namespace facemote {

// "xxh3-128:" and the 32 hex digits of XXH3-128 over `bytes`, as `xxhsum -H2` prints them.
std::string contentHash(std::string_view bytes);

// The same over a clip's content as read (a run's identity lists one per clip, docs/sweep.md):
// its header (version, name, fps, frames), values, mask bits and FAP 1/2 fields in a fixed binary
// form; not its dialect, which changes no output (the same clip with CRLF line ends or "5.0" for
// "5" hashes alike). Hashing its formatted text took W2's 16 clips 0.2-0.3 s on two threads.
std::string clipContentHash(const Clip& clip);

// The same over a file read in pieces: update() with each, then hash(); reset() starts again.
class ContentHasher {
 public:
  ContentHasher();
  ~ContentHasher();
  ContentHasher(const ContentHasher&) = delete;
  ContentHasher& operator=(const ContentHasher&) = delete;
  void update(std::string_view bytes);
  std::string hash() const;
  void reset();

 private:
  friend std::string clipContentHash(const Clip& clip);
  void* state_;  // XXH3_state_t
};

}  // namespace facemote
