// The Vulkan backend's faults, injected (host/vk/fault_injection.h): a failed allocation is retried
// with smaller chunks and gives the same outputs, or fails clearly before any output; a lost device
// stops the run with only complete outputs delivered; a failed pipeline (made on first use) fails
// the run before any output and leaks nothing. Every faulty context runs with validation on, and
// any message fails the test.
#include <gtest/gtest.h>

#include <cstring>
#include <initializer_list>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core_cpu/batch.h"
#include "core_cpu/error.h"
#include "core_cpu/synth.h"
#include "host/batch_planner.h"
#include "host/chunk_buffers.h"
#include "host/vk/fault_injection.h"
#include "host/vk/vk_check.h"
#include "host/vulkan_backend.h"
#include "tests/vulkan/vk_test_env.h"

namespace facemote::vk::test {
namespace {

using Outputs = std::map<std::size_t, Clip>;

// A validated Context with `faults` injected, checked as VkTest checks its own: once it is
// destroyed, any validation message (leaked objects included) fails the test. Declare it before
// the objects that borrow it.
class FaultyDevice {
 public:
  explicit FaultyDevice(const FaultInjection& faults)
      : context_(makeValidatedContext({}, faults)),
        log_(context_ ? context_->validationLog() : nullptr) {}
  ~FaultyDevice() {
    context_.reset();
    if (log_) expectNoValidationMessages(*log_, "with faults injected");
  }
  FaultyDevice(const FaultyDevice&) = delete;
  FaultyDevice& operator=(const FaultyDevice&) = delete;

  bool made() const { return context_ != nullptr; }
  const Context& context() const { return *context_; }

