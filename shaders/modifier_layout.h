// Buffer layout shared by the modifier's compute shaders and the C++ host (zeux/niagara's
// pattern): the same text declares the bindings, the route flags and the std430 structs on both
// sides; static_asserts beside the structs keep the C++ sizes equal to std430's, which puts these
// scalar-only structs at 4-byte alignment with no padding. docs/algorithm.md defines every
// quantity named here.
#ifndef FACEMOTE_MODIFIER_LAYOUT_H
#define FACEMOTE_MODIFIER_LAYOUT_H

#ifdef __cplusplus
#include <cstddef>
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

// The descriptor set every modifier pass binds (modifier_common.glsl; the host's
// ChunkBuffers::makeSet): storage buffers first, then the data buffers again as RGBA32F uniform
// texel buffers, one texel a quad.
FM_CONST uint kBindingInput = 0;
FM_CONST uint kBindingOutput = 1;
FM_CONST uint kBindingEnvelope = 2;
FM_CONST uint kBindingJobs = 3;   // JobDesc per part
FM_CONST uint kBindingStats = 4;  // ChannelStats per part and channel
FM_CONST uint kBindingModel = 5;  // ModelTables
FM_CONST uint kStorageBindings = 6;
FM_CONST uint kBindingInputTexels = 6;
FM_CONST uint kBindingOutputTexels = 7;
FM_CONST uint kBindingEnvelopeTexels = 8;
FM_CONST uint kTexelBindings = 3;

// Route flags (JobDesc::route): which passes serve a job part, decided once on the host (routeJob,
// host/job_route.cpp) and read by every pass, which runs only for the parts that name it
// (docs/vulkan.md, "Routes"). A part is fused (one of the first two) or takes the separate
// passes (modulate and, as it needs, analyze, free, quick); Sustained follows either.
FM_CONST uint kRouteFused = 1u;      // fused.comp at reach kFusedReach: steps M, A, F, Quick
FM_CONST uint kRouteFusedWide = 2u;  // fused.comp at reach kFusedReachWide
FM_CONST uint kRouteModulate = 4u;   // modulate.comp: step M and the peak (not fused)
FM_CONST uint kRouteAnalyze = 8u;    // analyze.comp: step A's envelope (not fused; Quick or Free)
FM_CONST uint kRouteFree = 16u;      // free.comp: step F (not fused; flow < 0)
FM_CONST uint kRouteQuick = 32u;     // quick.comp: step T, Quick (not fused; time > 0)
FM_CONST uint kRouteSustain = 64u;   // sustain.comp: step T, Sustained (time < 0)
// sustain.comp's first group applies step M to a fused part's channels without an envelope step
// (no Quick, no Free movement) as it reads the input; fused.comp leaves those channels alone.
FM_CONST uint kRouteSustainModulates = 128u;
// y is in the envelope buffer when Sustained starts (fused.comp writes it there), so that an odd
// number of groups ends in the output.
FM_CONST uint kRouteSustainFromEnvelope = 256u;
// An odd number of groups that started in the output ended in the envelope: sustain.comp's step
// sustainGroups copies it back.
FM_CONST uint kRouteCopyBack = 512u;
// A fused part with an envelope carries its r0 = floor(radius) in the route's bits from here up
// (0 .. kFusedReachWide - 1): fused.comp is specialized per r0, so that its envelope's window
// maxima are fixed shapes (no selects), and the host dispatches one pipeline per r0 its chunk
// holds. A fused part without an envelope has 0 there and runs in whichever of those dispatches has
// PassConstants::step = 1.
FM_CONST uint kRouteRadiusShift = 16u;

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
  uint route;          // kRoute* flags: the passes that serve the part
  uint sustainGroups;  // sustain.comp dispatches of kSustainFuse box passes: ceil(repeats / F)
  // Step T's Sustained passes past level 0 (docs/algorithm.md), levels 1, 2, ... in turn, each
  // full (kSustainLevelPasses) but the last: spreadWhole whole passes, then one of weight
  // spreadFraction (0: none). From double on the host, the fraction rounded once.
  uint spreadWhole;
  float spreadFraction;
};
#ifdef __cplusplus
static_assert(sizeof(JobDesc) == 24 * 4);
// A JobDesc's words in the Jobs binding (the sustain order follows a chunk's JobDescs).
inline constexpr uint kJobDescWords = sizeof(JobDesc) / 4;
// modifier_common.glsl's loadJob reads a JobDesc as six uvec4s, by these word offsets.
static_assert(offsetof(JobDesc, firstChannel) == 4 * 4 && offsetof(JobDesc, space) == 8 * 4);
static_assert(offsetof(JobDesc, radius) == 12 * 4 && offsetof(JobDesc, cyclesHi) == 14 * 4);
static_assert(offsetof(JobDesc, cyclesLo) == 17 * 4 && offsetof(JobDesc, route) == 20 * 4);
static_assert(offsetof(JobDesc, sustainGroups) == 21 * 4 &&
              offsetof(JobDesc, spreadWhole) == 22 * 4);
