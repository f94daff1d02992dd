// The NumPy dataset's layout: the affected columns are the FAP table's, each job's values are
// exactly what its FAP file holds (checked by formatting and parsing real outputs), masks and row
// offsets, the rounding a FAP file applies, and the rows OutputRows makes from computed outputs.
#include "core_cpu/dataset_layout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core_cpu/fap_io.h"
#include "core_cpu/mask_widening.h"
#include "core_cpu/modifier.h"
#include "core_cpu/resample.h"
#include "core_cpu/synth.h"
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

// writtenValue is the nearest integer, ties away from zero, never -0 (std::round in double, which
// is exact here), bit for bit, on every finite float in a sweep of bit patterns and on every half
// and its neighbours up to 2^24; fapFileValue is the same.
TEST(WrittenValue, IsTheNearestIntegerTiesAwayBitForBit) {
  const auto same = [](float v) {
    const float a = writtenValue(v);
    const float b = fapFileValue(v);
    const float expected = static_cast<float>(std::round(static_cast<double>(v)) + 0.0);
    return std::memcmp(&a, &expected, sizeof a) == 0 && std::memcmp(&b, &expected, sizeof b) == 0;
  };
  for (std::uint64_t bits = 0; bits < (std::uint64_t{1} << 32); bits += 997) {
    float v;
    const auto pattern = static_cast<std::uint32_t>(bits);
    std::memcpy(&v, &pattern, sizeof v);
    if (std::isfinite(v)) {
      ASSERT_TRUE(same(v)) << bits;
    }
  }
  for (float half = 0.5f; half < 16777216.0f; half += 1.0f) {
    for (float v : {half, std::nextafter(half, 0.0f), std::nextafter(half, 1e30f)}) {
      ASSERT_TRUE(same(v)) << v;
      ASSERT_TRUE(same(-v)) << -v;
    }
  }
  EXPECT_FALSE(std::signbit(writtenValue(-0.0f)));
  EXPECT_FALSE(std::signbit(writtenValue(-0.3f)));
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  EXPECT_EQ(writtenValue(kInfinity), kInfinity);  // as they are: the writer refuses them
  EXPECT_EQ(writtenValue(-kInfinity), -kInfinity);
  EXPECT_TRUE(std::isnan(writtenValue(std::numeric_limits<float>::quiet_NaN())));
}

// Both ways OutputRows makes rows (on a CPU without AVX-512, both are the portable passes).
constexpr OutputRows::Path kPaths[] = {OutputRows::Path::kFastest, OutputRows::Path::kPortable};

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// `clip` with every third affected FAP masked out (holding its value) on frames [200, 700) and
// [1000, 1030): the real clips mask every frame in, so nothing in them is ever held.
Clip longWithGaps(Clip clip) {
  int nth = 0;
  for (int fap : affectedFaps()) {
    if (nth++ % 3 != 0) continue;
    for (const auto& [first, end] : {std::pair{200, 700}, std::pair{1000, 1030}}) {
      for (int f = first; f < std::min(end, clip.frames); ++f) {
        clip.setMasked(f, fap, false);
        clip.value(f, fap) = clip.value(first - 1, fap);
      }
    }
  }
  return clip;
}

// `clip` with each value its written value, as a clip read from a FAP file has.
Clip withWrittenValues(Clip clip) {
  for (float& v : clip.values) v = writtenValue(v);
  return clip;
}

// OutputRows makes, from an output as computed, exactly the rows the clip would give: with
// widened masks those of widenMasks' clip (the backend ran on maskEveryAffectedFrame), without
// them the output's own; on every real clip under settings that move values and some that do not,
// and on each real clip resampled to 1,000 fps (over 4,000 frames) with gaps in its masks, so
// runs of held and moved frames cross the edges of OutputRows' blocks of rows. Resampled, the
// values have fractions (OutputRows keeps their written values); rounded, they are compared in
// place, as a clip read from a file is.
TEST(OutputRows, AreTheRowsOfTheWidenedOrKeptOutput) {
  const Model model{defaultTables(), std::nullopt};
  const std::vector<Effort> settings{
      {0, 0, 0, 0}, {-1, 0, -1, 0}, {0.5f, 1, 0, 0}, {0.3f, -0.7f, 0.9f, -1}, {1, 1, 1, 1}};
  std::vector<Clip> clips;
  for (const std::string& path : test::realClips()) clips.push_back(readFap(path));
  for (const std::string& path : test::realClips())
    clips.push_back(longWithGaps(resampleClip(readFap(path), 1000.0, path)));
  for (const std::string& path :
       test::realClips())  // read as a FAP file's values: compared in place
    clips.push_back(withWrittenValues(longWithGaps(resampleClip(readFap(path), 1000.0, path))));
  for (const OutputRows::Path path : kPaths) {
    const OutputRows widened(clips, true, 1, path);
    const OutputRows kept(clips, false, 1, path);
    for (std::uint32_t c = 0; c < clips.size(); ++c) {
      const Clip everyFrame = maskEveryAffectedFrame(clips[c]);
      for (const Effort& effort : settings) {
        const Clip computed = modifyClip(everyFrame, effort, model);
        std::vector<float> rows(3, 1.0f);  // make resizes: a different size before
        widened.make(c, computed, rows);
        ASSERT_TRUE(sameBits(rows, affectedValues(widenMasks(clips[c], computed))))
            << c << " " << static_cast<int>(path);
        const Clip out = modifyClip(clips[c], effort, model);
        kept.make(c, out, rows);
        ASSERT_TRUE(sameBits(rows, affectedValues(out))) << c << " " << static_cast<int>(path);
      }
    }
  }
}

