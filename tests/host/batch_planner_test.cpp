// The batch planner alone (no device): chunks respect every limit, each clip is uploaded once per
// chunk, every job's channels are covered exactly once, long clips split by channel, and a chunk
// made again (the plan keeps only where each starts) is the same chunk.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <vector>

#include "core_cpu/error.h"
#include "host/batch_planner.h"
#include "shaders/modifier_layout.h"

namespace facemote::vk {
namespace {

// Checks the plan's invariants; returns the channels covered per job.
std::map<std::size_t, std::uint32_t> checkPlan(const BatchPlan& plan,
                                               const std::vector<std::uint64_t>& frames,
                                               const PlanLimits& limits) {
  std::map<std::size_t, std::uint32_t> covered;
  std::uint64_t largestInput = 0;
  std::uint64_t largestOutput = 0;
  for (std::size_t c = 0; c < plan.chunkCount(); ++c) {
    const Chunk chunk = plan.chunk(c);
    EXPECT_EQ(plan.chunk(c), chunk) << "chunk " << c << " differs when made again";
    EXPECT_FALSE(chunk.parts.empty());
    largestInput = std::max(largestInput, chunk.inputFloats);
    largestOutput = std::max(largestOutput, chunk.outputFloats);
    EXPECT_LE(chunk.inputFloats * 4, limits.bindingBytes);
    EXPECT_LE(chunk.outputFloats * 4, limits.bindingBytes);
    EXPECT_LE(chunk.parts.size(), limits.maxParts);
    EXPECT_LE(chunk.parts.size(), plan.maxParts());
    std::set<std::pair<std::uint32_t, std::uint32_t>> slices;
    std::uint64_t in = 0;
    for (const InputSlice& s : chunk.inputs) {
      EXPECT_TRUE(slices.insert({s.clip, s.firstChannel}).second) << "a slice uploaded twice";
      EXPECT_EQ(s.offset, in);
      EXPECT_EQ(s.offset % gpu::kQuad, 0u) << "a slice off its quads";
      in += s.channels * paddedFrames(frames[s.clip]);
    }
    EXPECT_EQ(in, chunk.inputFloats);
    std::uint64_t out = 0;
    for (const JobPart& p : chunk.parts) {
      EXPECT_EQ(p.offset, out);
      EXPECT_EQ(chunk.inputs[p.input].firstChannel, p.firstChannel);
      EXPECT_EQ(covered[p.job], p.firstChannel) << "parts out of order";
      covered[p.job] += p.channels;
      EXPECT_EQ(p.lastOfJob, covered[p.job] == gpu::kChannels);
      out += p.channels * paddedFrames(frames[chunk.inputs[p.input].clip]);
    }
    EXPECT_EQ(out, chunk.outputFloats);
  }
  EXPECT_EQ(largestInput, plan.maxInputFloats());
  EXPECT_EQ(largestOutput, plan.maxOutputFloats());
  return covered;
}

TEST(BatchPlannerTest, ManyJobsShareEachClipsUploadAndRespectTheLimits) {
  const std::vector<std::uint64_t> frames{200, 1, 97, 1009};
  std::vector<PlanJob> jobs;
  for (std::size_t j = 0; j < 400; ++j) jobs.push_back({j, static_cast<std::uint32_t>(j % 4)});
  const PlanLimits limits{1u << 20, 64};
  const BatchPlan plan(frames, jobs, limits);
  const auto covered = checkPlan(plan, frames, limits);
  EXPECT_EQ(covered.size(), jobs.size());
  for (const auto& [job, channels] : covered) EXPECT_EQ(channels, gpu::kChannels) << job;
  EXPECT_GE(plan.chunkCount(), 400u / 64);
}

TEST(BatchPlannerTest, LongClipsSplitByChannel) {
  const PlanLimits lavapipe{128u << 20, 16384};
  EXPECT_EQ(channelsPerPart(100000, lavapipe), gpu::kChannels);   // 20 MB
  EXPECT_EQ(channelsPerPart(1000000, lavapipe), 26u);             // 204 MB: two parts
  EXPECT_EQ(channelsPerPart(30000000, lavapipe), 1u);             // 120 MB a channel
  EXPECT_THROW(channelsPerPart(40000000, lavapipe), InputError);  // 160 MB a channel
  const std::vector<std::uint64_t> frames{1000000};
  const std::vector<PlanJob> jobs{{0, 0}, {1, 0}};
  const BatchPlan plan(frames, jobs, lavapipe);
  const auto covered = checkPlan(plan, frames, lavapipe);
  EXPECT_EQ(covered.at(0), gpu::kChannels);
  EXPECT_EQ(covered.at(1), gpu::kChannels);
  EXPECT_LE(plan.maxOutputFloats() * 4, lavapipe.bindingBytes);
}

TEST(BatchPlannerTest, RowsArePaddedToWholeQuads) {
  EXPECT_EQ(paddedFrames(1), 4u);
  EXPECT_EQ(paddedFrames(4), 4u);
  EXPECT_EQ(paddedFrames(107), 108u);
  EXPECT_EQ(paddedFrames(100000), 100000u);
  // A clip whose padded row no longer fits one binding is refused, not cut short.
  const PlanLimits limits{4 * 1026, 16};  // 1026 floats a binding
  EXPECT_EQ(channelsPerPart(1024, limits), 1u);
  EXPECT_THROW(channelsPerPart(1025, limits), InputError);  // 1028 floats padded
}

TEST(BatchPlannerTest, TinyChunksStillCoverEveryChannel) {
  const std::vector<std::uint64_t> frames{300, 7};
  const std::vector<PlanJob> jobs{{0, 0}, {1, 1}, {2, 0}};
  const PlanLimits tiny{2048, 3};
  const BatchPlan plan(frames, jobs, tiny);
  const auto covered = checkPlan(plan, frames, tiny);
  for (const auto& [job, channels] : covered) EXPECT_EQ(channels, gpu::kChannels) << job;
  EXPECT_THROW(BatchPlan(frames, jobs, PlanLimits{2048, 0}), std::invalid_argument);
  EXPECT_THROW(BatchPlan(frames, std::vector<PlanJob>{{0, 2}}, tiny), std::invalid_argument);
  EXPECT_EQ(BatchPlan(frames, {}, tiny).chunkCount(), 0u);
}

}  // namespace
}  // namespace facemote::vk
