// The batch interface: the CPU backend gives each job exactly modifyClip's output, and a bad job
// is rejected before any job runs.
#include "core_cpu/batch.h"

#include <gtest/gtest.h>

#include "core_cpu/error.h"
#include "tests/core/modifier_test_support.h"

namespace facemote {
namespace {

TEST(Batch, CpuBackendEqualsModifyClipPerJob) {
  const std::vector<Clip> clips = test::allClips();
  const Model model = test::defaultModel();
  std::vector<Job> jobs;
  for (uint32_t c = 0; c < clips.size(); ++c) {
    for (const Preset& p : presets()) jobs.push_back({c, p.effort});
  }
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

}  // namespace
}  // namespace facemote
