#include "core_cpu/content_hash.h"

#include <xxhash.h>

#include <array>
#include <bit>
#include <cstdint>
#include <new>
#include <vector>

namespace facemote {
namespace {

std::string hexOf(XXH128_hash_t hash) {
  XXH128_canonical_t canonical;
  XXH128_canonicalFromHash(&canonical, hash);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string text = "xxh3-128:";
  for (unsigned char byte : canonical.digest) {
    text += kHex[byte >> 4];
    text += kHex[byte & 15];
  }
  return text;
}

}  // namespace

std::string contentHash(std::string_view bytes) {
  return hexOf(XXH3_128bits(bytes.data(), bytes.size()));
}

namespace {

// Adds `bytes` to `state`, preceded by their size: fields of any length never run together.
void addSized(XXH3_state_t* state, const void* bytes, std::uint64_t size) {
  XXH3_128bits_update(state, &size, sizeof size);
  XXH3_128bits_update(state, bytes, size);
}

// Their bytes are all value: no padding in a (frame, fields) entry.
static_assert(sizeof(std::pair<int, VisemeFields>) == sizeof(int) + sizeof(VisemeFields));
static_assert(sizeof(std::pair<int, ExpressionFields>) == sizeof(int) + sizeof(ExpressionFields));

template <typename T>
void addVector(XXH3_state_t* state, const std::vector<T>& items) {
  addSized(state, items.data(), items.size() * sizeof(T));
}

}  // namespace

std::string clipContentHash(const Clip& clip) {
  ContentHasher hasher;
  auto* state = static_cast<XXH3_state_t*>(hasher.state_);
  constexpr std::string_view kForm = "facemote clip 1";  // changes with the form below
  addSized(state, kForm.data(), kForm.size());
  addSized(state, clip.version.data(), clip.version.size());
  addSized(state, clip.name.data(), clip.name.size());
  const std::array<std::uint64_t, 2> header{std::bit_cast<std::uint64_t>(clip.fps),
                                            static_cast<std::uint64_t>(clip.frames)};
  addSized(state, header.data(), sizeof header);
  addVector(state, clip.values);
  addVector(state, clip.mask.words());
  addVector(state, clip.visemes.entries());
  addVector(state, clip.expressions.entries());
  return hasher.hash();
}

ContentHasher::ContentHasher() : state_(XXH3_createState()) {
  if (state_ == nullptr) throw std::bad_alloc();
  reset();
}

void ContentHasher::reset() {
  XXH3_128bits_reset(static_cast<XXH3_state_t*>(state_));
}

ContentHasher::~ContentHasher() {
  XXH3_freeState(static_cast<XXH3_state_t*>(state_));
}

void ContentHasher::update(std::string_view bytes) {
  XXH3_128bits_update(static_cast<XXH3_state_t*>(state_), bytes.data(), bytes.size());
}

std::string ContentHasher::hash() const {
  return hexOf(XXH3_128bits_digest(static_cast<const XXH3_state_t*>(state_)));
}

}  // namespace facemote
