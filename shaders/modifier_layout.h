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
FM_CONST uint kPrimaries = 8;
FM_CONST uint kElements = 8;  // Indirect, Direct, Light, Strong, Sustained, Quick, Free, Bound

// Free regions: which sine phase a channel's extra movement uses (0 = no Free movement).
FM_CONST uint kRegionNone = 0;
FM_CONST uint kRegionBrows = 1;
FM_CONST uint kRegionCornerLips = 2;
FM_CONST uint kRegionCheeks = 3;

// One (clip x parameter set) job. Sample (channel c, frame f) of the job's input is at
// input[inBase + c * chStride + f * frameStride], of its output and envelope at
// output/envelope[outBase + c * chStride + f * frameStride]; the strides are per dispatch.
struct JobDesc {
  uint inBase;
  uint outBase;
  uint frames;
  uint statsBase;  // index of the job's first ChannelStats
  float fps;
  float space;
  float weight;
  float time;
  float flow;
  // The Free sine's phase in cycles at frame f is fract(hi * cyclesPerBlock + lo * cyclesPerFrame)
  // with f = hi * 1024 + lo: exact to ~1e-5 cycles for clips of millions of frames, where
  // f * nu / fps in float would not be (docs/conformance.md).
  float cyclesPerFrame;  // fract(nu / fps), from double on the host
  float cyclesPerBlock;  // fract(1024 * nu / fps), from double on the host
  uint pad0;
};

// Per (job, channel) results of the modulation pass that later passes need.
struct ChannelStats {
  float peak;  // max |y|
  float xmin;  // min of the input
  float xmax;  // max of the input
  float pad0;
};

// The model: primary tables, secondary weights, constants and movement ranges.
struct ModelTables {
  float primaryA[kPrimaries * kElements];  // [i * kElements + k]
  float primaryB[kPrimaries * kElements];
  float weights[kChannels * kPrimaries];  // secondary blend weights, [c * kPrimaries + i]
  int primaryOf[kChannels];               // primary index for primaries and their mirrors, else -1
  uint region[kChannels];                 // kRegion*
  float rangeLo[kChannels];               // already multiplied by the caricature factor
  float rangeHi[kChannels];
  uint hasRange[kChannels];  // 0: not clamped
  float epsI0;
  float tau0;
  float kAlpha;
  float kBeta;
  float k25;
  float nMax;
  float freeAmplitude;
  float phaseBrows;  // radians
  float phaseCornerLips;
  float phaseCheeks;
  uint pad0;
  uint pad1;
};

// Push constants of every modifier pass.
struct PassConstants {
  uint jobCount;     // jobs in this dispatch
  uint chStride;     // distance between channels of one job, in floats
  uint frameStride;  // distance between frames of one channel, in floats
  uint pad0;
};

#ifdef __cplusplus
}  // namespace facemote::gpu
#endif
#undef FM_CONST
#endif
