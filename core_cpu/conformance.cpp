#include "core_cpu/conformance.h"

#include <algorithm>
#include <cstdlib>
#include <numbers>

#include "core_cpu/fap_table.h"

namespace facemote {

ChannelTolerance channelTolerance(const Clip& clip, int fap, const Effort& effort,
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
    err +=
        free * k.freeAmplitude *
        (kSinAbs + 2 * std::numbers::pi * kPhaseCycles + 8 * kU + kAtolModulate * (1 + gateSpread));
  }
  const double quick = elementStrength(effort, kQuick);
  if (quick > 0) {
    const double gain = quick * (k.quickNMax - 1);  // the largest exponent n - 1
    // d out / d y <= 1 + X, d out / d E <= X, and |out ln r| <= E / e times the exponent's error.
    err = (1 + gain) * err + gain * kAtolModulate +
          gain * kAtolModulate * gateSpread / std::numbers::e;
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

ConformanceReport::ConformanceReport() {
  for (const FapInfo& info : fapTable())
    if (info.affected) faps_.push_back(FapConformance{.fap = info.number});
}

void ConformanceReport::add(std::size_t job, const Clip& input, const Effort& effort,
                            const Model& model, const Clip& ref, const Clip& device) {
  for (FapConformance& c : faps_) {
    const ChannelTolerance tol = channelTolerance(input, c.fap, effort, model);
    for (int f = 0; f < input.frames; ++f) {
      const double e = ref.value(f, c.fap), a = device.value(f, c.fap);
      const double error = std::abs(a - e), bound = tol.atol + tol.rtol * std::abs(e);
      const double ratio = bound > 0 ? error / bound : (error > 0 ? INFINITY : 0);
      ++c.samples;
      if (ratio > c.worstRatio) {
        c.worstRatio = ratio;
        c.worstError = error;
        c.worstTolerance = bound;
        c.worstJob = job;
        c.worstFrame = f;
      }
      if (!input.masked(f, c.fap)) continue;
      const long long d =
          std::llabs(writtenInteger(ref.value(f, c.fap)) - writtenInteger(device.value(f, c.fap)));
      ++c.written;
      c.differByOne += d == 1;
      c.differMore += d > 1;
    }
  }
}

bool ConformanceReport::violated() const {
  return std::any_of(faps_.begin(), faps_.end(),
                     [](const FapConformance& c) { return c.violated(); });
}

}  // namespace facemote
