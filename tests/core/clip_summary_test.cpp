// `facemote info`'s summary: on the real beg.fap and on every shared dialect.
#include "core_cpu/clip_summary.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core_cpu/fap_io.h"
#include "tests/test_data.h"

namespace facemote {
namespace {

const FapSummary* find(const ClipSummary& s, int fap) {
  auto it = std::find_if(s.animated.begin(), s.animated.end(),
                         [fap](const FapSummary& f) { return f.fap == fap; });
  return it == s.animated.end() ? nullptr : &*it;
}

ClipSummary summarizeFile(const std::string& name) {
  const std::string path = test::sharedDataDir() + "/" + name;
  return summarizeClip(readFap(path), path);
}

// beg.fap as the README describes it: 107 frames at 25 fps, 48 animated FAPs, the top eyelids
// masked in only for the six frames of one blink that closes them fully (1024 IRISD).
TEST(ClipSummary, BegFap) {
  const ClipSummary s = summarizeFile("xface/beg.fap");
  EXPECT_EQ(s.frames, 107);
  EXPECT_NEAR(s.fps, 25.0, 1e-9);
  EXPECT_NEAR(s.seconds, 4.28, 1e-9);
  EXPECT_EQ(s.dialect.maskWidth, 68);
  EXPECT_TRUE(s.dialect.crlf);
  EXPECT_TRUE(s.dialect.trailingSpaces);
  EXPECT_FALSE(s.dialect.decimals);
  EXPECT_FALSE(s.dialect.comments);
  EXPECT_EQ(s.visemeFrames, 0);
  EXPECT_EQ(s.expressionFrames, 0);
  EXPECT_EQ(s.animated.size(), 48u);
  for (int eyelid : {19, 20}) {
    const FapSummary* f = find(s, eyelid);
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(f->maskedFrames, 6);
    EXPECT_EQ(f->max, 1024.0f);  // parsed from the integer text "1024": exact
    EXPECT_EQ(f->min, 0.0f);
  }
  const FapSummary* jaw = find(s, 3);
  ASSERT_NE(jaw, nullptr);
  EXPECT_EQ(jaw->maskedFrames, 107);
  EXPECT_EQ(jaw->min, -7.0f);
  EXPECT_EQ(jaw->max, 313.0f);
  EXPECT_EQ(find(s, 27), nullptr) << "thrust_l_eyeball is never masked in";
}

TEST(ClipSummary, DialectsAreReported) {
  const ClipSummary greta = summarizeFile("dialects/greta-69mask.fap");
  EXPECT_EQ(greta.dialect.maskWidth, 69);
  EXPECT_FALSE(greta.dialect.crlf);
  const ClipSummary decimals = summarizeFile("dialects/decimal-values-2997fps.fap");
  EXPECT_TRUE(decimals.dialect.decimals);
  EXPECT_FALSE(decimals.dialect.trailingSpaces);
  EXPECT_NEAR(decimals.fps, 29.97, 1e-9);
  const ClipSummary high = summarizeFile("dialects/high-level-and-comments.fap");
  EXPECT_TRUE(high.dialect.comments);
  EXPECT_GT(high.visemeFrames, 0);
  EXPECT_LT(high.visemeFrames, high.frames);
  EXPECT_GT(high.expressionFrames, 0);
}

TEST(ClipSummary, FormatHasTimingDialectAndOneRowPerAnimatedFap) {
  const ClipSummary s = summarizeFile("xface/beg.fap");
  const std::string text = formatSummary(s);
  for (const char* line :
       {"  frames: 107\n", "  fps: 25\n", "  duration: 4.28 s\n", "CRLF line endings",
        "trailing spaces", "integer values", "  animated FAPs: 48\n"}) {
    EXPECT_NE(text.find(line), std::string::npos) << "missing '" << line << "' in\n" << text;
  }
  EXPECT_NE(text.find("   19  close_t_l_eyelid       IRISD          0      1024       6\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 9 + 48);
}

}  // namespace
}  // namespace facemote
