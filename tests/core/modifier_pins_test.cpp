// What docs/algorithm.md pins that an independent implementation had to guess: Step C's input
// range is taken over every frame of the held input (masked-out frames too, so 0 before a FAP's
// first masked-in frame counts), ranges are per FAP, never shared with the left partner as the
// functions are, and the figure quoted for Sustained at joy.fap's first frame.
#include <gtest/gtest.h>

#include <cmath>

#include "core_cpu/modifier.h"
#include "core_cpu/ranges.h"
#include "tests/core/modifier_test_support.h"

namespace facemote {
namespace {

constexpr int kRaiseLCornerlip = 12;
constexpr int kRaiseRCornerlip = 13;

// Ten frames: `fap` masked out (held 0) on frames 0-4, masked in at 100..140 on frames 5-9.
Clip lateMaskedClip(std::initializer_list<int> faps) {
  Clip clip;
  clip.resize(10);
  for (int fap : faps) {
    for (int f = 5; f < 10; ++f) {
      clip.setMasked(f, fap, true);
      clip.value(f, fap) = static_cast<float>(100 + 10 * (f - 5));
    }
  }
  return clip;
}

TEST(StepCPins, TheInputsOwnRangeRunsOverEveryHeldFrame) {
  // The model allows [150, 160]; Light shrinks the jaw below 100. Over masked-in values only the
  // lower bound would be min(150, 100) = 100; over every held frame it is min(150, 0) = 0, so the
  // shrunk values stay as Step M made them.
  const Clip clip = lateMaskedClip({test::kOpenJaw});
  Model model = test::defaultModel();
  model.ranges.emplace();
  model.ranges->range[test::kOpenJaw - 1] = std::pair{150.0, 160.0};
  const Effort light{0, -1, 0, 0};
  const LinearFunction m = modulation(model.tables, test::kOpenJaw, light);
  ASSERT_LT(m.a * 100 + m.b, 100) << "Light no longer shrinks the jaw: pick another element";
  const Clip out = modifyClip(clip, light, model);
  EXPECT_FLOAT_EQ(out.value(5, test::kOpenJaw), static_cast<float>(m.a * 100 + m.b));
  // The upper bound is max(160, 140) = 160: Strong, enlarging 140, is clamped to it.
  const Clip strong = modifyClip(clip, {0, 1, 0, 0}, model);
  EXPECT_FLOAT_EQ(strong.value(9, test::kOpenJaw), 160.0f);
}

TEST(StepCPins, RangesArePerFapNotSharedWithTheLeftPartner) {
  // Left and right corner lips move the same; only the left one has a narrow range. The right one
  // is clamped by its own (wide) range, not its left partner's, though it uses the left's function.
  const Clip clip = lateMaskedClip({kRaiseLCornerlip, kRaiseRCornerlip});
  Model model = test::defaultModel();
  model.ranges.emplace();
  model.ranges->range[kRaiseLCornerlip - 1] = std::pair{0.0, 140.0};
  model.ranges->range[kRaiseRCornerlip - 1] = std::pair{0.0, 1000.0};
  const Effort strong{0, 1, 0, 0};
  const LinearFunction m = modulation(model.tables, kRaiseRCornerlip, strong);
  ASSERT_GT(m.a * 140 + m.b, 140) << "Strong no longer enlarges the corner lips";
  const Clip out = modifyClip(clip, strong, model);
  EXPECT_FLOAT_EQ(out.value(9, kRaiseLCornerlip), 140.0f);
  EXPECT_FLOAT_EQ(out.value(9, kRaiseRCornerlip), static_cast<float>(m.a * 140 + m.b));
}

TEST(SustainedPins, JoysFirstFrameAtFullSustainedIsTheDocumentedValue) {
  // joy.fap's corner lips rise from 0 over the first 0.4 s; the clamped taps spread that rise into
  // frame 0 (docs/algorithm.md, Step T): raise_l_cornerlip's first frame is written as 34.
  const Clip& joy = test::realClipData()[5];
  ASSERT_EQ(joy.value(0, kRaiseLCornerlip), 0);
  const Clip out = modifyClip(joy, {0, 0, -1, 0}, test::defaultModel());
  EXPECT_EQ(std::round(out.value(0, kRaiseLCornerlip)), 34);
  EXPECT_EQ(std::round(out.value(0, kRaiseRCornerlip)), 34);
}

}  // namespace
}  // namespace facemote
