// The compact clip: masks as bits and FAP 1/2 fields only where set behave as the plain arrays
// they replace (what is set reads back, resizing keeps frames, equality means equal content).
#include "core_cpu/clip.h"

#include <gtest/gtest.h>

#include "core_cpu/fap_io.h"
#include "tests/test_data.h"

namespace facemote {
namespace {

TEST(ClipMask, EveryBitReadsBackAndResizingKeepsTheFirstFrames) {
  Clip clip;
  clip.resize(3);
  for (int f = 0; f < 3; ++f) {
    for (int fap = 1; fap <= kFapCount; ++fap) clip.setMasked(f, fap, (f * 7 + fap) % 3 == 0);
  }
  for (int f = 0; f < 3; ++f) {
    for (int fap = 1; fap <= kFapCount; ++fap) {
      ASSERT_EQ(clip.masked(f, fap), (f * 7 + fap) % 3 == 0) << "frame " << f << " FAP " << fap;
    }
  }
  Clip longer = clip;
  longer.resize(5);
  for (int fap = 1; fap <= kFapCount; ++fap) {
    EXPECT_EQ(longer.masked(2, fap), clip.masked(2, fap)) << "FAP " << fap;
    EXPECT_FALSE(longer.masked(3, fap)) << "FAP " << fap;
  }
}

TEST(ClipMask, ShrinkingClearsTheDroppedBitsSoEqualityMeansEqualMasks) {
  Clip a;
  a.resize(1);
  Clip b = a;
  b.resize(2);
  b.setMasked(1, 1, true);  // bit 68: in the same 64-bit word as frame 0's last bits
  b.resize(1);
  EXPECT_EQ(a.mask, b.mask);
  b.resize(2);
  EXPECT_FALSE(b.masked(1, 1));
}

// setBits sets exactly the bits of its word at any offset, across a word boundary or not, and
// leaves every other bit as it was.
TEST(ClipMask, SetBitsSetsAWordOfBitsAtAnyOffset) {
  constexpr std::uint64_t kBits = 0x8000'0000'0000'0001ull | (0x0F0Full << 20);
  for (std::size_t at = 0; at < 130; ++at) {
    BitArray bits;
    bits.resize(200);
    for (std::size_t i = 0; i < 200; i += 3) bits.set(i, true);  // some bits already set
    BitArray expected = bits;
    for (std::size_t k = 0; k < 64; ++k) {
      if ((kBits >> k) & 1u) expected.set(at + k, true);
    }
    bits.setBits(at, kBits);
    ASSERT_EQ(bits, expected) << "at " << at;
  }
  BitArray last;
  last.resize(70);
  last.setBits(66, 0xFu);  // the last 4 bits: nothing lands past size()
  for (std::size_t i = 0; i < 70; ++i) EXPECT_EQ(last.test(i), i >= 66) << i;
}

TEST(ClipFields, SetFieldsReadBackAndUnsetFramesReadZero) {
  Clip clip;
  clip.resize(10);
  clip.setViseme(7, {1, 2, 3, 4});
  clip.setViseme(2, {5, 6, 7, 8});  // before the last one set: inserted in order
  clip.setExpression(4, {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(clip.viseme(7), (VisemeFields{1, 2, 3, 4}));
  EXPECT_EQ(clip.viseme(2), (VisemeFields{5, 6, 7, 8}));
  EXPECT_EQ(clip.viseme(3), VisemeFields{});
  EXPECT_EQ(clip.expression(4), (ExpressionFields{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(clip.expression(5), ExpressionFields{});
  clip.setViseme(7, {9, 9, 9, 9});
  EXPECT_EQ(clip.viseme(7), (VisemeFields{9, 9, 9, 9}));
}

TEST(ClipFields, EqualityIsEqualContentWhicheverWayItWasSet) {
  Clip a;
  a.resize(4);
  Clip b = a;
  b.setViseme(1, {1, 0, 0, 0});
  EXPECT_FALSE(a.visemes == b.visemes);
  b.setViseme(1, {});  // back to all zero: nothing is stored
  EXPECT_TRUE(a.visemes == b.visemes);
  b.setExpression(3, {0, 0, 0, 0, 0, 1});
  b.resize(3);  // frame 3 dropped with its fields
  EXPECT_TRUE(a.expressions == b.expressions);
}

// The shared file with FAP 1/2 keeps its fields where they are masked in, none elsewhere.
TEST(ClipFields, AParsedClipHoldsFieldsOnlyWhereFap1And2AreMaskedIn) {
  const Clip clip = readFap(test::sharedDataDir() + "/dialects/high-level-and-comments.fap");
  int visemeFrames = 0;
  for (int f = 0; f < clip.frames; ++f) {
    if (!clip.masked(f, 1)) {
      EXPECT_EQ(clip.viseme(f), VisemeFields{}) << "frame " << f;
    }
    if (!clip.masked(f, 2)) {
      EXPECT_EQ(clip.expression(f), ExpressionFields{}) << "frame " << f;
    }
    visemeFrames += clip.masked(f, 1) ? 1 : 0;
  }
  EXPECT_GT(visemeFrames, 0);
  EXPECT_LT(visemeFrames, clip.frames);
}

}  // namespace
}  // namespace facemote
