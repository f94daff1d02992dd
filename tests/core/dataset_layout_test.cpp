// The NumPy dataset's layout: the affected columns are the FAP table's, each job's values are
// exactly what its FAP file holds (checked by formatting and parsing real outputs), masks and row
// offsets, and the rounding a FAP file applies.
#include "core_cpu/dataset_layout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core_cpu/fap_io.h"
#include "core_cpu/modifier.h"
#include "core_cpu/tables.h"
#include "tests/test_data.h"

namespace facemote {
namespace {

TEST(AffectedFaps, AreTheTablesAffectedFapsAscending) {
  const std::vector<int>& faps = affectedFaps();
  ASSERT_EQ(faps.size(), 51u);
  for (std::size_t i = 0; i < faps.size(); ++i) {
    EXPECT_TRUE(fapInfo(faps[i]).affected) << faps[i];
    if (i > 0) {
      EXPECT_LT(faps[i - 1], faps[i]);
    }
  }
  int unaffected = 0;
  for (int fap = 1; fap <= kFapCount; ++fap) unaffected += fapInfo(fap).affected ? 0 : 1;
  EXPECT_EQ(unaffected, 17);
}

TEST(RowOffsets, AreRunningSumsWithOneMoreEntry) {
  EXPECT_EQ(rowOffsets(std::vector<int>{}), (std::vector<std::uint64_t>{0}));
  EXPECT_EQ(rowOffsets(std::vector<int>{107, 0, 108, 1}),
            (std::vector<std::uint64_t>{0, 107, 107, 215, 216}));
}

TEST(FapFileValue, RoundsHalfAwayFromZeroWithoutNegativeZero) {
  EXPECT_EQ(fapFileValue(0.5f), 1.0f);
  EXPECT_EQ(fapFileValue(-0.5f), -1.0f);
  EXPECT_EQ(fapFileValue(2.5f), 3.0f);
  EXPECT_EQ(fapFileValue(0.49999997f), 0.0f);  // a naive x + 0.5 would give 1
  EXPECT_FALSE(std::signbit(fapFileValue(-0.4f)));
  EXPECT_EQ(fapFileValue(-123456.5f), -123457.0f);
  EXPECT_EQ(fapFileValue(1e30f), 1e30f);
  EXPECT_THROW(fapFileValue(std::numeric_limits<float>::quiet_NaN()), std::invalid_argument);
}

// On every real clip under a few settings: the affected values are what the written FAP file
// reads back as, on every masked-in frame, and the mask is the clip's.
TEST(AffectedValues, AreWhatTheFapFileHolds) {
  const Model model{defaultTables(), std::nullopt};
  const std::vector<Effort> settings{
      {0, 0, 0, 0}, {-1, 0, -1, 0}, {0.5f, 1, 0, 0}, {0.3f, -0.7f, 0.9f, -1}};
  const std::vector<int>& faps = affectedFaps();
  for (const std::string& path : test::realClips()) {
    const Clip clip = readFap(path);
    for (const Effort& effort : settings) {
      const Clip out = modifyClip(clip, effort, model);
      const Clip back = parseFap(formatFap(out), path);
      const std::vector<float> values = affectedValues(out);
      ASSERT_EQ(values.size(), static_cast<std::size_t>(out.frames) * faps.size());
      for (int f = 0; f < out.frames; ++f) {
        for (std::size_t k = 0; k < faps.size(); ++k) {
          if (!out.masked(f, faps[k])) continue;
          ASSERT_EQ(values[f * faps.size() + k], back.value(f, faps[k]))
              << path << " frame " << f << " FAP " << faps[k];
        }
      }
      const auto mask = maskValues(out);
      for (std::size_t i = 0; i < static_cast<std::size_t>(out.frames) * kFapCount; ++i)
        ASSERT_EQ(mask[i], clip.mask.test(i)) << path << " mask bit " << i;
    }
  }
}

}  // namespace
}  // namespace facemote
