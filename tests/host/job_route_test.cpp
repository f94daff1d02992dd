// The route of a job part (host/job_route.h), without a device: which passes serve it, decided in
// one place, and what a chunk's parts ask of the passes. The conformance test runs every route on
// the device; this one pins down the decisions themselves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core_cpu/effort.h"
#include "core_cpu/tables.h"
#include "host/job_route.h"
#include "host/modifier_model.h"
#include "shaders/modifier_layout.h"

namespace facemote::vk {
namespace {

using namespace gpu;

bool has(const JobDesc& d, std::uint32_t flag) {
  return (d.route & flag) != 0;
}

// A part with the job-level fields routeJob reads.
JobDesc part(float time, float flow, float radius, float repeats = 0) {
  JobDesc d{};
  d.time = time;
  d.flow = flow;
  d.radius = radius;
  d.repeats = repeats;
  routeJob(d);
  return d;
}

std::string describe(const JobDesc& d) {
  return "time " + std::to_string(d.time) + ", flow " + std::to_string(d.flow) + ", radius " +
         std::to_string(d.radius) + ", repeats " + std::to_string(d.repeats) + ": route " +
         std::to_string(d.route);
}

// Every part takes exactly one of the three paths, the separate passes only on their own path,
// Sustained only when time < 0 and then its groups' parity decides where it starts and ends.
void expectConsistent(const JobDesc& d) {
  SCOPED_TRACE(describe(d));
  const bool fused = has(d, kRouteFused) || has(d, kRouteFusedWide);
  EXPECT_EQ(int{has(d, kRouteFused)} + int{has(d, kRouteFusedWide)} + int{has(d, kRouteModulate)},
            1);
  EXPECT_EQ(has(d, kRouteAnalyze), !fused && (d.time > 0 || d.flow < 0));
  EXPECT_EQ(has(d, kRouteFree), !fused && d.flow < 0);
  EXPECT_EQ(has(d, kRouteQuick), !fused && d.time > 0);
  EXPECT_EQ(has(d, kRouteSustain), d.time < 0);
  EXPECT_EQ(d.sustainGroups, sustainGroupCount(d.repeats));
  const bool sustained = d.time < 0;
  const bool odd = d.sustainGroups % 2 == 1;
  EXPECT_EQ(has(d, kRouteSustainModulates), sustained && fused && d.sustainGroups > 0);
  EXPECT_EQ(has(d, kRouteSustainFromEnvelope), sustained && fused && odd);
  EXPECT_EQ(has(d, kRouteCopyBack), sustained && !fused && odd);
  // Passes past level 0 only once level 0 is full (sustainLevels), and then in whole groups.
  EXPECT_LE(d.repeats, static_cast<float>(gpu::kSustainLevelPasses));
  if (sustainSpreadSteps(d) > 0) {
    EXPECT_EQ(d.repeats, static_cast<float>(gpu::kSustainLevelPasses));
    EXPECT_EQ(d.sustainGroups * kSustainFuse, gpu::kSustainLevelPasses);
  }
}

TEST(JobRouteTest, SustainGroupsCoverEveryPassInGroupsOfTheFuse) {
  EXPECT_EQ(sustainGroupCount(0.0f), 0u);
  EXPECT_EQ(sustainGroupCount(0.25f), 1u);
  EXPECT_EQ(sustainGroupCount(12.0f), 1u);
  EXPECT_EQ(sustainGroupCount(12.5f), 2u);
  EXPECT_EQ(sustainGroupCount(24.0f), 2u);
  for (float repeats = 0; repeats < 200; repeats += 0.37f) {
    const auto passes = static_cast<std::uint32_t>(std::ceil(repeats));
    const std::uint32_t groups = sustainGroupCount(repeats);
    EXPECT_GE(groups * kSustainFuse, passes) << repeats;
    EXPECT_LT((groups == 0 ? 0 : groups - 1) * kSustainFuse, std::max(passes, 1u)) << repeats;
  }
}

TEST(JobRouteTest, SpreadPassesTakeOneStepEachEndingInTheOutput) {
  JobDesc d{};
  EXPECT_EQ(sustainSpreadSteps(d), 0u) << "no passes past level 0";
  d.spreadWhole = 5;
  EXPECT_EQ(sustainSpreadSteps(d), 6u) << "5 passes, rounded up to even";
  d.spreadFraction = 0.25f;
  EXPECT_EQ(sustainSpreadSteps(d), 6u) << "5 whole and a fractional one";
  d.spreadWhole = 6;
  EXPECT_EQ(sustainSpreadSteps(d), 8u) << "6 whole and a fractional one, rounded up to even";
  d.spreadWhole = 0;
  EXPECT_EQ(sustainSpreadSteps(d), 2u) << "a fractional one alone";
}

TEST(JobRouteTest, TheEnvelopesReachPicksTheNarrowestFusedPass) {
  // r0 + 1 frames either side: up to kFusedReach (8) narrow, up to kFusedReachWide (24) wide.
  EXPECT_TRUE(has(part(1, 0, 7.0f), kRouteFused));
  EXPECT_TRUE(has(part(1, 0, 7.99f), kRouteFused));
  EXPECT_TRUE(has(part(1, 0, 8.0f), kRouteFusedWide));
  EXPECT_TRUE(has(part(0, -1, 23.9f), kRouteFusedWide));
  EXPECT_TRUE(has(part(0, -1, 24.0f), kRouteModulate));
  EXPECT_TRUE(has(part(0.5f, -0.5f, 60.0f), kRouteModulate));
  // No Quick and no Free: no envelope, so any radius fuses.
  EXPECT_TRUE(has(part(0, 1, 1000.0f), kRouteFused));
  EXPECT_TRUE(has(part(-1, 0, 1000.0f, 30.0f), kRouteFused));
}

TEST(JobRouteTest, SustainedStartsAndEndsWhereItsGroupsParityNeeds) {
  const JobDesc fusedOdd = part(-1, 0, 3.0f, 5.0f);  // 1 group, fused: y goes to the envelope
  EXPECT_TRUE(has(fusedOdd, kRouteSustainFromEnvelope));
  EXPECT_TRUE(has(fusedOdd, kRouteSustainModulates));
  EXPECT_FALSE(has(fusedOdd, kRouteCopyBack));
  const JobDesc fusedEven = part(-1, 0, 3.0f, 13.0f);  // 2 groups: y stays in the output
  EXPECT_EQ(fusedEven.sustainGroups, 2u);
  EXPECT_FALSE(has(fusedEven, kRouteSustainFromEnvelope));
  const JobDesc separateOdd = part(-1, -1, 40.0f, 30.0f);  // 3 groups, separate: copied back
  EXPECT_TRUE(has(separateOdd, kRouteModulate));
  EXPECT_TRUE(has(separateOdd, kRouteCopyBack));
  EXPECT_FALSE(has(separateOdd, kRouteSustainModulates));
  const JobDesc separateEven = part(-1, -1, 40.0f, 24.0f);
  EXPECT_FALSE(has(separateEven, kRouteCopyBack));
}

TEST(JobRouteTest, EveryJobAtEveryFrameRateHasOneConsistentRoute) {
  const Constants& k = defaultTables().constants;
  const std::vector<float> values{-1, -0.6f, -0.2f, 0, 0.3f, 1};
  for (double fps : {1.0, 25.0, 30.0, 60.0, 100.0, 200.0, 1000.0}) {
    for (float time : values) {
      for (float flow : values) {
        const JobDesc d = describeJob(Effort{0.5f, -0.5f, time, flow}, fps, k);
        expectConsistent(d);
        if (fps == 25.0) {
          EXPECT_TRUE(has(d, kRouteFused)) << "every job at 25 fps " << describe(d);
        }
      }
    }
  }
}

TEST(JobRouteTest, AChunksWorkIsWhatItsPartsRoutesAsk) {
  std::vector<JobDesc> parts{part(0, 0, 3.0f), part(0.5f, -1, 40.0f), part(-1, -1, 30.0f, 30.0f)};
  parts[0].frames = 100;
  parts[1].frames = 70;  // the analysis window is cut to the clip: 2 * 40 + 1 taps > 70 frames
  parts[2].frames = 300;
  const ChunkWork work = chunkWork(parts, true);
  EXPECT_EQ(work.routes, parts[0].route | parts[1].route | parts[2].route);
  EXPECT_TRUE(work.clamp);
  EXPECT_EQ(work.frames, 300u);
  EXPECT_EQ(work.analyzeTaps, 70u) << "the widest separate part's window, within its clip";
  EXPECT_EQ(work.sustainSteps, 3u + 1u) << "three groups and the copy back";
  EXPECT_TRUE(work.runs(kRouteFused) && work.runs(kRouteModulate) && work.runs(kRouteSustain));
  EXPECT_FALSE(work.runs(kRouteFusedWide));
  JobDesc highRate = part(-1, 0, 3.0f, static_cast<float>(gpu::kSustainLevelPasses));
  highRate.spreadWhole = 3;  // level 0 full (6 groups, even), then 3 passes: 4 spread steps
  parts.push_back(highRate);
  EXPECT_EQ(chunkWork(parts, true).sustainSteps, 6u + 4u);
  parts.pop_back();
  const ChunkWork fusedOnly = chunkWork(std::vector<JobDesc>{parts[0]}, false);
  EXPECT_EQ(fusedOnly.analyzeTaps, 1u) << "a fused part runs no analyze.comp";
  EXPECT_EQ(fusedOnly.sustainSteps, 0u);
  EXPECT_FALSE(fusedOnly.runs(kRouteModulate) || fusedOnly.clamp);
}

// fused.comp is specialized per envelope r0: a fused part with an envelope carries floor(radius)
// in its route, one without carries 0; orderForFused groups a chunk's parts by it (plain and
// unfused parts first), and chunkWork gives each r0's dispatch exactly its parts.
TEST(JobRouteTest, FusedPartsAreGroupedByTheirEnvelopeRadius) {
  EXPECT_EQ(part(1, 0, 2.5f).route >> kRouteRadiusShift, 2u);
  EXPECT_EQ(part(0, -1, 23.9f).route >> kRouteRadiusShift, 23u);
  EXPECT_EQ(part(0, 0, 7.5f).route >> kRouteRadiusShift, 0u) << "no envelope";
  EXPECT_EQ(part(1, 0, 40.0f).route >> kRouteRadiusShift, 0u) << "separate passes";
  std::vector<JobDesc> parts{part(1, 0, 7.5f), part(0, 0, 5.0f),  part(0, -1, 2.0f),
                             part(1, 0, 7.2f), part(1, 0, 40.0f), part(-1, -1, 2.9f, 12.0f)};
  for (std::uint32_t p = 0; p < parts.size(); ++p) parts[p].statsBase = p;  // who is who
  orderForFused(parts);
  std::vector<std::uint32_t> order;
  for (const JobDesc& d : parts) order.push_back(d.statsBase);
  EXPECT_EQ(order, (std::vector<std::uint32_t>{1, 4, 2, 5, 0, 3}));
  const ChunkWork work = chunkWork(parts, false);
  EXPECT_EQ(work.fusedRadii, (1u << 2) | (1u << 7));
  EXPECT_EQ(work.fusedPlain.first, 0u);
  EXPECT_EQ(work.fusedPlain.count, 1u) << "the part without an envelope (the unfused one is not)";
  EXPECT_EQ(work.fusedParts[2].first, 2u);
  EXPECT_EQ(work.fusedParts[2].count, 2u);
  EXPECT_EQ(work.fusedParts[7].first, 4u);
  EXPECT_EQ(work.fusedParts[7].count, 2u);
  EXPECT_EQ(work.fusedParts[3].count, 0u);
}

// A part's cascade in a group is the fewest of kSustainStageCounts that hold its passes there.
TEST(JobRouteTest, EachSustainGroupGetsTheSmallestCascadeThatHoldsItsPasses) {
  EXPECT_EQ(sustainStages(1), 2u);
  EXPECT_EQ(sustainStages(2), 2u);
  EXPECT_EQ(sustainStages(3), 4u);
  EXPECT_EQ(sustainStages(7), 10u) << "8 stages would lag a whole number of quads";
  EXPECT_EQ(sustainStages(11), 12u);
  EXPECT_EQ(sustainStages(12), 12u);
  EXPECT_EQ(sustainStages(0), kSustainFuse) << "no cascade: any size";
  EXPECT_EQ(sustainPassCount(3.0f), 3u);
  EXPECT_EQ(sustainPassCount(3.2f), 4u) << "the fractional pass";
}

std::string describe(const std::vector<SustainDispatch>& dispatches) {
  std::string text;
  for (const SustainDispatch& d : dispatches) {
    text += "[" + std::to_string(d.places.first) + "+" + std::to_string(d.places.count) + ": " +
            std::to_string(d.stages) + "]";
  }
  return text;
}

// sustain.comp's lanes index the chunk's Sustained parts fewest passes first, so each group's
// parts of one cascade size are one range: one dispatch each, none running stages it does not
// need. Parts past their groups that still copy back or spread get a dispatch of their own.
TEST(JobRouteTest, SustainDispatchesEachCascadeSizeOverItsOwnParts) {
  std::vector<JobDesc> parts{part(-1, 0, 7.5f, 26.5f), part(0.5f, 0, 2.0f),
                             part(-0.3f, 0, 6.0f, 3.6f), part(-0.1f, 0, 5.0f, 1.2f),
                             part(-0.2f, 0, 5.5f, 3.0f)};
  const ChunkWork work = chunkWork(parts, false);
  ASSERT_EQ(work.sustainOrder.size(), 4u) << "the Quick part runs no Sustained";
  const std::vector<std::uint32_t> order{work.sustainOrder[0].part, work.sustainOrder[1].part,
                                         work.sustainOrder[2].part, work.sustainOrder[3].part};
  EXPECT_EQ(order, (std::vector<std::uint32_t>{3, 4, 2, 0})) << "by passes: 2, 3, 4, 27";
  EXPECT_EQ(work.orderWords, 5u * 24u) << "right after the five JobDescs";
  EXPECT_EQ(describe(sustainDispatches(work, 0)), "[0+1: 2][1+2: 4][3+1: 12]");
  EXPECT_EQ(describe(sustainDispatches(work, 1)), "[3+1: 12]") << "the first three are done";
  EXPECT_EQ(describe(sustainDispatches(work, 2)), "[3+1: 4]")
      << "26.5 passes: 12, 12 and 3 (the last fractional)";
  EXPECT_TRUE(sustainDispatches(work, 3).empty());
  EXPECT_EQ(work.sustainSteps, 3u);

  // A part past its groups that copies back (the separate passes' route, odd groups) has a step
  // left: its own dispatch, of any size.
  JobDesc copyBack = part(-0.5f, -0.5f, 30.0f, 5.0f);  // Free: an envelope too wide to fuse
  ASSERT_NE(copyBack.route & gpu::kRouteCopyBack, 0u) << describe(copyBack);
  const ChunkWork mixed = chunkWork(std::vector<JobDesc>{copyBack, parts[0]}, false);
  EXPECT_EQ(describe(sustainDispatches(mixed, 0)), "[0+1: 6][1+1: 12]");
  EXPECT_EQ(describe(sustainDispatches(mixed, 1)), "[0+1: 0][1+1: 12]");
  EXPECT_EQ(describe(sustainDispatches(mixed, 2)), "[1+1: 4]");
}

}  // namespace
}  // namespace facemote::vk