 private:
  std::unique_ptr<Context> context_;
  std::shared_ptr<ValidationLog> log_;
};

const Model& defaultModel() {
  static const Model model{defaultTables(), std::nullopt};
  return model;
}

// Runs the jobs, keeping what the sink got, until the backend throws.
void runInto(VulkanBackend& backend, const std::vector<Clip>& clips, const std::vector<Job>& jobs,
             Outputs& out) {
  backend.run(clips, jobs, defaultModel(), [&](std::size_t j, const Clip& c) {
    EXPECT_FALSE(out.contains(j)) << "job " << j << " delivered twice";
    out.emplace(j, c);
  });
}

Outputs runEveryJob(VulkanBackend& backend, const std::vector<Clip>& clips,
                    const std::vector<Job>& jobs) {
  Outputs out;
  runInto(backend, clips, jobs, out);
  EXPECT_EQ(out.size(), jobs.size());
  return out;
}

bool sameClipBits(const Clip& a, const Clip& b) {
  return a.frames == b.frames && a.values.size() == b.values.size() &&
         std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(float)) == 0;
}

// Every delivered output is the uninjected run's, bit for bit.
void expectSameOutputs(const Outputs& got, const Outputs& expected) {
  for (const auto& [job, clip] : got) {
    EXPECT_TRUE(sameClipBits(clip, expected.at(job))) << "job " << job << " differs";
  }
}

// `e` carries `result` and its message has every phrase.
void expectError(const VulkanError& e, VkResult result,
                 std::initializer_list<std::string_view> phrases) {
  EXPECT_EQ(e.result(), result) << e.what();
  for (std::string_view phrase : phrases) {
    EXPECT_NE(std::string_view(e.what()).find(phrase), std::string_view::npos)
        << "lacks '" << phrase << "': " << e.what();
  }
}

// What a run that must fail left: the outputs the sink got, and the error's message.
struct Failure {
  Outputs delivered;
  std::string message;
};

// Runs the jobs expecting a VulkanError (expectError's checks).
Failure runExpectingError(VulkanBackend& backend, const std::vector<Clip>& clips,
                          const std::vector<Job>& jobs, VkResult result,
                          std::initializer_list<std::string_view> phrases) {
  Failure failure;
  try {
    runInto(backend, clips, jobs, failure.delivered);
    ADD_FAILURE() << "the run succeeded despite the injected fault";
  } catch (const VulkanError& e) {
    expectError(e, result, phrases);
    failure.message = e.what();
  }
  return failure;
}

std::vector<Job> everyEffortOn(const std::vector<Clip>& clips) {
  const std::vector<Effort> efforts{{}, {1, -1, 0, 1}, {0, 0, 1, 0}, {0, 0, -1, 0}, {1, 1, 1, -1}};
  std::vector<Job> jobs;
  for (std::uint32_t c = 0; c < clips.size(); ++c)
    for (const Effort& e : efforts) jobs.push_back({c, e});
  return jobs;
}

using VulkanFaultTest = VkTest;

TEST_F(VulkanFaultTest, AFailedAllocationIsRetriedWithSmallerChunksAndGivesTheSameOutputs) {
  const std::vector<Clip> clips{synthesizeClip({.seed = 1, .frames = 300}),
                                synthesizeClip({.seed = 2, .frames = 97}),
                                synthesizeClip({.seed = 4, .frames = 500, .fps = 30.0})};
  const std::vector<Job> jobs = everyEffortOn(clips);
  VulkanOptions options;
  options.profile = true;  // counts the chunks
  VulkanBackend reference(context(), options);
  const Outputs expected = runEveryJob(reference, clips, jobs);
  // 64 KiB: the whole batch's input alone is 51 x 900 floats (179 KiB), so the first plan fails;
  // the model (a few KiB) and the smaller chunks' buffers fit.
  const FaultyDevice device(FaultInjection{.failAllocationsFromBytes = 64 << 10});
  ASSERT_TRUE(device.made());
  VulkanBackend retried(device.context(), options);
  const Outputs got = runEveryJob(retried, clips, jobs);
  EXPECT_GT(retried.profile().chunks, reference.profile().chunks) << "no smaller chunks were used";
  expectSameOutputs(got, expected);
}

TEST_F(VulkanFaultTest, AnAllocationFailingEvenForTheSmallestChunkIsAClearErrorAndNoOutput) {
  // 1000-byte bindings halve to 500 and stop there: 250 would not hold one 61-frame channel,
  // which is padded to a quad (64 frames, 256 bytes).
  const std::vector<Clip> clips{synthesizeClip({.seed = 1, .frames = 61})};
  const std::vector<Job> jobs{{0, Effort{}}, {0, Effort{1, 0, 0, 0}}};
  VulkanOptions options;
  options.maxChunkBytes = 1000;
  const FaultyDevice device(FaultInjection{.failAllocationsFromBytes = 1});  // every allocation
  ASSERT_TRUE(device.made());
  VulkanBackend backend(device.context(), options);
  const Failure failure = runExpectingError(
      backend, clips, jobs, VK_ERROR_OUT_OF_DEVICE_MEMORY,
      {"cannot allocate the modifier's buffers, even for chunks of 500 bytes",
       "bytes of memory type", "vkAllocateMemory failed with VK_ERROR_OUT_OF_DEVICE_MEMORY"});
  EXPECT_TRUE(failure.delivered.empty())
      << "the sink got " << failure.delivered.size() << " output(s), the neutral one included";
}

// The jobs whose every part is in the first `done` chunks of `plan`, and the neutral jobs (which
// the backend delivers before any chunk).
std::set<std::size_t> completeAfter(const BatchPlan& plan, std::size_t done,
                                    const std::vector<Job>& jobs) {
  std::set<std::size_t> complete;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (jobs[j].effort.neutral()) complete.insert(j);
  }
  for (std::size_t c = 0; c < done; ++c) {
    for (const JobPart& part : plan.chunk(c).parts) {
      if (part.lastOfJob) complete.insert(part.job);
    }
  }
  return complete;
}

std::set<std::size_t> keysOf(const Outputs& outputs) {
  std::set<std::size_t> keys;
  for (const auto& [job, clip] : outputs) keys.insert(job);
  return keys;
}

