// The jobs of `facemote augment`: clip-major order, the shared design is drawDesign's for every
// clip, per-clip designs depend on the clip's name only (adding or reordering clips changes no
// other clip's jobs), the job limit, and set names that sort in set order.
#include "core_cpu/augment_plan.h"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "core_cpu/error.h"
#include "core_cpu/sweep_plan.h"

namespace facemote {
namespace {

bool sameBits(const Effort& a, const Effort& b) {
  return std::bit_cast<std::array<std::uint32_t, 4>>(a) ==
         std::bit_cast<std::array<std::uint32_t, 4>>(b);
}

// The jobs of clip `c` of a plan of `count` sets.
std::vector<Effort> clipSets(const std::vector<Job>& jobs, std::size_t c, std::size_t count) {
  std::vector<Effort> sets;
  for (std::size_t s = 0; s < count; ++s) {
    EXPECT_EQ(jobs[c * count + s].clip, c) << "job " << c * count + s << " is not clip-major";
    sets.push_back(jobs[c * count + s].effort);
  }
  return sets;
}

Design design(std::size_t count) {
  Design d;
  d.count = count;
  d.seed = 20020721;
  d.ranges[2] = {-0.5f, 0.25f};
  return d;
}

TEST(AugmentJobs, SharedDesignIsDrawDesignForEveryClip) {
  const std::vector<std::string> names{"beg", "joy", "fear"};
  const std::vector<Job> jobs = augmentJobs(design(37), names, false);
  ASSERT_EQ(jobs.size(), 3u * 37);
  const std::vector<Effort> expected = drawDesign(design(37));
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::vector<Effort> sets = clipSets(jobs, c, 37);
    for (std::size_t s = 0; s < sets.size(); ++s)
      EXPECT_TRUE(sameBits(sets[s], expected[s])) << "clip " << c << " set " << s;
  }
}

TEST(AugmentJobs, PerClipDrawsDependOnTheNameOnly) {
  const std::vector<Job> two =
      augmentJobs(design(20), std::vector<std::string>{"beg", "joy"}, true);
  const std::vector<Job> three =
      augmentJobs(design(20), std::vector<std::string>{"fear", "joy", "beg"}, true);
  const std::vector<Effort> begAlone = clipSets(two, 0, 20);
  const std::vector<Effort> begMoved = clipSets(three, 2, 20);
  const std::vector<Effort> joy = clipSets(two, 1, 20);
  const std::vector<Effort> expected = drawClipDesign(design(20), "beg");
  for (std::size_t s = 0; s < 20; ++s) {
    EXPECT_TRUE(sameBits(begAlone[s], expected[s])) << "set " << s;
    EXPECT_TRUE(sameBits(begMoved[s], expected[s])) << "set " << s;
    EXPECT_TRUE(sameBits(clipSets(three, 1, 20)[s], joy[s])) << "set " << s;
  }
  // Different names draw different sets: per-clip designs are not the shared one renamed.
  EXPECT_FALSE(sameBits(begAlone[0], joy[0]));
  EXPECT_FALSE(sameBits(begAlone[0], drawDesign(design(20))[0]));
}

TEST(AugmentJobs, RefusesMoreJobsThanTheLimitBeforeDrawing) {
  const std::vector<std::string> names(7, "clip");
  Design big = design(kMaxDesignSets);
  try {
    augmentJobs(big, names, false);
    FAIL() << "7 x 2^24 jobs were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--count: 7 clips x 16777216 sets is more than"),
              std::string::npos)
        << e.what();
  }
}

TEST(AugmentJobs, RefusesABadDesignNamingTheOption) {
  Design bad = design(4);
  bad.ranges[3] = {0.5f, -0.5f};
  EXPECT_THROW(augmentJobs(bad, std::vector<std::string>{"beg"}, false), InputError);
}

TEST(AugmentSetName, PadsToTheLastIndexSoNamesSortInSetOrder) {
  EXPECT_EQ(augmentSetName(0, 1), "0");
  EXPECT_EQ(augmentSetName(9, 10), "9");
  EXPECT_EQ(augmentSetName(0, 11), "00");
  EXPECT_EQ(augmentSetName(42, 1000), "042");
  EXPECT_EQ(augmentSetName(999, 1000), "999");
  EXPECT_EQ(augmentSetName(7, 1001), "0007");
  for (std::size_t s = 1; s < 1000; ++s)
    ASSERT_LT(augmentSetName(s - 1, 1000), augmentSetName(s, 1000));
}

}  // namespace
}  // namespace facemote
