#pragma once
// How far the Vulkan backend may stray from the CPU reference: per (job, channel) tolerances
// derived stage by stage (docs/conformance.md). The conformance tests and `facemote conform`
// hold a device to the same numbers.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core_cpu/clip.h"
#include "core_cpu/effort.h"
#include "core_cpu/modifier.h"

namespace facemote {

inline constexpr double kU = 0x1p-24;  // float's unit roundoff: half an ulp of 1

// Per-stage constants, in units of the channel's scale S = max_f (|a x_f| + |b|) unless noted.
inline constexpr double kRtol = 8 * kU;           // both sides' final roundings and a * x + b
inline constexpr double kAtolModulate = 24 * kU;  // a, b from float tables: ~12u each
// lavapipe's sin and cos, ~1e-7 absolute each on [-pi, pi]; fused.comp turns a quad's first sine
// by angle addition (s cos t + c sin t) for the other three frames: |cos t| + |sin t| <= sqrt 2
// times that, plus 3 roundings.
inline constexpr double kSinAbs = 1.5e-7 + 3 * 6e-8;
inline constexpr double kPhaseCycles = 2e-7;   // the split phase's two roundings (<= 1.2e-7)
inline constexpr double kPowRel = 1e-5;        // lavapipe's pow, relative, per unit exponent
inline constexpr double kBoxPass = 2.25 * kU;  // one window-4 box pass: 3 float adds / 4

// The stages a job runs and how far float may stray from the reference on one channel.
struct ChannelTolerance {
  double atol = 0;  // absolute
  double rtol = 0;  // times |ref|
};

// Derives the tolerance of channel `fap` of `clip` under `effort` (docs/conformance.md).
ChannelTolerance channelTolerance(const Clip& clip, int fap, const Effort& effort,
                                  const Model& model);

// The written integer (round half away from zero, as formatFap does).
inline long long writtenInteger(float v) {
  return static_cast<long long>(std::round(static_cast<double>(v)));
}

// One FAP's conformance over a run: the worst error against its tolerance, and how the written
// integers (masked-in frames, rounded as formatFap) differ.
struct FapConformance {
  int fap = 0;
  double worstRatio = 0;  // |device - reference| / tolerance, the largest
  double worstError = 0, worstTolerance = 0;
  std::size_t worstJob = 0;
  int worstFrame = 0;
  std::uint64_t samples = 0;      // compared values: every frame of every job
  std::uint64_t written = 0;      // written (masked-in) values
  std::uint64_t differByOne = 0;  // written integers one count apart (rounding ties)
  std::uint64_t differMore = 0;   // written integers further apart: a violation
  // A value beyond its tolerance, or a written integer more than one count off.
  bool violated() const { return worstRatio > 1 || differMore > 0; }
};

// Every affected FAP's FapConformance, accumulated job by job.
class ConformanceReport {
 public:
  ConformanceReport();
  // Job `job` on `input` under `effort`: the reference output `ref` and the device's `device`.
  void add(std::size_t job, const Clip& input, const Effort& effort, const Model& model,
           const Clip& ref, const Clip& device);
  const std::vector<FapConformance>& faps() const { return faps_; }
  bool violated() const;

 private:
  std::vector<FapConformance> faps_;  // the affected FAPs, in FAP order
};

}  // namespace facemote
