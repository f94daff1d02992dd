#pragma once
// Content hashes of outputs, as the manifests list them.
#include <string>
#include <string_view>

namespace facemote {

// "xxh3-128:" and the 32 hex digits of XXH3-128 over `bytes`, as `xxhsum -H2` prints them.
std::string contentHash(std::string_view bytes);

// The same over a file read in pieces: update() with each, then hash().
class ContentHasher {
 public:
  ContentHasher();
  ~ContentHasher();
  ContentHasher(const ContentHasher&) = delete;
  ContentHasher& operator=(const ContentHasher&) = delete;
  void update(std::string_view bytes);
  std::string hash() const;

 private:
  void* state_;  // XXH3_state_t
};

}  // namespace facemote
