// validateClip: every run's check of every clip. A flat pass decides; an error names the first
// value not finite in frame order, or the first frame and FAP of the largest magnitude, and
// values of FAPs the modifier never touches are not checked.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core_cpu/error.h"
#include "tests/core/modifier_test_support.h"

namespace facemote {
namespace {

constexpr int kRaiseLCornerlipO = 59;  // in the last run of affected FAPs, 48-60
constexpr int kPullREar = 68;          // not affected

Clip validClip(int frames) {
  Clip clip;
  clip.resize(frames);
  for (int f = 0; f < frames; ++f)
    for (int fap : affectedFaps()) clip.value(f, fap) = static_cast<float>((f * 7 + fap) % 200);
  return clip;
}

std::string validationError(const Clip& clip) {
  try {
    validateClip(clip, test::defaultModel(), "c.fap");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ValidateClip, AcceptsFiniteValuesWithinTheBound) {
  EXPECT_EQ(validationError(validClip(1000)), "");
  EXPECT_EQ(validationError(validClip(0)), "");
}

TEST(ValidateClip, NamesTheFirstValueNotFiniteInFrameOrder) {
  for (const float bad :
       {std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::infinity()}) {
    Clip clip = validClip(500);
    clip.value(321, kRaiseLCornerlipO) = bad;
    clip.value(321, test::kRaiseLIEyebrow) = bad;  // earlier in the frame: this one is named
    clip.value(400, test::kOpenJaw) = bad;
    EXPECT_NE(validationError(clip).find(
                  "frame 321, raise_l_i_eyebrow: the value is not a finite number"),
              std::string::npos)
        << validationError(clip);
  }
}

TEST(ValidateClip, IgnoresFapsTheModifierNeverTouches) {
  Clip clip = validClip(50);
  clip.value(10, kPullREar) = std::numeric_limits<float>::infinity();
  clip.value(11, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(validationError(clip), "");
}

TEST(ValidateClip, NamesTheFirstFrameOfTheLargestMagnitude) {
  Clip clip = validClip(300);
  clip.value(120, test::kCloseTLEyelid) = -3e38f;
  clip.value(250, test::kOpenJaw) = 3e38f;  // as large, later: not named
  clip.value(90, test::kOpenJaw) = 2e38f;
  const std::string error = validationError(clip);
  EXPECT_NE(error.find("frame 120, close_t_l_eyelid: the value 3e+38 could become"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace facemote
