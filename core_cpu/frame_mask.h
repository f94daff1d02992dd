#pragma once
// One frame's mask as bits, and the --masks widen rule a frame at a time: the rule that the
// widened clip (widenMasks, core_cpu/mask_widening.h) and the FAP text (formatOutputFap) apply to
// written values, and the NumPy rows (OutputRows, core_cpu/dataset_layout.h) in one vector pass.
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core_cpu/clip.h"
#include "core_cpu/fap_table.h"

namespace facemote {

// FAP n is bit n - 1 of `low` (FAPs 1 to 64) or bit n - 65 of `high`.
struct FrameMask {
  std::uint64_t low = 0;
  std::uint64_t high = 0;

  bool has(int fap) const {
    return ((fap <= 64 ? low >> (fap - 1) : high >> (fap - 65)) & 1u) != 0;
  }
  // Sets FAP `fap`'s bit when `on` (without a branch on `on`).
  void set(int fap, bool on = true) {
    (fap <= 64 ? low : high) |= std::uint64_t{on} << ((fap - 1) % 64);
  }
  FrameMask operator|(FrameMask other) const { return {low | other.low, high | other.high}; }
  FrameMask operator&(FrameMask other) const { return {low & other.low, high & other.high}; }
};

// Frame `f`'s mask in `clip`.
inline FrameMask frameMask(const Clip& clip, int f) {
  const std::size_t first = Clip::index(f, 1);
  return {clip.mask.word(first), clip.mask.word(first + 64) & 0xFu};
}

// The affected FAPs' bits (FapInfo::affected).
FrameMask affectedMask();

// Bit k set where a[k] != b[k] (NaN differs from everything), for `count` <= 64 floats.
inline std::uint64_t differingBits(const float* a, const float* b, int count) {
  std::uint64_t bits = 0;
  int k = 0;
#if defined(__SSE2__)
  for (; k + 4 <= count; k += 4) {
    const __m128 differ = _mm_cmpneq_ps(_mm_loadu_ps(a + k), _mm_loadu_ps(b + k));
    bits |= static_cast<std::uint64_t>(_mm_movemask_ps(differ)) << k;
  }
#endif
  for (; k < count; ++k) bits |= static_cast<std::uint64_t>(a[k] != b[k]) << k;
  return bits;
}

// The FAPs whose values differ between two frames' kFapCount values (a frame's row of a Clip).
inline FrameMask differingValues(const float* a, const float* b) {
  return {differingBits(a, b, 64), differingBits(a + 64, b + 64, kFapCount - 64)};
}

// The rule, frame after frame of one output: an affected FAP is masked in where the input masks
// it in, where its written value differs from the input's (writtenValue, so a value that is not
// finite differs), and on the frame after such a run (the output has returned to the input
// there, so a holding player holds the input's value); every other FAP keeps the input's mask.
// widenMasks and the FAP text apply it through this class; OutputRows over a job's rows as one
// vectorized pass (faster there: core_cpu/dataset_layout.cpp).
class MaskWidening {
 public:
  // Frame after frame: `input` the input's mask of the frame, `differs` the FAPs whose written
  // values differ there (any bits; only the affected ones count).
  FrameMask next(FrameMask input, FrameMask differs) {
    differs = differs & affected_;
    const FrameMask in = input | differs | before_;
    before_ = differs;
    return in;
  }

 private:
  FrameMask affected_ = affectedMask();
  FrameMask before_;  // the affected FAPs that differed on the frame before
};

}  // namespace facemote
