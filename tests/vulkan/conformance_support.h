#pragma once
// The conformance tests' measure: per (job, channel) tolerances derived stage by stage
// (docs/conformance.md), and the error statistics a batch reports. Header-only because
// tests/CMakeLists.txt builds exactly tests/vulkan/*_test.cpp.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>

#include "core_cpu/clip.h"
#include "core_cpu/effort.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/modifier.h"
#include "host/modifier_model.h"

namespace facemote::vk::test {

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
inline ChannelTolerance channelTolerance(const Clip& clip, int fap, const Effort& effort,
                                         const Model& model) {
  const Constants& k = model.tables.constants;
  const LinearFunction m = modulation(model.tables, fap, effort);
  double scale = 0, peak = 0;
  for (int f = 0; f < clip.frames; ++f) {
    const double x = clip.value(f, fap);
    scale = std::max(scale, std::abs(m.a * x) + std::abs(m.b));
    peak = std::max(peak, std::abs(m.a * x + m.b));
  }
  const double eps = intensityThreshold(k, peak, effort.flow);
  // How far a float error dE of the envelope moves the gate, times the envelope: S * dE / eps.
  const double gateSpread = eps > 0 ? scale / eps : 0;
  double err = kAtolModulate;  // in units of scale
  double rtol = kRtol;
  const double free = elementStrength(effort, kFree);
  if (free > 0 && freeRegion(fap) != FreeRegion::kNone) {
    err += free * k.freeAmplitude *
           (kSinAbs + 2 * M_PI * kPhaseCycles + 8 * kU + kAtolModulate * (1 + gateSpread));
  }
  const double quick = elementStrength(effort, kQuick);
  if (quick > 0) {
    const double gain = quick * (k.quickNMax - 1);  // the largest exponent n - 1
    // d out / d y <= 1 + X, d out / d E <= X, and |out ln r| <= E / e times the exponent's error.
    err = (1 + gain) * err + gain * kAtolModulate + gain * kAtolModulate * gateSpread / M_E;
    rtol += kPowRel * gain;
  }
  const double sustained = elementStrength(effort, kSustained);
  if (sustained > 0) {
    const SustainLevels levels = sustainLevels(sustainedRepeats(k, sustained, clip.fps));
    double spread = 0;
    for (int level = 1; level < kSustainLevels; ++level) spread += levels[level];
    err += kBoxPass * (std::ceil(levels[0]) + 2);
    // A spread pass's sum is the same 3 float adds; its fractional blend and that weight's
    // rounding (|dw| <= u w, times |box(z) - z| <= 2S) add 6u, under 3 passes' worth.
    if (spread > 0) err += kBoxPass * (std::ceil(spread) + 3);
  }
  return {err * scale, rtol};
}

// Errors of a batch against the reference, and the worst sample.
struct ErrorStats {
  double maxAbs = 0, maxRel = 0, sumAbs = 0, maxRatio = 0;  // ratio: error / tolerance
  std::uint64_t samples = 0, failures = 0, integerDiffs = 0, integerDiffsOver1 = 0;
  std::uint64_t integerDiffsNearHalf = 0;  // the reference within 1e-3 of a half-integer
  std::string worst, firstFailure;

  void add(const ErrorStats& o) {
    maxAbs = std::max(maxAbs, o.maxAbs);
    maxRel = std::max(maxRel, o.maxRel);
    sumAbs += o.sumAbs;
    samples += o.samples;
    failures += o.failures;
    integerDiffs += o.integerDiffs;
    integerDiffsOver1 += o.integerDiffsOver1;
    integerDiffsNearHalf += o.integerDiffsNearHalf;
    if (o.maxRatio > maxRatio) worst = o.worst;
    maxRatio = std::max(maxRatio, o.maxRatio);
    if (firstFailure.empty()) firstFailure = o.firstFailure;
  }
  std::string summary() const {
    std::ostringstream s;
    s << samples << " samples: max abs " << maxAbs << ", mean abs "
      << (samples ? sumAbs / samples : 0) << ", max rel (|ref| >= 1) " << maxRel
      << ", max error/tolerance " << maxRatio << ", written integers differing " << integerDiffs
      << " (near a half: " << integerDiffsNearHalf << ", by more than 1: " << integerDiffsOver1
      << "); worst: " << worst;
    return s.str();
  }
};

// The written integer (round half away from zero, as formatFap does).
inline long long writtenInteger(float v) {
  return static_cast<long long>(std::round(static_cast<double>(v)));
}

// Compares every affected channel of `gpu` with `ref` (outputs of job `name` on `input`).
inline ErrorStats compareClips(const std::string& name, const Clip& input, const Effort& effort,
                               const Model& model, const Clip& ref, const Clip& gpu) {
  ErrorStats st;
  for (int fap : channelFaps()) {
    const ChannelTolerance tol = channelTolerance(input, fap, effort, model);
    for (int f = 0; f < input.frames; ++f) {
      const double e = ref.value(f, fap), a = gpu.value(f, fap);
      const double abs = std::abs(a - e), bound = tol.atol + tol.rtol * std::abs(e);
      const long long di =
          std::llabs(writtenInteger(ref.value(f, fap)) - writtenInteger(gpu.value(f, fap)));
      st.integerDiffs += di != 0;
      st.integerDiffsOver1 += di > 1;
      const double frac = std::abs(e) - std::floor(std::abs(e));
      st.integerDiffsNearHalf += di != 0 && std::abs(frac - 0.5) < 1e-3;
      st.maxAbs = std::max(st.maxAbs, abs);
      if (std::abs(e) >= 1) st.maxRel = std::max(st.maxRel, abs / std::abs(e));  // >= 1 unit
      st.sumAbs += abs;
      ++st.samples;
      const auto where = [&] {
        std::ostringstream w;
        w << name << ", " << fapInfo(fap).name << ", frame " << f << ": expected " << e
          << ", actual " << a << ", |diff| " << abs << ", tolerance " << bound;
        return w.str();
      };
      const double ratio = bound > 0 ? abs / bound : (abs > 0 ? INFINITY : 0);
      if (ratio > st.maxRatio) {
        st.maxRatio = ratio;
        st.worst = where();
      }
      if ((abs > bound || di > 1) && st.failures++ == 0) st.firstFailure = where();
    }
  }
  return st;
}

}  // namespace facemote::vk::test
