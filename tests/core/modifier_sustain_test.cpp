// Sustained at any rate (docs/algorithm.md, Step T): up to 61 fps it is exactly the window-4 box
// filter applied rho times; above, the passes past kSustainLevelPasses spread their taps, and the
// filter still smooths the same seconds (its variance is 1.25 rho frames^2) with at most
// kSustainLevels * kSustainLevelPasses passes of 4 taps, whatever the rate and the tables.
#include <gtest/gtest.h>

#include <numeric>

#include "tests/core/modifier_test_support.h"

namespace facemote {
namespace {

// Sustain as it was before the levels (commit 1155aaa): floor(rho) window-4 passes, then the
// fractional one. Up to kSustainLevelPasses the levels must give exactly this, bit for bit.
std::vector<double> window4Only(std::vector<double> y, double repeats) {
  const int whole = static_cast<int>(std::floor(repeats));
  const double phi = repeats - whole;
  std::vector<double> scratch(y.size());
  for (int pass = 0; pass < whole; ++pass) {
    boxPass(y, scratch, pass);
    y = scratch;
  }
  if (phi > 0) {
    boxPass(y, scratch, whole);
    for (size_t f = 0; f < y.size(); ++f) y[f] = (1.0 - phi) * y[f] + phi * scratch[f];
  }
  return y;
}

double repeatsAt(double fps, double strength = 1, double k25 = 12) {
  Constants c;
  c.sustainedK25 = k25;
  return sustainedRepeats(c, strength, fps);
}

TEST(ModifierSustain, UpTo61FpsItIsTheWindow4FilterBitForBit) {
  EXPECT_LE(repeatsAt(61), kSustainLevelPasses);  // default tables, full Sustained
  for (const Clip& clip : test::allClips()) {
    for (double fps : {25.0, 29.97, 30.0, 50.0, 60.0, 61.0}) {
      for (double strength : {1.0, 0.37, 0.01}) {
        const double rho = repeatsAt(fps, strength);
        EXPECT_EQ(sustainLevels(rho), (SustainLevels{rho, 0, 0, 0, 0}));
        std::vector<double> y = test::channel(clip, test::kOpenJaw);
        const std::vector<double> expected = window4Only(y, rho);
        sustain(y, rho);
        EXPECT_EQ(y, expected) << clip.name << " at " << fps << " fps, strength " << strength;
      }
    }
  }
}

TEST(ModifierSustain, LevelsFillInTurnAndCoverEveryAcceptedInput) {
  const double most = repeatsAt(kMaxFps, 1, kMaxSustainedK25);  // 1.6e6 window-4 passes
  for (double rho : {0.0, 0.5, 72.0, 72.5, 1224.0, 19200.0, 3.3e5, most}) {
    const SustainLevels levels = sustainLevels(rho);
    double worth = 0, passes = 0;
    for (int j = 0; j < kSustainLevels; ++j) {
      EXPECT_LE(levels[j], kSustainLevelPasses) << rho;
      if (j > 0 && levels[j] > 0) {
        EXPECT_EQ(levels[j - 1], kSustainLevelPasses) << rho;
      }
      worth += levels[j] * std::pow(16.0, j);
      passes += std::ceil(levels[j]);
    }
    EXPECT_NEAR(worth, rho, 1e-9 * rho) << "capped at rho " << rho;  // never capped
    EXPECT_LE(passes, kSustainLevels * kSustainLevelPasses) << rho;
  }
  EXPECT_EQ(sustainLevels(19200), (SustainLevels{72, 72, 17976.0 / 256, 0, 0}));  // 1000 fps
}

// Level 1's spread pass after a window-4 pass is one pass of a box 16 frames wide (taps -8..7):
// "widening the box", away from the clip's edges.
TEST(ModifierSustain, ASpreadPassWidensTheBox) {
  std::vector<double> x(200), box(200), spread(200);
  for (size_t f = 0; f < x.size(); ++f) x[f] = std::sin(0.37 * f) + 0.01 * f * f;
  boxPass(x, box, 0);
  spreadBoxPass(box, spread, sustainStride(1));
  for (int f = 20; f < 180; ++f) {
    const double wide = std::accumulate(x.begin() + f - 8, x.begin() + f + 8, 0.0) / 16;
    EXPECT_NEAR(spread[f], wide, 1e-12 * std::abs(wide) + 1e-12) << f;
  }
}

// The mean and variance of `y` as a distribution over frames.
std::pair<double, double> moments(const std::vector<double>& y) {
  double sum = 0, mean = 0, square = 0;
  for (size_t f = 0; f < y.size(); ++f) {
    sum += y[f];
    mean += y[f] * f;
  }
  mean /= sum;
  for (size_t f = 0; f < y.size(); ++f) square += y[f] * (f - mean) * (f - mean);
  return {mean, square / sum};
}

// The same Sustained smooths the same seconds at any rate: the impulse response's variance is
// 1.25 rho frames^2 (rho grows with fps^2), up to 1/16 frame^2 from level 0's fractional pass,
// whose taps are off-centre by half a frame (docs/algorithm.md).
TEST(ModifierSustain, ItSmoothsTheSameSecondsAtAnyRate) {
  for (double fps : {25.0, 60.0, 120.0, 240.0, 1000.0}) {
    for (double strength : {1.0, 0.37}) {
      for (double k25 : {12.0, kMaxSustainedK25}) {
        const double rho = repeatsAt(fps, strength, k25);
        // 16 sigma either side: the response's tails there are far below double's precision.
        std::vector<double> y(2 * static_cast<size_t>(16 * std::sqrt(1.25 * rho)) + 64, 0.0);
        y[y.size() / 2] = 1;
        sustain(y, rho);
        const auto [mean, variance] = moments(y);
        EXPECT_NEAR(variance, 1.25 * rho, 1.0 / 16 + 1e-9 * rho)
            << fps << " fps, strength " << strength << ", K25 " << k25;
        EXPECT_NEAR(mean, y.size() / 2, 0.5) << fps << " fps";
      }
    }
  }
}

}  // namespace
}  // namespace facemote
