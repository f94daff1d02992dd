// The --masks widen rule a frame at a time (core_cpu/frame_mask.h), which widenMasks and the FAP
// text share: an affected FAP is masked in where the input has it, where it differs, and on the
// frame after; an unaffected one keeps the input's mask whatever differs.
#include "core_cpu/frame_mask.h"

#include <gtest/gtest.h>

#include <limits>

#include "core_cpu/fap_table.h"

namespace facemote {
namespace {

int firstFap(bool affected) {
  for (const FapInfo& info : fapTable())
    if (info.affected == affected && info.number > 2) return info.number;
  return 0;
}

TEST(MaskWidening, AnAffectedFapIsInWhereItDiffersAndOnTheFrameAfter) {
  const int fap = firstFap(true);
  ASSERT_NE(fap, 0);
  FrameMask differs;
  differs.set(fap);
  MaskWidening widening;
  EXPECT_FALSE(widening.next({}, {}).has(fap));      // before: as the input (out)
  EXPECT_TRUE(widening.next({}, differs).has(fap));  // differs
  EXPECT_TRUE(widening.next({}, differs).has(fap));
  EXPECT_TRUE(widening.next({}, {}).has(fap));   // the frame after the run
  EXPECT_FALSE(widening.next({}, {}).has(fap));  // then the input's again
  FrameMask input;
  input.set(fap);
  EXPECT_TRUE(widening.next(input, {}).has(fap));  // the input's own mask stays
}

TEST(MaskWidening, AnUnaffectedFapKeepsTheInputsMask) {
  const int fap = firstFap(false);
  ASSERT_NE(fap, 0);
  FrameMask differs;
  differs.set(fap);
  MaskWidening widening;
  EXPECT_FALSE(widening.next({}, differs).has(fap));
  EXPECT_FALSE(widening.next({}, {}).has(fap));
  FrameMask input;
  input.set(fap);
  EXPECT_TRUE(widening.next(input, differs).has(fap));
}

TEST(MaskWidening, FapsAbove64AndNaNDifferences) {
  EXPECT_TRUE(affectedMask().has(68) == fapInfo(68).affected);
  float a[kFapCount] = {};
  float b[kFapCount] = {};
  b[67] = 1.0f;                                     // FAP 68
  a[10] = std::numeric_limits<float>::quiet_NaN();  // FAP 11: NaN differs from itself
  b[10] = a[10];
  const FrameMask differs = differingValues(a, b);
  EXPECT_TRUE(differs.has(68));
  EXPECT_TRUE(differs.has(11));
  EXPECT_FALSE(differs.has(12));
  EXPECT_EQ(differs.low & ~(std::uint64_t{1} << 10), 0u);
  EXPECT_EQ(differs.high, std::uint64_t{1} << 3);
}

}  // namespace
}  // namespace facemote
