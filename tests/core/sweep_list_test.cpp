// `facemote sweep` value lists: both syntaxes, the product's size and order, and each bad list
// rejected with a message that names the option.
#include <gtest/gtest.h>

#include <string>

#include "core_cpu/error.h"
#include "core_cpu/sweep_plan.h"

namespace facemote {
namespace {

// The message parseValueList throws for `text`, or "" when it accepts it.
std::string errorOf(const std::string& text) {
  try {
    parseValueList(text, "--time");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepList, CommaListKeepsOrderAndAcceptsSigns) {
  EXPECT_EQ(parseValueList("0.5,-1,+1, 0", "--space"), (std::vector<float>{0.5f, -1, 1, 0}));
  EXPECT_EQ(parseValueList("-0.25", "--space"), (std::vector<float>{-0.25f}));
}

TEST(SweepList, RangeIsInclusiveAndEvenlySpaced) {
  EXPECT_EQ(parseValueList("-1:1:5", "--flow"), (std::vector<float>{-1, -0.5f, 0, 0.5f, 1}));
  EXPECT_EQ(parseValueList("1:-1:3", "--flow"), (std::vector<float>{1, 0, -1}));
  EXPECT_EQ(parseValueList("0.3:1:1", "--flow"), (std::vector<float>{0.3f}));
  const std::vector<float> thirds = parseValueList("0:1:4", "--flow");
  ASSERT_EQ(thirds.size(), 4u);
  EXPECT_FLOAT_EQ(thirds[1], 1.0f / 3);
  EXPECT_EQ(thirds.back(), 1.0f);  // the stop value exactly, not an accumulated sum
}

TEST(SweepList, BadListsNameTheOptionAndTheText) {
  EXPECT_EQ(errorOf("1.5"), "--time: '1.5' is outside [-1, 1]");
  EXPECT_EQ(errorOf("0,-1.01"), "--time: '-1.01' is outside [-1, 1]");
  EXPECT_EQ(errorOf("abc"), "--time: 'abc' is not a number");
  EXPECT_EQ(errorOf("nan"), "--time: 'nan' is not a number");
  EXPECT_EQ(errorOf("inf"), "--time: 'inf' is not a number");
  EXPECT_EQ(errorOf("0.5,"), "--time: '' is not a number");
  EXPECT_EQ(errorOf(""), "--time: '' is not a number");
  EXPECT_EQ(errorOf("0.5x"), "--time: '0.5x' is not a number");
  EXPECT_EQ(errorOf("+-5"), "--time: '+-5' is not a number");
  EXPECT_EQ(errorOf("+-0.5"), "--time: '+-0.5' is not a number");  // not read as -0.5
  EXPECT_EQ(errorOf("++0.5"), "--time: '++0.5' is not a number");
  EXPECT_EQ(errorOf("1e-400"),
            "--time: '1e-400' underflows: no double is that close to 0 (write 0)");
  EXPECT_EQ(errorOf("-1e-999:1:3"),
            "--time: '-1e-999' underflows: no double is that close to 0 (write 0)");
  EXPECT_EQ(errorOf("1e400"), "--time: '1e400' is outside [-1, 1]");
  EXPECT_EQ(parseValueList("1e-300", "--time"), (std::vector<float>{0.0f}));  // a double, tiny
  EXPECT_EQ(errorOf("0:1"), "--time: expected a,b,c or start:stop:count, got '0:1'");
  EXPECT_EQ(errorOf("0:1:2:3"), "--time: expected a,b,c or start:stop:count, got '0:1:2:3'");
  EXPECT_EQ(errorOf("0:2:3"), "--time: '2' is outside [-1, 1]");
  EXPECT_NE(errorOf("0:1:0").find("the count in '0:1:0' must be an integer from 1"),
            std::string::npos);
  EXPECT_NE(errorOf("0:1:2.5").find("must be an integer"), std::string::npos);
  EXPECT_NE(errorOf("0:1:-3").find("must be an integer"), std::string::npos);
  EXPECT_NE(errorOf("0:1:100001").find("must be an integer"), std::string::npos);
  EXPECT_NE(errorOf("0.5,1,0.5").find("appears twice"), std::string::npos);
  EXPECT_NE(errorOf("0,-0").find("appears twice"), std::string::npos);
  EXPECT_NE(errorOf("0:0:2").find("appears twice"), std::string::npos);
}

TEST(SweepList, ProductHasEveryCombinationSpaceSlowestFlowFastest) {
  const SweepAxes axes{std::vector<float>{-1, 1}, {0}, {0, 0.5f, 1}, {-0.5f, 0.5f}};
  const std::vector<Effort> sets = cartesianProduct(axes);
  ASSERT_EQ(sets.size(), 2u * 1 * 3 * 2);
  EXPECT_EQ(sets.front(), (Effort{-1, 0, 0, -0.5f}));
  EXPECT_EQ(sets[1], (Effort{-1, 0, 0, 0.5f}));
  EXPECT_EQ(sets[2], (Effort{-1, 0, 0.5f, -0.5f}));
  EXPECT_EQ(sets.back(), (Effort{1, 0, 1, 0.5f}));
}

TEST(SweepList, ProductLargerThanTheLimitIsRefused) {
  const std::vector<float> big = parseValueList("-1:1:1000", "--space");
  EXPECT_THROW(cartesianProduct({big, big, big, std::vector<float>{0}}), InputError);
}

TEST(SweepList, RepeatedSetIsRefused) {
  std::vector<Effort> sets = cartesianProduct({std::vector<float>{0, -1}, {0}, {0}, {0}});
  appendDistinct(sets, presetByName("direct-strong"), "--preset direct-strong");
  EXPECT_EQ(sets.size(), 3u);
  try {
    appendDistinct(sets, presetByName("neutral"), "--preset neutral");
    FAIL() << "a repeated set was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--preset neutral repeats a parameter set already in the sweep");
  }
}

}  // namespace
}  // namespace facemote
