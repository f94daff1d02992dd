// The FAP table is consistent: partners pair up, primaries and the affected set are as documented.
#include <gtest/gtest.h>

#include <set>

#include "core_cpu/fap_table.h"

namespace facemote {
namespace {

TEST(FapTable, NumbersAndNamesAreUniqueAndOrdered) {
  std::set<std::string_view> names;
  for (int n = 1; n <= kFapCount; ++n) {
    EXPECT_EQ(fapInfo(n).number, n);
    EXPECT_TRUE(names.insert(fapInfo(n).name).second) << fapInfo(n).name;
    EXPECT_EQ(fapByName(fapInfo(n).name), n);
  }
  EXPECT_FALSE(fapByName("raise_l_l_eyebrow").has_value());
}

TEST(FapTable, EveryLeftFapHasARightPartnerOfTheSameUnitAndGroup) {
  for (const FapInfo& f : fapTable()) {
    const FapInfo& m = fapInfo(f.mirror);
    EXPECT_EQ(m.mirror, f.number) << f.name;
    EXPECT_EQ(m.unit, f.unit) << f.name;
    EXPECT_EQ(m.group, f.group) << f.name;
    EXPECT_EQ(m.affected, f.affected) << f.name;
    EXPECT_EQ(m.bidirectional, f.bidirectional) << f.name;
    if (f.side == Side::kLeft) {
      EXPECT_EQ(m.side, Side::kRight) << f.name;
    }
    if (f.side == Side::kCentre) {
      EXPECT_EQ(f.mirror, f.number) << f.name;
    }
  }
}

TEST(FapTable, GroupsMatchTheStandard) {
  const int firstOfGroup[] = {1, 3, 19, 31, 39, 43, 48, 51, 61, 65, 69};
  for (int g = 1; g <= 10; ++g) {
    for (int n = firstOfGroup[g - 1]; n < firstOfGroup[g]; ++n) EXPECT_EQ(fapInfo(n).group, g);
  }
}

TEST(FapTable, AffectedSetExcludesTongueNoseEarsPupilsAndHighLevel) {
  int affected = 0;
  for (const FapInfo& f : fapTable()) {
    const bool excluded = f.group == 1 || f.group == 6 || f.group == 9 || f.group == 10 ||
                          f.name.find("pupil") != std::string_view::npos;
    EXPECT_EQ(f.affected, !excluded) << f.name;
    affected += f.affected;
  }
  EXPECT_EQ(affected, 51);  // docs/algorithm.md explains why not the paper's 47
}

TEST(FapTable, EightPrimariesAreTheLeftSidedOnesOfThePaper) {
  const char* names[] = {
      "open_jaw",          "lower_t_midlip",   "raise_b_midlip",    "stretch_l_cornerlip",
      "raise_l_cornerlip", "close_t_l_eyelid", "raise_l_i_eyebrow", "squeeze_l_eyebrow"};
  int primaries = 0;
  for (int i = 0; i < kPrimaryCount; ++i) {
    EXPECT_EQ(fapInfo(primaryFap(i)).name, names[i]);
    EXPECT_EQ(fapInfo(primaryFap(i)).primary, i);
    EXPECT_NE(fapInfo(primaryFap(i)).side, Side::kRight);
  }
  for (const FapInfo& f : fapTable()) primaries += f.primary >= 0;
  EXPECT_EQ(primaries, kPrimaryCount);
}

}  // namespace
}  // namespace facemote
