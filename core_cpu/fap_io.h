#pragma once
// Reading every FAP text dialect seen in the wild, and writing the one every reader accepts.
// docs/fap-format.md describes both.
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "core_cpu/clip.h"

namespace facemote {

// readFap refuses larger files (parseFap larger texts): the real clips are ~40 KB.
inline constexpr std::int64_t kMaxFapFileBytes = std::int64_t{1} << 30;
// The longest line read, '\n' not counted: far beyond the longest useful one (a value line of 77
// numbers is under 10 KB even with every number at kMaxFapTokenBytes), and what the reader
// buffers at most, so a file of one endless line is refused having read 128 KiB.
inline constexpr std::size_t kMaxFapLineBytes = 64 * 1024;
// The longest number (value, fps, count, frame number) and version read. The writer's longest
// is 40 (-FLT_MAX as an integer).
inline constexpr std::size_t kMaxFapTokenBytes = 128;
// The longest header name read (a path: PATH_MAX).
inline constexpr std::size_t kMaxFapNameBytes = 4096;

// Parses FAP text. `source` names the input in errors ("beg.fap:14: ..."). Throws InputError on
// any malformed input; never allocates more than the text can justify. Masked-out values are
// filled by holdMaskedOut().
Clip parseFap(std::string_view text, const std::string& source);
// Reads and parses a file line by line through a bounded buffer, with parseFap's parser: memory
// is the clip's, not the file's (limits: docs/fap-format.md). Throws InputError.
Clip readFap(const std::string& path);

// The portable dialect: one-token name, 68-entry masks, integer values rounded half away from
// zero, one mask line and one value line per frame, LF, no comments.
std::string formatFap(const Clip& clip);
// formatFap of a backend's output of `input` given by its values alone, `values` (frames x
// kFapCount, as Clip::values): every other part of an output is its input's (modifyClip). With
// `widened`, `values` were computed on maskEveryAffectedFrame(input) and the text is
// formatFap(widenMasks(input, output)) (core_cpu/mask_widening.h), made without the widened
// clip. Throws std::invalid_argument as formatFap does, or for `values` of another size.
std::string formatOutputFap(const Clip& input, std::span<const float> values, bool widened);
// A value as formatFap writes it: rounded half away from zero ("-0" never appears, so -0.4 gives
// +0). Exact in float: every rounded float is a float. Throws std::invalid_argument if not finite.
float fapFileValue(float value);

// Below this a float may have a fraction; from 2^23 on every float is an integer.
inline constexpr float kFractionalBelow = 8388608.0f;
// fapFileValue without its check (NaN and the infinities come back as they are), and without its
// conversions to double: exact for every finite float, cheap enough for every value of a dataset.
// Without a branch or a conversion, so that a loop of it vectorizes (a conversion to int may
// trap, and the compiler does not move one out of a branch).
static_assert(FLT_EVAL_METHOD == 0, "writtenValue's float arithmetic must round to float");
inline float writtenValue(float value) {
  const float magnitude = std::fabs(value);
  // Below 2^23, + 2^23 leaves no fraction bits: the nearest integer, ties to even, and the
  // difference from it is exact; a tie left below it (difference 0.5) goes up, away from zero.
  const float nearest = (magnitude + kFractionalBelow) - kFractionalBelow;
  const float up = static_cast<float>(magnitude - nearest >= 0.5f);
  // From 2^23 on (and NaN, the infinities) the value is its own: selected by bits, not a branch.
  const std::uint32_t fractional = 0u - static_cast<std::uint32_t>(magnitude < kFractionalBelow);
  const std::uint32_t rounded = (std::bit_cast<std::uint32_t>(nearest + up) & fractional) |
                                (std::bit_cast<std::uint32_t>(magnitude) & ~fractional);
  return std::copysign(std::bit_cast<float>(rounded), value) + 0.0f;  // + 0.0f: -0 as 0
}
// Writes formatFap(clip) to `path` atomically (temporary name in the same directory, then rename).
void writeFap(const Clip& clip, const std::string& path);

// Writes `content` to `path` via a temporary file and rename, so a reader never sees half a file.
void writeFileAtomic(const std::string& path, std::string_view content);

}  // namespace facemote
