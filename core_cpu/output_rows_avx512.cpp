#include "core_cpu/output_rows_avx512.h"

#include <bit>
#include <cstdint>
#include <stdexcept>

#include "core_cpu/fap_io.h"
#include "core_cpu/frame_mask.h"
#include "core_cpu/mask_widening.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace facemote {

#if defined(__x86_64__)

bool haveAvx512Rows() {
  static const bool have = __builtin_cpu_supports("avx512f");
  return have;
}

namespace {

// Where each register's affected FAPs go in a row: register q holds FAPs 16q+1 .. 16q+16.
struct Lanes {
  std::uint16_t affected[4];
  std::uint16_t stored[4];  // the low popcount(affected[q]) lanes: what compress leaves
  int column[4];            // the row column of register q's first affected FAP
  int columns;
};

Lanes lanesOf(std::uint64_t affected) {
  if (affectedMask().high != 0) throw std::logic_error("an affected FAP above 64");
  Lanes lanes{};
  for (int q = 0; q < 4; ++q) {
    lanes.affected[q] = static_cast<std::uint16_t>(affected >> (16 * q));
    const int n = std::popcount(lanes.affected[q]);
    lanes.stored[q] = static_cast<std::uint16_t>((1u << n) - 1);
    lanes.column[q] = lanes.columns;
    lanes.columns += n;
  }
  return lanes;
}

// writtenValue of 16 values, step for step: the nearest integer (ties to even) below 2^23, a tie
// left below it moved up, the rest as they are, the sign put back, -0 as 0.
__attribute__((target("avx512f"))) __m512 written16(__m512i bits) {
  const __m512 big = _mm512_set1_ps(kFractionalBelow);
  const __m512i sign = _mm512_set1_epi32(static_cast<int>(0x80000000u));
  // and, not andnot: GCC 12's andnot reads an undefined register (-Wmaybe-uninitialized).
  const __m512 magnitude =
      _mm512_castsi512_ps(_mm512_and_si512(bits, _mm512_set1_epi32(0x7fffffff)));
  const __m512 nearest = _mm512_sub_ps(_mm512_add_ps(magnitude, big), big);
  const __mmask16 up =
      _mm512_cmp_ps_mask(_mm512_sub_ps(magnitude, nearest), _mm512_set1_ps(0.5f), _CMP_GE_OQ);
  const __m512 rounded = _mm512_mask_add_ps(nearest, up, nearest, _mm512_set1_ps(1.0f));
  const __mmask16 fractional = _mm512_cmp_ps_mask(magnitude, big, _CMP_LT_OQ);
  const __m512 kept = _mm512_mask_mov_ps(magnitude, fractional, rounded);
  const __m512i signed_ = _mm512_or_si512(_mm512_castps_si512(kept), _mm512_and_si512(bits, sign));
  return _mm512_add_ps(_mm512_castsi512_ps(signed_), _mm512_setzero_ps());
}

}  // namespace

__attribute__((target("avx512f"))) bool makeRowsAvx512(const Clip* input, const Clip& out,
                                                       float* rows) {
  static const Lanes lanes = lanesOf(affectedMask().low);
  const __m512i exponent = _mm512_set1_epi32(0x7f800000);
  __m512 before[4];            // the row before, as made (0 before the first: nothing held yet)
  __mmask16 differed[4] = {};  // the FAPs that differed from the input on the frame before
  __mmask16 special = 0;       // affected values that are not finite
  for (__m512& b : before) b = _mm512_setzero_ps();
  for (int f = 0; f < out.frames; ++f) {
    const float* values = &out.values[Clip::index(f, 1)];
    float* row = rows + static_cast<std::size_t>(f) * static_cast<std::size_t>(lanes.columns);
    const std::uint64_t masked = input ? frameMask(*input, f).low : 0;
    for (int q = 0; q < 4; ++q) {
      const __m512i bits = _mm512_loadu_si512(values + 16 * q);
      special |= _mm512_mask_cmpeq_epi32_mask(lanes.affected[q], _mm512_and_si512(bits, exponent),
                                              exponent);
      __m512 v = written16(bits);
      if (input != nullptr) {  // MaskWidening's rule, as OutputRows::widen applies it
        const __m512 in = _mm512_loadu_ps(&input->values[Clip::index(f, 1)] + 16 * q);
        const __mmask16 differ = _mm512_cmp_ps_mask(v, in, _CMP_NEQ_UQ);
        const auto maskedIn = static_cast<__mmask16>(masked >> (16 * q));
        const auto held = static_cast<__mmask16>(~(maskedIn | differ | differed[q]));
        v = _mm512_mask_mov_ps(v, held & lanes.affected[q], before[q]);
        before[q] = v;
        differed[q] = differ;
      }
      // Compressed in a register, then a masked store: compress to memory is slow on Zen 4.
      _mm512_mask_storeu_ps(row + lanes.column[q], lanes.stored[q],
                            _mm512_maskz_compress_ps(lanes.affected[q], v));
    }
  }
  return special == 0;
}

#else

bool haveAvx512Rows() {
  return false;
}

bool makeRowsAvx512(const Clip*, const Clip&, float*) {
  throw std::logic_error("makeRowsAvx512: not built for this CPU");
}

#endif

}  // namespace facemote
