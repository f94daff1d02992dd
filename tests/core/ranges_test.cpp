// Movement ranges: derived from masked-in values only, saved and loaded losslessly, validated, and
// applied by Step C without ever narrowing what the input already does.
#include "core_cpu/ranges.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core_cpu/error.h"
#include "tests/core/modifier_test_support.h"

namespace facemote {
namespace {

using test::kOpenJaw;

TEST(Ranges, DeriveUsesMaskedInValuesOnly) {
  Clip clip;
  clip.resize(4);
  const float jaw[] = {5, -3, 100, 7};
  for (int f = 0; f < 4; ++f) {
    clip.value(f, kOpenJaw) = jaw[f];
    clip.setMasked(f, kOpenJaw, f != 2);  // the 100 is masked out
  }
  const Ranges r = deriveRanges({clip});
  ASSERT_TRUE(r.range[kOpenJaw - 1].has_value());
  EXPECT_EQ(*r.range[kOpenJaw - 1], (std::pair<double, double>{-3, 7}));
  EXPECT_FALSE(r.range[test::kCloseTLEyelid - 1].has_value());  // never masked in
}

TEST(Ranges, DeriveCoversEveryRealClip) {
  const Ranges r = deriveRanges(test::realClipData());
  for (const Clip& clip : test::realClipData()) {
    for (int f = 0; f < clip.frames; ++f) {
      if (!clip.masked(f, kOpenJaw)) continue;
      EXPECT_GE(clip.value(f, kOpenJaw), r.range[kOpenJaw - 1]->first);
      EXPECT_LE(clip.value(f, kOpenJaw), r.range[kOpenJaw - 1]->second);
    }
  }
}

TEST(Ranges, SaveAndLoadAreLossless) {
  const Ranges r = deriveRanges(test::allClips());
  const std::string path = test::tempDir() + "/ranges.json";
  saveRanges(r, path);
  EXPECT_EQ(loadRanges(path).range, r.range);
}

void expectRejected(const std::string& text, const std::string& expected) {
  try {
    parseRanges(text, "r.json");
    ADD_FAILURE() << "accepted " << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("r.json: " + expected), std::string::npos) << e.what();
  }
}

TEST(Ranges, ValidationNamesFileAndPath) {
  expectRejected(R"({"version":1,"ranges":{"open_jaw":[5,-5]}})", "ranges.open_jaw: lo 5");
  expectRejected(R"({"version":1,"ranges":{"open_jaw":[1]}})",
                 "ranges.open_jaw: expected [lo, hi]");
  expectRejected(R"({"version":1,"ranges":{"open_jaw":[0,"x"]}})",
                 "ranges.open_jaw.1: expected a number");
  expectRejected(R"({"version":1,"ranges":{"jaw":[0,1]}})", "ranges.jaw: unknown FAP name");
  expectRejected(R"({"version":1,"ranges":{"viseme":[0,1]}})", "ranges.viseme: high-level FAP");
  expectRejected(R"({"version":2,"ranges":{}})", "version: expected 1");
  expectRejected(R"({"version":1,"ranges":{"open_jaw":[0,1e400]}})", "not valid JSON");
  expectRejected(R"({"version":1})", "ranges: missing");
  EXPECT_THROW(loadRanges(test::tempDir() + "/absent.json"), InputError);
}

TEST(Ranges, CaricatureWidensAndNeverNarrows) {
  Ranges r;
  r.range[kOpenJaw - 1] = {-10, 20};
  r.range[test::kLowerTMidlip - 1] = {5, 8};  // a range that excludes neutral
  r.caricature = 2;
  EXPECT_EQ(*caricatureBounds(r, kOpenJaw), (std::pair<double, double>{-20, 40}));
  EXPECT_EQ(*caricatureBounds(r, test::kLowerTMidlip), (std::pair<double, double>{5, 16}));
  EXPECT_FALSE(caricatureBounds(r, test::kRaiseBMidlip).has_value());
  EXPECT_THROW(validateCaricature(0.9), InputError);
  EXPECT_THROW(validateCaricature(std::numeric_limits<double>::quiet_NaN()), InputError);
}

TEST(Ranges, StepCClampsToTheModelButNotBelowTheInput) {
  // Ranges derived from the clip itself: Strong enlarges the jaw beyond them, Step C clamps it
  // back to exactly the input's own extremes; caricature 1.2 lets it grow to 1.2x.
  const Clip& clip = test::realClipData()[1];
  Model model = test::defaultModel();
  model.ranges = deriveRanges({clip});
  const std::vector<double> x = test::channel(clip, kOpenJaw);
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  const Clip out = modifyClip(clip, {0, 1, 0, 0}, model);
  const std::vector<double> y = test::channel(out, kOpenJaw);
  EXPECT_EQ(*std::max_element(y.begin(), y.end()), *hi);  // exact: the clamp bound is x's max
  EXPECT_GE(*std::min_element(y.begin(), y.end()), *lo);
  model.ranges->caricature = 1.2;
  const std::vector<double> z = test::channel(modifyClip(clip, {0, 1, 0, 0}, model), kOpenJaw);
  EXPECT_GT(*std::max_element(z.begin(), z.end()), *hi);
  // 1.2 * hi, rounded to float: the clamp bound itself.
  EXPECT_LE(*std::max_element(z.begin(), z.end()), static_cast<float>(1.2 * *hi));
}

}  // namespace
}  // namespace facemote
