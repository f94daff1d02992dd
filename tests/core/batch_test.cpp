// The batch interface: the CPU backend gives each job exactly modifyClip's output, and a bad job
// is rejected before any job runs.
#include "core_cpu/batch.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core_cpu/error.h"
#include "tests/core/modifier_test_support.h"

namespace facemote {
namespace {

// Every clip under every preset, clip by clip.
std::vector<Job> everyPreset(const std::vector<Clip>& clips) {
  std::vector<Job> jobs;
  for (uint32_t c = 0; c < clips.size(); ++c) {
    for (const Preset& p : presets()) jobs.push_back({c, p.effort});
  }
  return jobs;
}

TEST(Batch, CpuBackendEqualsModifyClipPerJob) {
  const std::vector<Clip> clips = test::allClips();
  const Model model = test::defaultModel();
  std::vector<Job> jobs = everyPreset(clips);
  jobs.push_back({0, {0.2f, -0.4f, 0.6f, -0.8f}});
  std::vector<int> seen(jobs.size());
  CpuBackend backend;
  EXPECT_EQ(backend.name(), "cpu");
  backend.run(clips, jobs, model, [&](size_t j, const Clip& out) {
    ++seen[j];
    // Exact on purpose: the CPU backend is modifyClip, job by job.
    EXPECT_EQ(out.values, modifyClip(clips[jobs[j].clip], jobs[j].effort, model).values) << j;
    EXPECT_EQ(out.mask, clips[jobs[j].clip].mask) << j;
  });
  EXPECT_EQ(seen, std::vector<int>(jobs.size(), 1));
}

// With threads, jobs run ahead of the sink on several threads: the sink still gets each job
// once, in job order, one call at a time (on whichever job thread finished the next job), with
// exactly the one-thread output. A sink that sometimes takes long makes the workers finish out
// of order and wait for slots, so the deliverer's role passes between them.
TEST(Batch, ThreadsChangeNeitherTheOutputsNorTheirOrder) {
  const std::vector<Clip> clips = test::allClips();
  const Model model = test::defaultModel();
  std::vector<Job> jobs = everyPreset(clips);
  for (uint32_t c = 0; c < clips.size(); ++c) jobs.push_back({c, {0.2f, -0.4f, -0.6f, -0.8f}});
  for (const unsigned threads : {2u, 3u, 8u}) {
    std::vector<size_t> order;
    std::atomic<int> inside{0};
    std::set<std::thread::id> deliverers;
    CpuBackend(threads).run(clips, jobs, model, [&](size_t j, const Clip& out) {
      EXPECT_EQ(inside.fetch_add(1), 0) << j << ": two sink calls at once";
      order.push_back(j);
      deliverers.insert(std::this_thread::get_id());
      EXPECT_EQ(out.values, modifyClip(clips[jobs[j].clip], jobs[j].effort, model).values) << j;
      EXPECT_EQ(out.mask, clips[jobs[j].clip].mask) << j;
      if (j % 7 == 3) std::this_thread::sleep_for(std::chrono::milliseconds(2));
      inside.fetch_sub(1);
    });
    EXPECT_LE(deliverers.size(), threads);
    std::vector<size_t> expected(jobs.size());
    for (size_t j = 0; j < jobs.size(); ++j) expected[j] = j;
    EXPECT_EQ(order, expected) << threads << " threads";
  }
}

// A sink that throws ends a threaded run there, as it ends a one-thread one: nothing after it
// is delivered and the workers are stopped (the run returns).
TEST(Batch, ASinkFailureEndsAThreadedRunAtThatJob) {
  const std::vector<Clip> clips = test::allClips();
  const Model model = test::defaultModel();
  const std::vector<Job> jobs = everyPreset(clips);
  ASSERT_GT(jobs.size(), 6u);
  size_t delivered = 0;
  EXPECT_THROW(CpuBackend(4).run(clips, jobs, model,
                                 [&](size_t j, const Clip&) {
                                   if (j == 5) throw std::runtime_error("the disk is full");
                                   ++delivered;
                                 }),
               std::runtime_error);
  EXPECT_EQ(delivered, 5u);
}

TEST(Batch, BadJobIsRejectedBeforeAnyRuns) {
  const std::vector<Clip> clips{test::realClipData()[0]};
  const Model model = test::defaultModel();
  CpuBackend backend;
  int calls = 0;
  const JobSink count = [&](size_t, const Clip&) { ++calls; };
  const std::vector<Job> badIndex{{0, {}}, {1, {}}};
  try {
    backend.run(clips, badIndex, model, count);
    ADD_FAILURE() << "accepted a bad clip index";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("job 1: clip index 1"), std::string::npos) << e.what();
  }
  const std::vector<Job> badEffort{{0, {}}, {0, {0, 0, 2, 0}}};
  try {
    backend.run(clips, badEffort, model, count);
    ADD_FAILURE() << "accepted time = 2";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("job 1: time"), std::string::npos) << e.what();
  }
  EXPECT_EQ(calls, 0);
}

