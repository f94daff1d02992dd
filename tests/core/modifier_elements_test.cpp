// Each Effort element does what its name says, measured on the signal, and more of it does more:
// each effect measure is monotone over strengths 0, .25, .5, .75, 1.
#include <gtest/gtest.h>

#include <array>

#include "tests/core/modifier_test_support.h"

namespace facemote {
namespace {

using test::channel;
using test::effortWith;
using test::kCloseTLEyelid;
using test::kFlow;
using test::kOpenJaw;
using test::kRaiseLIEyebrow;
using test::kSpace;
using test::kSqueezeLEyebrow;
using test::kTime;
using test::kWeight;

constexpr std::array<float, 5> kStrengths{0.0f, 0.25f, 0.5f, 0.75f, 1.0f};

// Channel `fap` of `clip` modified by parameter p at value v.
std::vector<double> modified(const Clip& clip, int fap, int p, float v) {
  static const Model model = test::defaultModel();
  return channel(modifyClip(clip, effortWith(p, v), model), fap);
}

bool moves(const Clip& clip, int fap) {
  return test::peakToPeak(channel(clip, fap)) > 0;
}

// Mean |step| per unit of range: how jerky a channel is, independent of its amplitude (so a
// slope from the tables does not count as smoothing or roughening).
double roughness(const std::vector<double>& y) {
  return test::totalVariation(y) / test::peakToPeak(y);
}

// The steepest rise or decay, per unit of Step M's slope a (so the table's amplitude change does
// not count): a smoother, longer movement has a smaller one.
double steepness(const std::vector<double>& y, double slope) {
  return test::maxStep(y) / slope;
}

// Fraction of frames whose magnitude is at least half the local peak (max |y| within +-radius
// frames), over the frames where there is a local peak: how long movements stay up.
double timeAboveHalfLocalPeak(const std::vector<double>& y, int radius) {
  int above = 0, counted = 0;
  for (int f = 0; f < static_cast<int>(y.size()); ++f) {
    double local = 0;
    for (int g = std::max(0, f - radius); g <= std::min<int>(y.size() - 1, f + radius); ++g) {
      local = std::max(local, std::abs(y[g]));
    }
    if (local == 0) continue;
    ++counted;
    if (std::abs(y[f]) >= 0.5 * local) ++above;
  }
  return counted == 0 ? 0 : static_cast<double>(above) / counted;
}

TEST(ModifierElements, SustainedSmoothsAndSlowsTheJaw) {
  const Model model = test::defaultModel();
  int checked = 0;
  for (const Clip& clip : test::allClips()) {
    const std::vector<double> x = channel(clip, kOpenJaw);
    if (test::peakToPeak(x) == 0) continue;
    double lastRough = roughness(x), lastSteep = steepness(x, 1.0);
    for (float e : kStrengths) {
      const Effort effort = effortWith(kTime, -e);
      const std::vector<double> y = modified(clip, kOpenJaw, kTime, -e);
      const double rough = roughness(y);
      const double steep = steepness(y, modulation(model.tables, kOpenJaw, effort).a);
      EXPECT_LE(rough, lastRough) << clip.name << " Sustained " << e;
      // A box pass averages neighbouring steps, so it never steepens; the 1e-5 relative slack
      // covers the output's float rounding (2^-24 per value, two values per step).
      EXPECT_LE(steep, lastSteep * (1 + 1e-5)) << clip.name << " Sustained " << e;
      lastRough = rough;
      lastSteep = steep;
    }
    EXPECT_LT(lastRough, 0.8 * roughness(x)) << clip.name;
    EXPECT_LT(lastSteep, 0.8 * steepness(x, 1.0)) << clip.name;
    ++checked;
  }
  EXPECT_GE(checked, 6);
}

// Time above half the local peak, pooled over the face's moving affected channels.
double faceTimeAboveHalfLocalPeak(const Clip& clip, int radius) {
  double sum = 0;
  for (const FapInfo& info : fapTable()) {
    if (info.affected) sum += timeAboveHalfLocalPeak(channel(clip, info.number), radius);
  }
  return sum;
}

TEST(ModifierElements, QuickShortensTheTimeMovementsStayUp) {
  // Per channel, full Quick shortens every moving jaw, lip and brow channel. Monotone over the
  // strengths is checked on the whole face: Quick also shortens the time threshold (beta), which
  // lets a few more samples count as local peaks and keep their value, so one channel's measure
  // can tick up by a frame between strengths (seen on synth_001 open_jaw, 0.5 -> 0.75).
  const Model model = test::defaultModel();
  for (const Clip& clip : test::allClips()) {
    const int radius = static_cast<int>(std::lround(0.2 * clip.fps));  // tau0: Quick's own scale
    for (int fap : {kOpenJaw, test::kRaiseBMidlip, kRaiseLIEyebrow}) {
      const std::vector<double> x = channel(clip, fap);
      if (test::peakToPeak(x) == 0) continue;
      EXPECT_LT(timeAboveHalfLocalPeak(modified(clip, fap, kTime, 1), radius),
                timeAboveHalfLocalPeak(x, radius))
          << clip.name << " " << fapInfo(fap).name;
    }
    double last = faceTimeAboveHalfLocalPeak(clip, radius);
    for (float e : kStrengths) {
      const double up =
          faceTimeAboveHalfLocalPeak(modifyClip(clip, effortWith(kTime, e), model), radius);
      EXPECT_LE(up, last) << clip.name << " Quick " << e;
      last = up;
    }
  }
}

TEST(ModifierElements, QuickExponentAloneLowersEverySampleMonotonically) {
  // With k_beta = 0 the time threshold stays put, and only eq. 3's exponent grows with Quick:
  // then |out| = |y| * ratio^X with ratio <= 1 fixed and X growing, sample by sample.
  Model model = test::defaultModel();
  model.tables.constants.kBeta = 0;
  for (const Clip& clip : test::allClips()) {
    Clip last = clip;
    for (float e : kStrengths) {
      const Clip out = modifyClip(clip, effortWith(kTime, e), model);
      for (size_t i = 0; i < out.values.size(); ++i) {
        ASSERT_LE(std::abs(out.values[i]), std::abs(last.values[i])) << clip.name << " " << i;
      }
      last = out;
    }
  }
}

TEST(ModifierElements, QuickKeepsEveryChannelsPeakExactly) {
  // Exact on purpose: A_Quick = 1 for every channel (so a = 1), and the sample with the
  // channel's largest magnitude has |y| = E, so it is multiplied by pow(1, X) = 1.
  const Model model = test::defaultModel();
  for (const Clip& clip : test::allClips()) {
    for (float e : {0.3f, 1.0f}) {
      const Clip out = modifyClip(clip, effortWith(kTime, e), model);
      for (const FapInfo& info : fapTable()) {
        if (!info.affected) continue;
        EXPECT_EQ(test::maxMagnitude(channel(out, info.number)),
                  test::maxMagnitude(channel(clip, info.number)))
            << clip.name << " " << info.name << " Quick " << e;
      }
    }
  }
}

// Peak-to-peak of `fap` under p = v, relative to the input's; checks monotone growth (grows) or
// shrinkage (!grows) over the strengths and returns the ratio at full strength.
double amplitudeRatio(const Clip& clip, int fap, int p, float sign, bool grows) {
  const double base = test::peakToPeak(channel(clip, fap));
  double last = 1.0;
  for (float e : kStrengths) {
    const double ratio = test::peakToPeak(modified(clip, fap, p, sign * e)) / base;
    if (grows) {
      EXPECT_GE(ratio, last) << clip.name << " " << fapInfo(fap).name << " strength " << e;
    } else {
      EXPECT_LE(ratio, last) << clip.name << " " << fapInfo(fap).name << " strength " << e;
    }
    last = ratio;
  }
  return last;
}

TEST(ModifierElements, StrongEnlargesAndLightShrinksGroup2) {
  for (const Clip& clip : test::allClips()) {
    for (int fap : {3, 4, 5, 6, 8, 10, 12}) {
      if (!moves(clip, fap)) continue;
      EXPECT_GT(amplitudeRatio(clip, fap, kWeight, +1, true), 1.1) << clip.name << " " << fap;
      EXPECT_LT(amplitudeRatio(clip, fap, kWeight, -1, false), 0.9) << clip.name << " " << fap;
    }
  }
}

TEST(ModifierElements, DirectClosesEyelidsAndSqueezesBrowsIndirectRaisesBrowsAndOpensEyes) {
  int eyelids = 0;
  for (const Clip& clip : test::allClips()) {
    if (moves(clip, kCloseTLEyelid)) {
      ++eyelids;
      EXPECT_GT(amplitudeRatio(clip, kCloseTLEyelid, kSpace, +1, true), 1.1) << clip.name;
      EXPECT_LT(amplitudeRatio(clip, kCloseTLEyelid, kSpace, -1, false), 0.9) << clip.name;
    }
    if (moves(clip, kSqueezeLEyebrow)) {
      EXPECT_GT(amplitudeRatio(clip, kSqueezeLEyebrow, kSpace, +1, true), 1.1) << clip.name;
    }
    if (moves(clip, kRaiseLIEyebrow)) {
      EXPECT_GT(amplitudeRatio(clip, kRaiseLIEyebrow, kSpace, -1, true), 1.1) << clip.name;
    }
  }
  EXPECT_GE(eyelids, 1);
}

TEST(ModifierElements, BoundReducesAmplitudeAndNeverEnlarges) {
  const Model model = test::defaultModel();
  for (const Clip& clip : test::allClips()) {
    EXPECT_LT(amplitudeRatio(clip, kOpenJaw, kFlow, +1, false), 0.8) << clip.name;
    const Clip out = modifyClip(clip, effortWith(kFlow, 1), model);
    for (const FapInfo& info : fapTable()) {
      if (!info.affected) continue;
      EXPECT_LE(test::peakToPeak(channel(out, info.number)),
                test::peakToPeak(channel(clip, info.number)))
          << clip.name << " " << info.name;
    }
  }
}

TEST(ModifierElements, FreeAddsMovementToBrowsCornerLipsAndCheeksOnly) {
  const Model model = test::defaultModel();
  int grown = 0;
  for (const Clip& clip : test::allClips()) {
    for (const FapInfo& info : fapTable()) {
      if (!info.affected) continue;
      const std::vector<double> x = channel(clip, info.number);
      double lastTv = test::totalVariation(x);
      for (float e : kStrengths) {
        const Clip out = modifyClip(clip, effortWith(kFlow, -e), model);
        const std::vector<double> y = channel(out, info.number);
        if (freeRegion(info.number) == FreeRegion::kNone) {
          // Exact on purpose: off the Free regions the output is float(a * x) with Step M's a.
          const LinearFunction m = modulation(model.tables, info.number, effortWith(kFlow, -e));
          for (int f = 0; f < clip.frames; ++f) {
            ASSERT_EQ(out.value(f, info.number), static_cast<float>(m.a * x[f] + m.b))
                << clip.name << " " << info.name << " frame " << f;
          }
          continue;
        }
        const double tv = test::totalVariation(y);
        EXPECT_GE(tv, lastTv) << clip.name << " " << info.name << " Free " << e;
        lastTv = tv;
      }
      if (freeRegion(info.number) != FreeRegion::kNone && test::maxMagnitude(x) > 0 &&
          lastTv > 1.5 * test::totalVariation(x)) {
        ++grown;
      }
    }
  }
  EXPECT_GE(grown, 20);  // most moving brow, lip-corner and cheek channels of the 11 clips
}

}  // namespace
}  // namespace facemote
