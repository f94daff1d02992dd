// Counts and numbers in messages (core_cpu/text_format.h), and the messages that use them.
#include <gtest/gtest.h>

#include "core_cpu/effort.h"
#include "core_cpu/error.h"
#include "core_cpu/text_format.h"

namespace facemote {
namespace {

TEST(TextFormat, CountsAgreeWithTheirNouns) {
  EXPECT_EQ(countText(0, "job"), "0 jobs");
  EXPECT_EQ(countText(1, "job"), "1 job");
  EXPECT_EQ(countText(2, "job"), "2 jobs");
  EXPECT_EQ(countText(1, "entry", "entries"), "1 entry");
  EXPECT_EQ(countText(3, "entry", "entries"), "3 entries");
}

TEST(TextFormat, NumbersAreShortAndSmallOnesAreNotZero) {
  EXPECT_EQ(numberText(1.5), "1.5");
  EXPECT_EQ(numberText(1024), "1024");
  EXPECT_EQ(numberText(1e-7), "1e-07");
  EXPECT_EQ(numberText(-0.0), "0");
  EXPECT_EQ(numberText(3.14159265, 3), "3.14");
}

TEST(TextFormat, AnEffortOutsideItsRangeIsNamedShortly) {
  try {
    validate(Effort{1.5f, 0, 0, 0}, "parameters");
    FAIL() << "1.5 was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "parameters: space = 1.5 is outside [-1, 1]");
  }
}

}  // namespace
}  // namespace facemote
