// Buffer layout shared by the modifier's compute shaders and the C++ host (zeux/niagara's
// pattern): the same text declares the std430 structs on both sides; host/modifier_layout.cpp
// static_asserts the C++ sizes. docs/algorithm.md defines every quantity named here.
#ifndef FACEMOTE_MODIFIER_LAYOUT_H
#define FACEMOTE_MODIFIER_LAYOUT_H

#ifdef __cplusplus
#include <cstdint>
namespace facemote::gpu {
using uint = std::uint32_t;
#define FM_CONST inline constexpr
#else
#define FM_CONST const
#endif

FM_CONST uint kChannels = 51;  // the affected FAPs, in FAP-number order
FM_CONST uint kElements = 8;   // Indirect, Direct, Light, Strong, Sustained, Quick, Free, Bound

// Free regions: which sine phase a channel's extra movement uses (0 = no Free movement).
FM_CONST uint kRegionNone = 0;
FM_CONST uint kRegionBrows = 1;
FM_CONST uint kRegionCornerLips = 2;
FM_CONST uint kRegionCheeks = 3;

// Frames per quad: the streaming passes (fused.comp, sustain.comp) move a channel's frames four at
// a time, and a part's rows are padded to whole quads (the padding holds zeros in the input).
FM_CONST uint kQuad = 4;

// One part of a (clip x parameter set) job: channels [firstChannel, firstChannel + channels) of
// it (all 51 unless the clip is too long for one binding). Sample (channel firstChannel + l,
// frame f) of the part's input is at input[inBase + l * chStride + f * frameStride], of its output
// and envelope at output/envelope[outBase + l * chStride + f * frameStride]: chStride = the frames
// padded to a whole quad, frameStride = 1 for channel-contiguous data (then inBase, outBase and
// chStride are multiples of kQuad, so a quad is one vec4); chStride = 1, frameStride = channels
// interleaved.
struct JobDesc {
  uint inBase;
  uint outBase;
  uint frames;
  uint statsBase;  // index of the part's first ChannelStats (one per local channel)
  uint firstChannel;
  uint channels;
  uint chStride;
  uint frameStride;
  float space;
  float weight;
  float time;
  float flow;
  float radius;   // Step A's time threshold r in frames, from double on the host
  float repeats;  // Step T's Sustained passes at level 0 (0 unless time < 0), from double
  // The Free sine's phase in cycles at frame f = f2 * 2^20 + f1 * 2^10 + f0 is the fractional part
  // of sum_j fj * (cyclesHi[j] + cyclesLo[j]), where cyclesHi[j] + cyclesLo[j] = fract(nu * 2^(10j)
  // / fps) and cyclesHi[j] is a multiple of 2^-12: fj * cyclesHi[j] is exact in float, so the
  // phase stays exact to ~1e-7 cycles for clips of any length (docs/conformance.md).
  float cyclesHi[3];
  float cyclesLo[3];
  uint fused;  // 1, 2: fused.comp (reach kFusedReach, ...Wide) serves the part (steps M, A, F,
               // Quick); 0: the separate passes
  // Where y is when Sustained starts: 0 the output, 1 the envelope. Fused parts with an odd
  // number of sustain.comp groups start in the envelope, so that the last group ends in the output.
  uint sustainFrom;
  // Step T's Sustained passes past level 0 (docs/algorithm.md), levels 1, 2, ... in turn, each
  // full (kSustainLevelPasses) but the last: spreadWhole whole passes, then one of weight
  // spreadFraction (0: none). From double on the host, the fraction rounded once.
  uint spreadWhole;
  float spreadFraction;
};

// The widest half-windows fused.comp's envelope reaches, in frames (multiples of kQuad): it keeps
// |y| of frames f - reach .. f + reach in registers, and is built twice (specialization
// constant 2). A part is fused (JobDesc::fused 1) when it needs no envelope or r0 + 1 <= 8,
// which covers every Time at 25 fps (r <= 7.5); else fused wide (2) when r0 + 1 <= 24, which
// covers every Time below 76 fps (r <= 0.3 fps) and Quick below 115 fps (r <= 0.2 fps).
FM_CONST uint kFusedReach = 8;
FM_CONST uint kFusedReachWide = 24;

// Box passes one sustain.comp dispatch runs as a register cascade (one stage per pass; all of
// them at 25 fps), and the frames of halo it reads on each side of its window: each stage
// narrows what is exact by at most 2 frames per side.
FM_CONST uint kSustainFuse = 12;
FM_CONST uint kSustainHalo = 2 * kSustainFuse;
// Sustained's passes per level (core_cpu/modifier.h, kSustainLevelPasses; the host asserts they
// agree): `repeats` is at most this, a whole number of kSustainFuse groups when it is reached.
// Pass s past level 0 is a pass of level 1 + s / kSustainLevelPasses, its taps 4^level apart.
FM_CONST uint kSustainLevelPasses = 72;

// Per (job, channel) statistics: the input's range, which the host writes before the passes
// (modulate.comp rewrites the same values), and max |y| from modulate.comp (unfused parts only).
struct ChannelStats {
  float peak;  // max |y|
  float xmin;  // min of the input
  float xmax;  // max of the input
  float pad0;
};

// The model: each channel's function at each element's extreme, constants and movement ranges.
// (tau0, k_beta and K25 enter only through JobDesc::radius and ::repeats.)
struct ModelTables {
  // Channel c's slope and offset at element k's extreme, [c * kElements + k]: its primary's row,
  // or the secondary blend of the primaries' deviations (step M), computed in double on the host
  // once per model, so that a pass reads 2 values per parameter instead of blending 8 rows.
  float slope[kChannels * kElements];
  float offset[kChannels * kElements];
  uint region[kChannels];    // kRegion*
  float rangeLo[kChannels];  // already multiplied by the caricature factor
  float rangeHi[kChannels];
  uint hasRange[kChannels];  // 0: not clamped
  float epsI0;
  float kAlpha;
  float nMax;
  float freeAmplitude;
  float phaseBrows;  // cycles in [0, 1): the phase in radians / 2pi, from double on the host
  float phaseCornerLips;
  float phaseCheeks;
};

// Push constants of every modifier pass. A dispatch covers frames [frameBegin, frameEnd) of every
// part (clipped to its own frames): lavapipe stops any invocation after 65535 loop iterations in
// all (gallivm's LP_MAX_TGSI_LOOP_ITERATIONS, shared by every loop of the shader and silent), so
// the host splits long channels into frame windows that stay within that budget.
struct PassConstants {
  uint jobCount;    // JobDescs (job parts) in this dispatch; invocation i serves part i / kChannels
  uint frameBegin;  // the frame window of this dispatch
  uint frameEnd;
  uint step;  // sustain.comp: the group of kSustainFuse box passes it runs (0-based); else 0
};

#ifdef __cplusplus
}  // namespace facemote::gpu
#endif
#undef FM_CONST
#endif
