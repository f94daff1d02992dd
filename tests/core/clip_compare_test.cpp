// compareClipValues (facemote compare): the differences it finds are the ones put in, spans are
// listed up to kMaxListedSpans and counted beyond, and a clip equals itself.
#include "core_cpu/clip_compare.h"

#include <gtest/gtest.h>

#include "tests/core/modifier_test_support.h"

namespace facemote {
namespace {

TEST(ClipCompare, AClipEqualsItself) {
  for (const Clip& clip : test::realClipData()) {
    const ClipDifference d = compareClipValues(clip, clip);
    EXPECT_TRUE(d.same()) << clip.name;
    EXPECT_NE(formatDifference(d, "a", "b").find("the same values"), std::string::npos);
  }
}

TEST(ClipCompare, FindsTheLargestAndMeanDifferenceAndTheirFrames) {
  const Clip& a = test::realClipData()[1];
  Clip b = a;
  b.value(10, test::kOpenJaw) += 5;
  b.value(11, test::kOpenJaw) += 2;
  b.value(40, test::kOpenJaw) -= 1;
  const ClipDifference d = compareClipValues(a, b);
  ASSERT_EQ(d.faps.size(), 1u);
  const FapDifference& f = d.faps[0];
  EXPECT_EQ(f.fap, test::kOpenJaw);
  EXPECT_EQ(f.maxDiff, 5);
  EXPECT_EQ(f.maxFrame, 10);
  EXPECT_DOUBLE_EQ(f.meanDiff, 8.0 / a.frames);
  EXPECT_EQ(f.valueFrames, 3);
  const std::vector<std::pair<int, int>> spans{{10, 11}, {40, 40}};
  EXPECT_EQ(f.spans, spans);
  EXPECT_EQ(f.moreSpans, 0u);
  EXPECT_NE(formatDifference(d, "a", "b").find("3 open_jaw: max 5 at frame 10"), std::string::npos);
}

TEST(ClipCompare, ListsTheFirstSpansAndCountsTheRest) {
  const Clip& a = test::realClipData()[1];
  Clip b = a;
  for (int f = 0; f < 40; f += 2) b.value(f, test::kOpenJaw) += 1;  // 20 one-frame spans
  b.setMasked(60, test::kOpenJaw, !a.masked(60, test::kOpenJaw));   // and a mask difference
  const FapDifference f = compareClipValues(a, b).faps.at(0);
  EXPECT_EQ(f.spans.size(), kMaxListedSpans);
  EXPECT_EQ(f.moreSpans, 21 - kMaxListedSpans);
  EXPECT_EQ(f.maskFrames, 1);
  EXPECT_NE(formatDifference(compareClipValues(a, b), "a", "b").find("and 13 more spans"),
            std::string::npos);
}

}  // namespace
}  // namespace facemote