// With 1, 2 or 3 chunks in flight: the fence waits come in chunk order, so the wait that fails is
// that chunk's, and the chunks submitted after it are waited for and dropped.
class VulkanFaultInFlightTest : public VkTest,
                                public ::testing::WithParamInterface<std::uint32_t> {};

TEST_P(VulkanFaultInFlightTest, ADeviceLostAtAnyChunkDeliversOnlyTheJobsCompleteBeforeIt) {
  const std::vector<Clip> clips{synthesizeClip({.seed = 1, .frames = 300}),
                                synthesizeClip({.seed = 2, .frames = 97})};
  const std::vector<Job> jobs{{0, Effort{}}, {0, Effort{1, -1, 0, 1}}, {1, Effort{0, 0, 1, 0}},
                              {1, Effort{}}, {1, Effort{0, 0, -1, 0}}, {0, Effort{-1, 1, 1, -1}}};
  VulkanOptions options;
  options.chunksInFlight = GetParam();
  // 8192 floats a binding and set: a 300-frame job is two parts of 26 and 25 channels, each in its
  // own chunk; a 97-frame job (51 x 100 floats) fills a chunk alone.
  options.maxChunkBytes = 32768 * GetParam();
  VulkanBackend reference(context(), options);
  std::vector<PlanJob> todo;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (!jobs[j].effort.neutral()) todo.push_back({j, jobs[j].clip});
  }
  const std::vector<std::uint64_t> frames{300, 97};
  const BatchPlan plan(frames, todo, planLimits(context().info(), options));
  ASSERT_EQ(plan.chunkCount(), 6u) << "the plan this test is about changed";
  ASSERT_FALSE(plan.chunk(0).parts.back().lastOfJob) << "no job is split across chunks";
  // Submissions a run makes besides its chunks' (a staged model upload a set, on discrete GPUs).
  const std::uint32_t before = context().faults().submissions();
  const Outputs expected = runEveryJob(reference, clips, jobs);
  const auto setup =
      static_cast<std::uint32_t>(context().faults().submissions() - before - plan.chunkCount());
  for (std::uint32_t lost = 1; lost <= plan.chunkCount(); ++lost) {
    SCOPED_TRACE("device lost at chunk " + std::to_string(lost));
    const FaultyDevice device(FaultInjection{.loseDeviceAtSubmission = setup + lost});
    ASSERT_TRUE(device.made());
    VulkanBackend backend(device.context(), options);
    const Failure failure =
        runExpectingError(backend, clips, jobs, VK_ERROR_DEVICE_LOST, {"was lost"});
    EXPECT_EQ(keysOf(failure.delivered), completeAfter(plan, lost - 1, jobs));
    expectSameOutputs(failure.delivered, expected);
  }
}

INSTANTIATE_TEST_SUITE_P(InFlight, VulkanFaultInFlightTest, ::testing::Values(1u, 2u, 3u),
                         [](const ::testing::TestParamInfo<std::uint32_t>& info) {
                           return "Chunks" + std::to_string(info.param);
                         });

TEST_F(VulkanFaultTest, ADeviceLostWhileStagingTheModelIsReportedAsALossAndDeliversNothing) {
  const std::vector<Clip> clips{synthesizeClip({.seed = 3, .frames = 40})};
  const std::vector<Job> jobs{{0, Effort{}}, {0, Effort{0, 1, 0, 0}}};
  VulkanOptions options;
  options.forceStaging = true;  // the model goes up in its own submission as the buffers are made
  const FaultyDevice device(FaultInjection{.loseDeviceAtSubmission = 1});
  ASSERT_TRUE(device.made());
  VulkanBackend backend(device.context(), options);
  const Failure failure =
      runExpectingError(backend, clips, jobs, VK_ERROR_DEVICE_LOST, {"was lost"});
  EXPECT_EQ(failure.message.find("cannot allocate"), std::string::npos)
      << "a lost device reported as a failed allocation: " << failure.message;
  EXPECT_TRUE(failure.delivered.empty()) << "the sink got " << failure.delivered.size();
}