// Runs of differing frames that end on every row, the edges of OutputRows' blocks of rows among
// them: in each column the gaps mask out, the output moves off the input on the frames of one
// period (2 to 8 frames); elsewhere it is the input. For values with fractions and without.
TEST(OutputRows, HoldAfterRunsThatEndOnAnyFrame) {
  const std::string path = test::realClips().front();
  for (const bool fractions : {false, true}) {
    Clip clip = withWrittenValues(longWithGaps(resampleClip(readFap(path), 1000.0, path)));
    if (fractions) {
      for (float& v : clip.values) v += 0.25f;
    }
    Clip computed = maskEveryAffectedFrame(clip);
    int nth = 0;
    for (int fap : affectedFaps()) {
      const int period = 2 + nth % 7;
      if (nth++ % 3 != 0) continue;
      for (int f = 0; f < clip.frames; f += period) computed.value(f, fap) += 7.0f;
    }
    const std::vector<Clip> clips{clip};
    for (const OutputRows::Path path : kPaths) {
      const OutputRows widened(clips, true, 1, path);
      std::vector<float> rows;
      widened.make(0, computed, rows);
      EXPECT_TRUE(sameBits(rows, affectedValues(widenMasks(clip, computed))))
          << fractions << " " << static_cast<int>(path);
    }
  }
}

// Each path writes every value as writtenValue does, bit for bit: every 997th float bit pattern
// that is finite, and the ties below 2^24 with their neighbours, as the affected values of one
// output (kept, and widened against a synthesized input masked in everywhere: nothing held).
TEST(OutputRows, WriteEveryValueAsWrittenValueDoes) {
  std::vector<float> values;
  for (std::uint64_t bits = 0; bits < (std::uint64_t{1} << 32); bits += 997) {
    const float v = std::bit_cast<float>(static_cast<std::uint32_t>(bits));
    if (std::isfinite(v)) values.push_back(v);
  }
  for (float half = 0.5f; half < 16777216.0f; half += 4099.0f) {
    for (float v : {half, std::nextafter(half, 0.0f), std::nextafter(half, 1e30f)}) {
      values.push_back(v);
      values.push_back(-v);
    }
  }
  const std::vector<int>& faps = affectedFaps();
  const int frames = static_cast<int>((values.size() + faps.size() - 1) / faps.size());
  const std::vector<Clip> inputs{maskEveryAffectedFrame(synthesizeClip({.frames = frames}))};
  Clip out = inputs.front();
  std::vector<float> expected(static_cast<std::size_t>(frames) * faps.size(), 0.0f);
  for (std::size_t i = 0; i < values.size(); ++i) {
    out.value(static_cast<int>(i / faps.size()), faps[i % faps.size()]) = values[i];
    expected[i] = writtenValue(values[i]);
  }
  for (std::size_t i = values.size(); i < expected.size(); ++i)
    expected[i] = writtenValue(out.value(static_cast<int>(i / faps.size()), faps[i % faps.size()]));
  for (const OutputRows::Path path : kPaths) {
    for (const bool widen : {false, true}) {
      std::vector<float> rows;
      OutputRows(inputs, widen, 1, path).make(0, out, rows);
      EXPECT_TRUE(sameBits(rows, expected)) << static_cast<int>(path) << " " << widen;
    }
  }
}

// Widened or kept, in the first row (made on its own: no row before it), the last, or one between,
// in the first, the last or a middle column.
TEST(OutputRows, RefuseAValueThatIsNotFinite) {
  const std::vector<Clip> clips{readFap(test::realClips().front())};
  const Clip& clip = clips.front();
  const std::vector<int>& faps = affectedFaps();
  for (const auto& [widen, path] : {std::pair{true, kPaths[0]}, std::pair{true, kPaths[1]},
                                    std::pair{false, kPaths[0]}, std::pair{false, kPaths[1]}}) {
    const OutputRows rows(clips, widen, 1, path);
    std::vector<float> values;
    for (const auto& [frame, fap] :
         {std::pair{0, faps.front()}, std::pair{0, faps[7]}, std::pair{clip.frames / 2, faps[3]},
          std::pair{clip.frames - 1, faps.back()}}) {
      for (const float bad :
           {std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::infinity()}) {
        Clip out = clip;
        out.value(frame, fap) = bad;
        EXPECT_THROW(rows.make(0, out, values), std::invalid_argument)
            << frame << " " << fap << " " << widen << " " << static_cast<int>(path);
      }
    }
    EXPECT_NO_THROW(rows.make(0, clip, values));
  }
}

}  // namespace
}  // namespace facemote
