// resampleClip (`--fps`): on the real clips, up and down. Doubling and halving back returns the
// clip exactly; other rates keep the time span, hit the input exactly where frames coincide, show
// a holding player the interpolated input everywhere, and keep a blink.
#include "core_cpu/resample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core_cpu/error.h"
#include "tests/core/modifier_test_support.h"

namespace facemote {
namespace {

TEST(Resample, DoublingAndHalvingBackReturnsTheClip) {
  for (const Clip& clip : test::realClipData()) {
    const Clip up = resampleClip(clip, 2 * clip.fps, "clip");
    EXPECT_EQ(up.frames, 2 * clip.frames - 1);
    const Clip back = resampleClip(up, clip.fps, "clip");
    EXPECT_EQ(back.frames, clip.frames);
    EXPECT_EQ(back.values, clip.values) << clip.name;
    EXPECT_EQ(back.mask, clip.mask) << clip.name;
  }
}

TEST(Resample, OtherRatesKeepTheSpanAndTheValuesWhereFramesCoincide) {
  for (const Clip& clip : test::realClipData()) {
    for (double fps : {30.0, 29.97, 10.0, 60.0}) {
      const Clip out = resampleClip(clip, fps, "clip");
      const double span = (clip.frames - 1) / clip.fps, outSpan = (out.frames - 1) / fps;
      EXPECT_LE(outSpan, span + 1e-9);
      EXPECT_GT(outSpan, span - 1 / fps);
      EXPECT_EQ(out.fps, fps);
      for (int j = 0; j < out.frames; ++j) {
        const double position = j * clip.fps / fps;
        if (position != std::floor(position)) continue;
        for (int fap = 3; fap <= kFapCount; ++fap) {
          ASSERT_EQ(out.value(j, fap), clip.value(static_cast<int>(position), fap));
          if (clip.masked(static_cast<int>(position), fap)) {
            ASSERT_TRUE(out.masked(j, fap));
          }
        }
      }
    }
  }
}

// What a holding player (MPEG-4) shows of `fap` at each frame.
std::vector<float> holdingReading(const Clip& clip, int fap) {
  std::vector<float> shown(clip.frames);
  float held = 0;
  for (int f = 0; f < clip.frames; ++f)
    shown[f] = held = clip.masked(f, fap) ? clip.value(f, fap) : held;
  return shown;
}

TEST(Resample, AHoldingPlayerShowsTheInterpolatedInputAndMasksStayNearTheInputs) {
  for (const Clip& clip : test::realClipData()) {
    for (double fps : {30.0, 10.0, 7.0}) {
      const Clip out = resampleClip(clip, fps, "clip");
      for (int fap = 3; fap <= kFapCount; ++fap) {
        const std::vector<float> in = holdingReading(clip, fap), shown = holdingReading(out, fap);
        for (int j = 0; j < out.frames; ++j) {
          const double position = j * clip.fps / fps;
          const int f0 = static_cast<int>(std::floor(position));
          const int f1 = std::min(f0 + 1, clip.frames - 1);
          const double w = position - f0;
          ASSERT_EQ(shown[j], static_cast<float>((1 - w) * in[f0] + w * in[f1]))
              << clip.name << ", FAP " << fap << ", frame " << j << " at " << fps << " fps";
          if (clip.masked(f0, fap) || clip.masked(f1, fap)) continue;
          // Masked in away from the input's masked-in frames only to land on the input's value.
          if (out.masked(j, fap)) {
            ASSERT_EQ(out.value(j, fap), in[f0]) << clip.name;
          }
        }
      }
    }
  }
}

TEST(Resample, TheBlinkSurvivesDownsampling) {
  const Clip& beg = test::realClipData()[1];
  const Clip out = resampleClip(beg, 10, "beg.fap");
  int masked = 0;
  float peak = 0;
  for (int j = 0; j < out.frames; ++j) {
    masked += out.masked(j, test::kCloseTLEyelid);
    if (out.masked(j, test::kCloseTLEyelid))
      peak = std::max(peak, out.value(j, test::kCloseTLEyelid));
  }
  EXPECT_GE(masked, 2);
  EXPECT_GT(peak, 512);  // the blink still closes the eye more than half
}

TEST(Resample, RefusesRatesAndSizesOutOfBounds) {
  const Clip& beg = test::realClipData()[1];
  EXPECT_THROW(resampleClip(beg, 0.5, "beg.fap"), InputError);
  EXPECT_THROW(resampleClip(beg, 2000, "beg.fap"), InputError);
  Clip longClip;
  longClip.fps = 1;
  longClip.resize(10'000);
  EXPECT_THROW(resampleClip(longClip, 1000, "long.fap"), InputError);  // 10 M frames
}

}  // namespace
}  // namespace facemote