TEST_F(VulkanFaultTest, AFailedPipelineFailsTheRunNamingThePassAndLeaksNothing) {
  // The run's pipelines are made before its first chunk, on several threads, with the faults
  // drawn in the order the passes run: the fused pass first, then sustain (a Sustained job),
  // then clamp (a model with ranges is another test's; here two).
  // The run stops before any output; the pipelines made before it are freed (a leak would be
  // reported by the validation layer as the faulty device is destroyed).
  const std::vector<Clip> clips{synthesizeClip({.seed = 5, .frames = 120})};
  const std::vector<Job> jobs{{0, Effort{0, 0, 1, 0}}, {0, Effort{0, 0, -1, 0}}};
  for (const auto& [failing, pass] : {std::pair{1u, "fused"}, std::pair{2u, "sustain"}}) {
    SCOPED_TRACE("failing pipeline " + std::to_string(failing) + " (" + pass + ")");
    const FaultyDevice device(FaultInjection{.failPipelinesFrom = failing});
    ASSERT_TRUE(device.made());
    VulkanBackend backend(device.context(), VulkanOptions{});
    const Failure failure =
        runExpectingError(backend, clips, jobs, VK_ERROR_OUT_OF_HOST_MEMORY,
                          {"cannot create the modifier's " + std::string(pass) + " pipeline",
                           "vkCreateComputePipelines failed with VK_ERROR_OUT_OF_HOST_MEMORY"});
    EXPECT_TRUE(failure.delivered.empty()) << "the sink got " << failure.delivered.size();
    EXPECT_EQ(backend.pipelinesCreated(), failing - 1);
  }
}

TEST(VulkanFaultOptionsTest, TheOptionsFaultsReachTheBackendsOwnContext) {
  VulkanOptions options;
  options.faults.failPipelinesFrom = 1;
  VulkanBackend backend(options);
  const std::vector<Clip> clips{synthesizeClip({.seed = 5, .frames = 120})};
  const std::vector<Job> jobs{{0, Effort{0, 0, 1, 0}}};
  try {
    backend.run(clips, jobs, defaultModel(), [](std::size_t, const Clip&) {
      ADD_FAILURE() << "an output without its pipeline";
    });
    ADD_FAILURE() << "options.faults did not reach the backend's context";
  } catch (const VulkanError& e) {
    expectError(e, VK_ERROR_OUT_OF_HOST_MEMORY, {"cannot create the modifier's fused pipeline"});
  }
}

TEST(FaultInjectionParseTest, ReadsEveryFaultAndNothingFromEmptyText) {
  EXPECT_EQ(parseFaultInjection(""), FaultInjection{});
  const FaultInjection all = parseFaultInjection(
      "allocations-fail-from:65536,device-lost-at-submission:3,pipelines-fail-from:2");
  EXPECT_EQ(all.failAllocationsFromBytes, 65536u);
  EXPECT_EQ(all.loseDeviceAtSubmission, 3u);
  EXPECT_EQ(all.failPipelinesFrom, 2u);
  EXPECT_EQ(parseFaultInjection("device-lost-at-submission:1").loseDeviceAtSubmission, 1u);
}

TEST(FaultInjectionParseTest, RefusesUnknownFaultsAndBadNumbersNamingThem) {
  for (const char* bad : {"disk-full:1", "device-lost-at-submission", "device-lost-at-submission:0",
                          "pipelines-fail-from:x", "pipelines-fail-from:-1",
                          "pipelines-fail-from:99999999999", "allocations-fail-from:1,,"}) {
    SCOPED_TRACE(bad);
    try {
      parseFaultInjection(bad);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("fault injection '"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace facemote::vk::test
