#pragma once
// Portable random numbers for parameter designs (docs/datasets.md): integer hashes of counters,
// fixed bit for bit by this file alone, so a design is the same on every machine and compiler.
#include <cstdint>
#include <string_view>

namespace facemote {

// The golden-ratio increment of SplitMix64, 2^64 / phi rounded to odd.
inline constexpr std::uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ull;

// SplitMix64's output function (Stafford's "Mix13"): a bijection of 64-bit words.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// A counter-based stream: at(n) is output n (from 0) of SplitMix64 seeded with mix64(key),
// mix64(mix64(key) + (n + 1) * gamma) mod 2^64. Any value can be had without the ones before.
class CounterStream {
 public:
  constexpr explicit CounterStream(std::uint64_t key) : base_(mix64(key)) {}
  constexpr std::uint64_t at(std::uint64_t n) const {
    return mix64(base_ + (n + 1) * kGoldenGamma);
  }
  // The key of a sub-stream for `label`: the stream's value at that counter.
  constexpr CounterStream child(std::uint64_t label) const { return CounterStream(at(label)); }

 private:
  std::uint64_t base_;
};

// An unbiased integer in [0, bound), bound >= 1, from the values of `stream` at `counter`,
// `counter` + 1, ...: the first value r with r >= 2^64 mod bound gives r mod bound (the accepted
// values are a whole number of copies of [0, bound)). Advances `counter` past the values used.
constexpr std::uint64_t boundedDraw(const CounterStream& stream, std::uint64_t& counter,
                                    std::uint64_t bound) {
  const std::uint64_t threshold = (0 - bound) % bound;  // 2^64 mod bound
  for (;;) {
    const std::uint64_t r = stream.at(counter++);
    if (r >= threshold) return r % bound;
  }
}

// 64-bit FNV-1a over the bytes of `text` (offset basis 0xCBF29CE484222325, prime 0x100000001B3).
constexpr std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ull;
  }
  return h;
}

}  // namespace facemote
