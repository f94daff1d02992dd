#pragma once
// The in-memory FAP clip: frames x 68 float values, one mask bit per value, and the FAP 1/2
// fields of the frames that have them. About 281 bytes a frame (docs/fap-format.md, Memory).
#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core_cpu/fap_table.h"

namespace facemote {

// How the source file was written; reported by `facemote info`, never needed to write a file.
struct Dialect {
  int maskWidth = 68;           // 68, or 69 as Greta writes
  bool decimals = false;        // some value was written with a fractional part
  bool comments = false;        // '#' lines were present
  bool crlf = false;            // CRLF line endings
  bool trailingSpaces = false;  // mask/value lines end in a space
};

// The frame rates facemote accepts (docs/fap-format.md): the standard's rates and real capture
// lie far inside, and the bounds keep what every stage derives from fps bounded (Sustained's
// passes, the analysis window, the Free sine's phase step).
inline constexpr double kMinFps = 1;
inline constexpr double kMaxFps = 1000;
// Whether `fps` is in [kMinFps, kMaxFps] (false for NaN).
inline bool acceptedFps(double fps) {
  return fps >= kMinFps && fps <= kMaxFps;
}
// "from 1 to 1000", for messages.
std::string acceptedFpsText();
// "fps 1e+09 is not from 1 to 1000 (docs/fap-format.md)", for a rate acceptedFps refuses.
std::string refusedFpsText(double fps);

inline constexpr int kVisemeFields = 4;      // FAP 1: select1, select2, blend, def
inline constexpr int kExpressionFields = 6;  // FAP 2: select1, intensity1, select2, intensity2,
                                             //        init_face, def
using VisemeFields = std::array<float, kVisemeFields>;
using ExpressionFields = std::array<float, kExpressionFields>;

// Fields a masked-in FAP has on a value line: 4 for FAP 1, 6 for FAP 2, 1 for every other.
inline int fapFieldCount(int fap) {
  return fap == 1 ? kVisemeFields : fap == 2 ? kExpressionFields : 1;
}

// A growable array of bits: a mask takes 68 bits a frame instead of 68 bytes.
class BitArray {
 public:
  std::size_t size() const { return size_; }
  bool test(std::size_t i) const { return (words_[i / 64] >> (i % 64)) & 1u; }
  // Bits i to i + 63 (bit i lowest; bits past size() are 0), i < size(): a frame's mask a word
  // at a time.
  std::uint64_t word(std::size_t i) const {
    const std::size_t w = i / 64, shift = i % 64;
    std::uint64_t bits = words_[w] >> shift;
    if (shift != 0 && w + 1 < words_.size()) bits |= words_[w + 1] << (64 - shift);
    return bits;
  }
  // Sets bit i + k for each bit k of `bits` (i < size(); bits that would land past size() must
  // be 0): a frame's mask bits a word at a time.
  void setBits(std::size_t i, std::uint64_t bits) {
    const std::size_t w = i / 64, shift = i % 64;
    words_[w] |= bits << shift;
    if (shift != 0 && (bits >> (64 - shift)) != 0) words_[w + 1] |= bits >> (64 - shift);
  }
  void set(std::size_t i, bool on) {
    const std::uint64_t bit = std::uint64_t{1} << (i % 64);
    words_[i / 64] = on ? words_[i / 64] | bit : words_[i / 64] & ~bit;
  }
  // Keeps the first `n` bits (new ones 0).
  void resize(std::size_t n);
  void reserve(std::size_t n) { words_.reserve((n + 63) / 64); }
  // Bits past size() are always 0, so comparing the words compares the bits.
  bool operator==(const BitArray&) const = default;
  // The bits as words, bit i in words()[i / 64] (for hashing them a word at a time).
  const std::vector<std::uint64_t>& words() const { return words_; }

