// `--backend auto`'s choice from numbers, never from timings: the CPU reference for a small run,
// Vulkan for a large one, the switch where the two cost lines meet, and the samples counted as
// the backends count them (frames x 51 affected FAPs, neutral jobs left out).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cli/auto_choice.h"

namespace facemote::cli {
namespace {

constexpr std::uint64_t kAffected = 51;

// One clip of `frames` frames (the values do not matter to the count).
Clip clipOf(int frames) {
  Clip clip;
  clip.resize(frames);
  return clip;
}

TEST(AutoChoice, CpuBelowTheCrossoverAndVulkanAbove) {
  const RunCost cpu{0.01, 50e-9};     // cheap to start, 50 ns a sample
  const RunCost vulkan{0.31, 10e-9};  // 300 ms more to start, 40 ns a sample less
  // The lines meet at 0.30 s / 40 ns = 7.5 M samples.
  EXPECT_EQ(chooseAutoBackend(5'508, cpu, vulkan).name, "cpu");
  EXPECT_EQ(chooseAutoBackend(7'400'000, cpu, vulkan).name, "cpu");
  EXPECT_EQ(chooseAutoBackend(7'600'000, cpu, vulkan).name, "vulkan");
  EXPECT_EQ(chooseAutoBackend(1'000'000'000, cpu, vulkan).name, "vulkan");
}

TEST(AutoChoice, VulkanNeverWinsWhenItIsDearerPerSampleToo) {
  const RunCost cpu{0.01, 10e-9};
  const RunCost vulkan{0.31, 20e-9};
  EXPECT_EQ(chooseAutoBackend(0, cpu, vulkan).name, "cpu");
  EXPECT_EQ(chooseAutoBackend(std::uint64_t{1} << 40, cpu, vulkan).name, "cpu");
}

TEST(AutoChoice, TheReasonGivesTheSamplesAndBothCosts) {
  const AutoChoice choice = chooseAutoBackend(5'508, RunCost{0.01, 50e-9}, RunCost{0.31, 10e-9});
  EXPECT_NE(choice.reason.find("5508 samples"), std::string::npos) << choice.reason;
  EXPECT_NE(choice.reason.find("cpu 10 ms"), std::string::npos) << choice.reason;
  EXPECT_NE(choice.reason.find("vulkan 310 ms"), std::string::npos) << choice.reason;
}

TEST(AutoChoice, TheMeasuredModelPicksCpuForOneClipAndVulkanForABatch) {
  // One real clip (joy.fap, 108 frames) under one parameter set: what `facemote apply` runs.
  EXPECT_EQ(chooseAutoBackend(RunSize{108 * kAffected, 1}, 1).name, "cpu");
  EXPECT_EQ(chooseAutoBackend(RunSize{108 * kAffected, 1}, 8).name, "cpu");
  // The kernel benchmark's W2: 16 clips of 100,000 frames x 16 sets, where Vulkan is 5x faster.
  const RunSize w2{std::uint64_t{16} * 100'000 * kAffected * 16, 256};
  EXPECT_EQ(chooseAutoBackend(w2, 1).name, "vulkan");
  EXPECT_EQ(chooseAutoBackend(w2, 2).name, "vulkan");
  // The measured constants cross once, at a positive sample count.
  const double crossover = (kVulkanRunCost.fixedSeconds - kCpuRunCost.fixedSeconds) /
                           (kCpuRunCost.secondsPerSample - kVulkanRunCost.secondsPerSample);
  ASSERT_GT(crossover, 0);
  const auto below = static_cast<std::uint64_t>(std::floor(crossover * 0.99));
  const auto above = static_cast<std::uint64_t>(std::ceil(crossover * 1.01));
  EXPECT_EQ(chooseAutoBackend(RunSize{below, 1000}, 1).name, "cpu");
  EXPECT_EQ(chooseAutoBackend(RunSize{above, 1000}, 1).name, "vulkan");
}

TEST(AutoChoice, SamplesAreFramesTimesAffectedFapsOfTheJobsThatAreNotNeutral) {
  const std::vector<Clip> clips{clipOf(108), clipOf(1000)};
  const std::vector<Job> jobs{{0, Effort{0, 0, 0, 0}},   // neutral: no device work
                              {0, Effort{1, 0, 0, 0}},   // 108 frames
                              {1, Effort{0, 0, -1, 0}},  // 1000 frames
                              {1, Effort{0, 0.5f, 0, 1}}};
  EXPECT_EQ(runSize(clips, jobs).samples, (108 + 1000 + 1000) * kAffected);
  EXPECT_EQ(runSize(clips, jobs).jobs, 3u);
  EXPECT_EQ(runSize(clips, std::span(jobs).first(1)).samples, 0u);
  EXPECT_EQ(runSize(clips, std::span(jobs).first(1)).jobs, 0u);
}

// The CPU reference's jobs run side by side on its threads, at most one thread a job: threads
// lower its cost a sample, so a run the CPU reference wins on more threads can be one Vulkan wins
// on one.
TEST(AutoChoice, CpuThreadsLowerItsCostUpToOneThreadAJob) {
  EXPECT_EQ(cpuRunCost(1, 1000).secondsPerSample, kCpuRunCost.secondsPerSample);
  EXPECT_EQ(cpuRunCost(4, 1).secondsPerSample, kCpuRunCost.secondsPerSample);  // one job
  const double two = cpuRunCost(2, 1000).secondsPerSample;
  EXPECT_DOUBLE_EQ(two, kCpuRunCost.secondsPerSample / (2 * kCpuThreadEfficiency));
  EXPECT_DOUBLE_EQ(cpuRunCost(2, 2).secondsPerSample, two);
  EXPECT_GT(kCpuThreadEfficiency, 0.5);  // two threads gain something
  EXPECT_LE(kCpuThreadEfficiency, 1.0);
  // Just above the one-thread crossover: Vulkan on one thread, the CPU reference on two.
  const double crossover = (kVulkanRunCost.fixedSeconds - kCpuRunCost.fixedSeconds) /
                           (kCpuRunCost.secondsPerSample - kVulkanRunCost.secondsPerSample);
  const RunSize size{static_cast<std::uint64_t>(std::ceil(crossover * 1.01)), 1000};
  EXPECT_EQ(chooseAutoBackend(size, 1).name, "vulkan");
  const AutoChoice two_threads = chooseAutoBackend(size, 2);
  EXPECT_EQ(two_threads.name, "cpu");
  EXPECT_NE(two_threads.reason.find(" on 2 threads, vulkan"), std::string::npos)
      << two_threads.reason;
  EXPECT_NE(chooseAutoBackend(size, 1).reason.find(" on 1 thread, vulkan"), std::string::npos);
}

}  // namespace
}  // namespace facemote::cli