#endif

// The half-windows fused.comp's envelope reaches, in frames (multiples of kQuad): it keeps |y| of
// frames f - reach .. f + reach in registers, reach = r0 + 1 rounded up to a quad (its
// specialization constant 2 is r0). A part is fused (kRouteFused) when it needs no envelope or
// r0 + 1 <= 8, which covers every Time at 25 fps (r <= 7.5); else fused wide (kRouteFusedWide)
// when r0 + 1 <= 24, which covers every Time below 76 fps (r <= 0.3 fps) and Quick below 115 fps
// (r <= 0.2 fps). fused.comp serves both alike; the names are the reach classes.
FM_CONST uint kFusedReach = 8;
FM_CONST uint kFusedReachWide = 24;

// Box passes one sustain.comp dispatch runs as a register cascade (one stage per pass; all of
// them at 25 fps), and the frames of halo it reads on each side of its window: each stage
// narrows what is exact by at most 2 frames per side.
FM_CONST uint kSustainFuse = 12;
FM_CONST uint kSustainHalo = 2 * kSustainFuse;
// Sustained's passes per level (core_cpu/modifier.h, kSustainLevelPasses; host/modifier_model.cpp
// asserts they agree): `repeats` is at most this, a whole number of kSustainFuse groups when it is
// reached. Pass s past level 0 is a pass of level 1 + s / kSustainLevelPasses, its taps 4^level
// apart.
FM_CONST uint kSustainLevelPasses = 72;
#ifdef __cplusplus
static_assert(kSustainLevelPasses % kSustainFuse == 0);
#endif

// Per (job, channel) statistics: the input's range, which the host writes before the passes
// (modulate.comp rewrites the same values), and max |y| from modulate.comp (unfused parts only).
struct ChannelStats {
  float peak;  // max |y|
  float xmin;  // min of the input
  float xmax;  // max of the input
  float pad0;
};
#ifdef __cplusplus
static_assert(sizeof(ChannelStats) == 4 * 4);
#endif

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
#ifdef __cplusplus
static_assert(sizeof(ModelTables) == 4 * (2 * kChannels * kElements + 4 * kChannels + 7));
#endif

// Push constants of every modifier pass. A dispatch covers frames [frameBegin, frameEnd) of every
// part (clipped to its own frames): lavapipe stops any invocation after 65535 loop iterations in
// all (gallivm's LP_MAX_TGSI_LOOP_ITERATIONS, shared by every loop of the shader and silent), so
// the host splits long channels into frame windows that stay within that budget.
struct PassConstants {
  uint jobCount;    // JobDescs (job parts) in this dispatch: invocation i serves part firstPart +
                    // i / kChannels (sustain.comp: the part at that place of the sustain order)
  uint frameBegin;  // the frame window of this dispatch
  uint frameEnd;
  // sustain.comp: the group of kSustainFuse box passes it runs (0-based); fused.comp: 1 when the
  // dispatch also serves the fused parts without an envelope (one dispatch a chunk); else 0
  uint step;
  uint firstPart;  // the dispatch's first JobDesc (fused.comp serves each r0's parts apart)
  // Where the chunk's sustain order starts in the Jobs binding, in words: right after its
  // JobDescs, the indices of the parts sustain.comp serves, fewest box passes first, so that the
  // parts of one cascade size are one range of it (host/job_route.h, ChunkWork::sustainOrder).
  uint orderWords;
};
#ifdef __cplusplus
static_assert(sizeof(PassConstants) == 6 * 4);
static_assert(sizeof(PassConstants) <= 128, "push constants must fit the guaranteed 128 bytes");
#endif

#ifdef __cplusplus
}  // namespace facemote::gpu
#endif
#undef FM_CONST
#endif