 private:
  std::vector<std::uint64_t> words_;
  std::size_t size_ = 0;
};

// Per-frame fields of FAP 1 or 2, stored only for the frames where they are not all 0: a clip
// has them on a few frames or none (they are only read where FAP 1/2 are masked in).
template <std::size_t N>
class SparseFields {
 public:
  using Fields = std::array<float, N>;
  // The frame's fields; all 0 for a frame never set.
  Fields at(int frame) const {
    const auto it = lowerBound(entries_, frame);
    return it != entries_.end() && it->first == frame ? it->second : Fields{};
  }
  // Appending in frame order costs O(1); an earlier frame O(entries).
  void set(int frame, const Fields& fields) {
    const bool zero = fields == Fields{};
    auto it = lowerBound(entries_, frame);
    if (it != entries_.end() && it->first == frame) {
      if (zero) {
        entries_.erase(it);
      } else {
        it->second = fields;
      }
    } else if (!zero) {
      entries_.insert(it, {frame, fields});
    }
  }
  // Drops the frames from `frames` on.
  void truncate(int frames) { entries_.erase(lowerBound(entries_, frames), entries_.end()); }
  // The last frame set + 1, 0 when none is (for checking a clip's consistency).
  int endFrame() const { return entries_.empty() ? 0 : entries_.back().first + 1; }
  // Equal when at() is equal on every frame (an all-0 set is never stored).
  bool operator==(const SparseFields&) const = default;
  // The frames set, ascending, each with its fields (none all 0).
  using Entries = std::vector<std::pair<int, Fields>>;
  const Entries& entries() const { return entries_; }

 private:
  // The first entry at or after `frame`; appending in frame order skips the search.
  template <typename E>
  static auto lowerBound(E& entries, int frame) {
    if (entries.empty() || entries.back().first < frame) return entries.end();
    return std::lower_bound(entries.begin(), entries.end(), frame,
                            [](const auto& entry, int f) { return entry.first < f; });
  }
  Entries entries_;  // by frame, ascending
};

struct Clip {
  std::string version = "2.1";
  std::string name = "facemote";  // header name; may contain spaces when read
  double fps = 25.0;
  int frames = 0;
  // values[f * kFapCount + (fap - 1)]. Index 0 and 1 (FAPs 1 and 2) are unused (0): their fields
  // live in visemes/expressions. A masked-out value holds the last masked-in value of its FAP (0
  // before the first one), as an MPEG-4 decoder shows it; see docs/algorithm.md.
  std::vector<float> values;
  BitArray mask;  // bit f * kFapCount + (fap - 1): FAP `fap` masked in on frame f
  SparseFields<kVisemeFields> visemes;          // FAP 1's fields; meaningful where masked in
  SparseFields<kExpressionFields> expressions;  // FAP 2's fields; meaningful where masked in
  Dialect dialect;

  float value(int frame, int fap) const { return values[index(frame, fap)]; }
  float& value(int frame, int fap) { return values[index(frame, fap)]; }
  bool masked(int frame, int fap) const { return mask.test(index(frame, fap)); }
  void setMasked(int frame, int fap, bool in) { mask.set(index(frame, fap), in); }
  VisemeFields viseme(int frame) const { return visemes.at(frame); }
  void setViseme(int frame, const VisemeFields& fields) { visemes.set(frame, fields); }
  ExpressionFields expression(int frame) const { return expressions.at(frame); }
  void setExpression(int frame, const ExpressionFields& fields) { expressions.set(frame, fields); }
  static size_t index(int frame, int fap) {
    return static_cast<size_t>(frame) * kFapCount + static_cast<size_t>(fap - 1);
  }
  // Sizes the clip for `n` frames: existing frames kept, new ones 0 and masked out.
  void resize(int n);
  // Room for `n` frames without reallocating (a parser's frame-by-frame growth stays exact).
  void reserve(int n);
};

// Fills masked-out values with the last masked-in value of the same FAP (0 before the first).
// The one place the meaning of a masked-out value is decided.
void holdMaskedOut(Clip& clip);

}  // namespace facemote