// A clip made in memory at a rate the reader refuses is refused by every entry point, before any
// job runs (issue 8: fps 1e9 made Sustained run 10^16 box passes).
TEST(Batch, ClipAtARefusedRateIsRejectedBeforeAnyRuns) {
  for (double fps : {0.5, 1000.5, 1e9}) {
    std::vector<Clip> clips{test::realClipData()[0], test::realClipData()[1]};
    clips[1].fps = fps;
    const std::vector<Job> jobs{{0, {0, 0, -1, 0}}, {1, {0, 0, -1, 0}}};
    int calls = 0;
    try {
      CpuBackend().run(clips, jobs, test::defaultModel(), [&](size_t, const Clip&) { ++calls; });
      ADD_FAILURE() << "accepted fps " << fps;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("clip 1: fps "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("is not from 1 to 1000"), std::string::npos);
    }
    EXPECT_EQ(calls, 0);
    EXPECT_THROW(modifyClip(clips[1], {0, 0, -1, 0}, test::defaultModel()), InputError);
  }
}

// What the modifier can produce is bounded by the clip's largest value (docs/algorithm.md,
// "Bounds"); a clip that could leave float range is refused before any job, and no result of an
// accepted clip is ever beyond the bound.
TEST(Batch, AClipThatCouldLeaveFloatRangeIsRejectedBeforeAnyRuns) {
  const Model model = test::defaultModel();
  // (1 + A_free) (max A x + max |B|): the largest slope is Strong's 1.35, the largest offset
  // Direct's 128 on the eyelid.
  EXPECT_DOUBLE_EQ(modifiedBound(model.tables, 1000), (1 + 0.3) * (1.35 * 1000 + 128));
  // The bound is affine in x: the largest value it accepts.
  const double atZero = modifiedBound(model.tables, 0);
  const double limit = (kMaxModifiedMagnitude - atZero) / (modifiedBound(model.tables, 1) - atZero);
  std::vector<Clip> clips{test::realClipData()[0], test::realClipData()[1]};
  const std::vector<Job> jobs{{0, {}}, {1, {1, 1, -1, -1}}};
  int calls = 0;
  const JobSink count = [&](size_t, const Clip&) { ++calls; };
  clips[1].value(40, test::kSqueezeLEyebrow) = static_cast<float>(limit * 1.01);
  try {
    CpuBackend().run(clips, jobs, model, count);
    ADD_FAILURE() << "accepted a value of " << limit * 1.01;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("clip 1: frame 40, squeeze_l_eyebrow: the value "),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("under the default tables"), std::string::npos);
  }
  clips[1].value(40, test::kSqueezeLEyebrow) = std::nanf("");  // made in memory: not read
  EXPECT_THROW(CpuBackend().run(clips, jobs, model, count), InputError);
  EXPECT_EQ(calls, 0);
  // Just below the limit the clip runs, and every result is within the bound.
  clips[1].value(40, test::kSqueezeLEyebrow) = static_cast<float>(limit * 0.99);
  CpuBackend().run(clips, jobs, model, [&](size_t, const Clip& out) {
    for (float v : out.values) ASSERT_LE(std::abs(v), kMaxModifiedMagnitude);
  });
}

}  // namespace
}  // namespace facemote
