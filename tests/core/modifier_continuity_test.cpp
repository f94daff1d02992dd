// The output is continuous in every parameter: a fine sweep has no jumps. For each parameter and
// channel we derive L, a bound on |d out / d v| from the formulas of docs/algorithm.md, and check
// max_f |out(v + h) - out(v)| <= L * h + one float ulp of the output (each side is rounded once).
// A jump (a step in the repeat count, a discrete peak list, a switch between functions) would be
// a fixed size however small h is, so it breaks this bound as h shrinks.
#include <gtest/gtest.h>

#include <numbers>

#include "tests/core/modifier_test_support.h"

namespace facemote {
namespace {

using test::channel;
using test::effortWith;
using test::kSpace;
using test::kTime;
using test::kWeight;

struct ChannelScale {
  double peak;      // P = max |x|
  double step;      // D = max |x[f+1] - x[f]|
  double slopeDev;  // max over the parameter's two poles of |A_c[k] - 1|
  double offset;    // max |B_c[k]|
  double aMax;      // largest slope the parameter can give, max(1, A_c[k])
};

ChannelScale scaleOf(const Tables& t, const Clip& clip, int fap, int p) {
  const std::vector<double> x = channel(clip, fap);
  const ElementRow a = channelSlopes(t, fap), b = channelOffsets(t, fap);
  ChannelScale s{test::maxMagnitude(x), test::maxStep(x), 0, 0, 1};
  for (int k : {2 * p, 2 * p + 1}) {
    s.slopeDev = std::max(s.slopeDev, std::abs(a[k] - 1));
    s.offset = std::max(s.offset, std::abs(b[k]));
    s.aMax = std::max(s.aMax, a[k]);
  }
  return s;
}

// L for parameter p on channel `fap`: the larger of the two poles' bounds.
double lipschitz(const Tables& t, const Clip& clip, int fap, int p) {
  const Constants& c = t.constants;
  const ChannelScale s = scaleOf(t, clip, fap, p);
  const double m1 = s.slopeDev * s.peak + s.offset;  // |dy/de| of Step M
  const double peakY = s.aMax * s.peak + s.offset;   // bound on |y| and on E
  if (p == kSpace || p == kWeight) return m1;        // y = a x + b only
  if (p == kTime) {
    // Sustained: out = a T_rho(x) + b, |T| <= P, and d/d rho of a (fractional) box pass is
    // box(z) - z, at most D (taps at distance 2, 1, 0, 1 from f average steps of at most D). A
    // level-j pass (taps 1.5 s, 0.5 s, 0.5 s, 1.5 s away, s = 4^j) moves at most s D, and its
    // count grows by 1 / 16^j per unit of rho: at most D / 4^j.
    const double k = c.sustainedK25 * (clip.fps / 25) * (clip.fps / 25);
    const double sustained = m1 + s.aMax * k * s.step;
    // Quick (A_Quick = 1, checked by the caller): the exponent term |y ratio^X ln ratio| <= E/e,
    // and the time threshold r moves by k_beta tau0 fps per unit, E by at most D_y per frame of
    // r, and out by at most (n_max - 1)(1 + 2/e) per unit of E (exponent plus gate ramp, E<=2eps).
    const double n1 = c.quickNMax - 1;
    const double quick = n1 * peakY / std::numbers::e + n1 * (1 + 2 / std::numbers::e) * s.aMax *
                                                            s.step * c.kBeta * c.tau0S * clip.fps;
    return std::max(sustained, quick);
  }
  if (freeRegion(fap) == FreeRegion::kNone) return m1;  // Bound, and Free off its regions
  // Free: d/de of e A_f E G sin <= A_f (E G + |E'| + |E G'|), |E'| <= m1, on the gate ramp
  // |E G'| <= 2 |E'| + 4 |eps'|, and |eps'| <= eps_i0 (k_alpha P_y + m1).
  return m1 + c.freeAmplitude * (peakY + 3 * m1 + 4 * c.epsI0 * (c.kAlpha * peakY + m1));
}

// Checks every consecutive pair of `values` for parameter p on `clip`.
void expectNoJumps(const Clip& clip, int p, const std::vector<float>& values) {
  const Model model = test::defaultModel();
  std::vector<double> bound(kFapCount + 1);
  for (const FapInfo& info : fapTable()) {
    if (info.affected) bound[info.number] = lipschitz(model.tables, clip, info.number, p);
  }
  Clip previous = modifyClip(clip, effortWith(p, values[0]), model);
  double worst = 0;  // largest |step| / allowed, for the failure message
  for (size_t i = 1; i < values.size(); ++i) {
    const Clip out = modifyClip(clip, effortWith(p, values[i]), model);
    const double h = std::abs(static_cast<double>(values[i]) - values[i - 1]);
    for (const FapInfo& info : fapTable()) {
      if (!info.affected) continue;
      const std::vector<double> a = channel(previous, info.number), b = channel(out, info.number);
      const double ulp = std::max(test::maxMagnitude(a), test::maxMagnitude(b)) * 0x1p-23;
      const double allowed = bound[info.number] * h + ulp;
      for (int f = 0; f < clip.frames; ++f) {
        const double step = std::abs(b[f] - a[f]);
        worst = std::max(worst, step / allowed);
        ASSERT_LE(step, allowed) << clip.name << " " << test::parameterName(p) << " "
                                 << values[i - 1] << " -> " << values[i] << " " << info.name
                                 << " frame " << f;
      }
    }
    previous = out;
  }
  ::testing::Test::RecordProperty(std::string(test::parameterName(p)) + "_worst_fraction_of_bound",
                                  std::to_string(worst));
}

std::vector<float> sweep(int steps) {
  std::vector<float> v;
  for (int i = 0; i <= steps; ++i) v.push_back(static_cast<float>(-1.0 + 2.0 * i / steps));
  return v;
}

TEST(ModifierContinuity, PreconditionQuickHasUnitSlopes) {
  // The Quick bound above assumes Step M is the identity for Quick (docs/tables.md says why).
  const Tables t = defaultTables();
  for (int i = 0; i < kPrimaryCount; ++i) ASSERT_EQ(t.a[i][kQuick], 1.0);
}

TEST(ModifierContinuity, FineSweepOfEachParameterHasNoJumps) {
  for (const Clip& clip : {test::realClipData()[1], test::generatedClipData()[4]}) {  // beg, 30 fps
    for (int p = 0; p < 4; ++p) expectNoJumps(clip, p, sweep(200));
  }
}

TEST(ModifierContinuity, NoJumpAtSustainedIntegerRepeatCounts) {
  // rho = e * K crosses an integer at e = j / K; probe 1e-4 either side of each.
  const Clip& clip = test::realClipData()[1];
  const double k = defaultTables().constants.sustainedK25 * (clip.fps / 25) * (clip.fps / 25);
  for (int j = 1; j < static_cast<int>(k); ++j) {  // j = K is e = 1, the end of the range
    const double e = j / k;
    expectNoJumps(
        clip, kTime,
        {static_cast<float>(-(e - 1e-4)), static_cast<float>(-e), static_cast<float>(-(e + 1e-4))});
  }
}

TEST(ModifierContinuity, NoJumpWhereSustainedSpreadsItsTaps) {
  // At 1000 fps K = 19200 window-4 passes: level 1 starts at rho = 72, level 2 at 72 * 17.
  const Clip clip = synthesizeClip(SynthOptions{.seed = 3, .frames = 1500, .fps = 1000});
  const double k = defaultTables().constants.sustainedK25 * (clip.fps / 25) * (clip.fps / 25);
  for (double rho : {72.0, 72.0 * 17}) {
    const double e = rho / k;
    expectNoJumps(
        clip, kTime,
        {static_cast<float>(-(e - 1e-4)), static_cast<float>(-e), static_cast<float>(-(e + 1e-4))});
  }
}

}  // namespace
}  // namespace facemote
