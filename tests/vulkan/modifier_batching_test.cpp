// What a user of the Vulkan backend relies on besides accuracy: a job's output does not depend on
// how the batch is cut (bitwise, on one device), unaffected FAPs, masks and FAP 1/2 fields pass
// through, neutral jobs return the input exactly, long clips split by channel, and bad input fails
// before any output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core_cpu/batch.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/mask_widening.h"
#include "core_cpu/modifier.h"
#include "core_cpu/synth.h"
#include "host/batch_planner.h"
#include "host/chunk_buffers.h"
#include "host/chunk_io.h"
#include "host/vulkan_backend.h"
#include "tests/vulkan/vk_test_env.h"

namespace facemote::vk::test {
namespace {

using Outputs = std::map<std::size_t, Clip>;

Outputs runAll(VulkanBackend& backend, const std::vector<Clip>& clips, const std::vector<Job>& jobs,
               Holding holding = Holding::kMaskedOut) {
  Outputs out;
  const Model model{defaultTables(), std::nullopt};
  const JobSink sink = [&](std::size_t j, const Clip& c) {
    EXPECT_FALSE(out.contains(j)) << "job " << j << " delivered twice";
    out.emplace(j, c);
  };
  if (holding == Holding::kNone) {
    backend.runUnheld(clips, jobs, model, sink);
  } else {
    backend.run(clips, jobs, model, sink);
  }
  EXPECT_EQ(out.size(), jobs.size());
  return out;
}

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

std::vector<Clip> someClips() {
  return {synthesizeClip({.seed = 1, .frames = 300}), synthesizeClip({.seed = 2, .frames = 97}),
          synthesizeClip({.seed = 3, .frames = 1, .symmetric = false}),
          synthesizeClip({.seed = 4, .frames = 500, .fps = 30.0})};
}

// Sustained at 1.2, 3.6 and 6.6 passes (at 25 fps) too: a chunk of one of them runs
// sustain.comp's 2-, 4- and 10-stage cascades, the batch the 12-stage one.
const std::vector<Effort> kEfforts{{1, -1, 0, 1},       {0, 0, 0, -1},       {0, 0, 1, 0},
                                   {0, 0, -1, 0},       {1, 1, 1, -1},       {-1, -1, -1, -1},
                                   {0, 0, -0.1f, 0.5f}, {0, 0.5f, -0.3f, 0}, {0.5f, 0, -0.55f, -1}};

// Every clip under every one of kEfforts, clip-major.
std::vector<Job> everyEffort(const std::vector<Clip>& clips) {
  std::vector<Job> jobs;
  for (std::uint32_t c = 0; c < clips.size(); ++c)
    for (const Effort& e : kEfforts) jobs.push_back({c, e});
  return jobs;
}

class VulkanBatchingTest : public VkTest, public ::testing::WithParamInterface<DataLayout> {};

TEST_P(VulkanBatchingTest, OutputDoesNotDependOnHowTheBatchIsCut) {
  const std::vector<Clip> clips = someClips();
  const std::vector<Job> many = everyEffort(clips);
  VulkanOptions options;
  options.layout = GetParam();
  VulkanBackend whole(context(), options);
  const Outputs together = runAll(whole, clips, many);
  // Tiny chunks: 2 KiB bindings split the 300- and 500-frame clips by channel and put each
  // part in its own chunk.
  options.maxChunkBytes = 2048;
  options.maxPartsPerChunk = 3;
  VulkanBackend tiny(context(), options);
  const Outputs chunked = runAll(tiny, clips, many);
  for (std::size_t j = 0; j < many.size(); ++j) {
    const Outputs alone = runAll(whole, clips, {many[j]});
    EXPECT_TRUE(sameBits(together.at(j).values, alone.at(0).values)) << "job " << j << " alone";
    EXPECT_TRUE(sameBits(together.at(j).values, chunked.at(j).values)) << "job " << j << " chunked";
  }
}

bool startsWith(const std::string& text, const std::string& prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}

// Every pipeline a run uses is created before its first chunk, all together (prepare): none is
// left for record() to create on first use, which would be noted after the summary line. The
// jobs meet several r0s, every cascade size, the separate passes (Free at 120 fps is too wide to
// fuse) and the spread passes past level 0.
TEST_P(VulkanBatchingTest, EveryPipelineARunUsesIsMadeBeforeItsFirstChunk) {
  std::vector<Clip> clips = someClips();
  clips.push_back(synthesizeClip({.seed = 6, .frames = 400, .fps = 120.0}));
  std::vector<std::string> notes;
  VulkanOptions options;
  options.layout = GetParam();
  options.notice = [&](const std::string& note) { notes.push_back(note); };
  VulkanBackend backend(context(), options);
  runAll(backend, clips, everyEffort(clips));
  const auto summary = std::find_if(notes.begin(), notes.end(), [](const std::string& note) {
    return note.find(" pipelines in ") != std::string::npos;
  });
  ASSERT_NE(summary, notes.end()) << "no pipelines were created together";
  const auto created = [](const std::string& note) { return startsWith(note, "created the "); };
  const auto before = std::count_if(notes.begin(), summary, created);
  EXPECT_EQ(std::count_if(summary, notes.end(), created), 0) << "a pipeline made on first use";
  EXPECT_EQ(backend.pipelinesCreated(), static_cast<std::uint32_t>(before));
  for (const std::string pass : {"fused", "modulate", "analyze", "free", "sustain"}) {
    EXPECT_TRUE(std::any_of(notes.begin(), summary, [&](const std::string& note) {
      return startsWith(note, "created the " + pass + " pipeline");
    })) << pass;
  }
}

// The jobs in the order the sink got them, and their outputs.
struct Delivery {
  std::vector<std::size_t> order;
  Outputs outputs;
};

Delivery runInOrder(VulkanBackend& backend, const std::vector<Clip>& clips,
                    const std::vector<Job>& jobs) {
  Delivery d;
  const Model model{defaultTables(), std::nullopt};
  backend.run(clips, jobs, model, [&](std::size_t j, const Clip& c) {
    d.order.push_back(j);
    d.outputs.emplace(j, c);
  });
  EXPECT_EQ(d.outputs.size(), jobs.size());
  return d;
}

// The chunks-in-flight counts that OutputAndOrderDoNotDependOnChunksInFlight compares with one:
// 2 and 3, or only 3 where BATCHING_IN_FLIGHT=3 (the ASan pass, tests/CMakeLists.txt: a run
// with 3 sets takes the paths a run with 2 takes, and the release pass runs both).
std::vector<std::uint32_t> inFlightCounts() {
  const char* only = std::getenv("BATCHING_IN_FLIGHT");
  if (only != nullptr && std::string_view(only) == "3") return {3};
  return {2, 3};
}

// Chunks in flight (each in its own buffer set, packed and unpacked while another runs) change
// neither a bit of any output nor the order the sink gets them in, mapped or staged, in big
// chunks and in tiny ones (each set's share of the budget: more chunks than sets, and split jobs).
TEST_P(VulkanBatchingTest, OutputAndOrderDoNotDependOnChunksInFlight) {
  const std::vector<Clip> clips = someClips();
  const std::vector<Job> jobs = everyEffort(clips);
  for (const bool staged : {false, true}) {
    for (const std::uint64_t budget : {std::uint64_t{32} << 20, std::uint64_t{2048}}) {
      VulkanOptions options;
      options.layout = GetParam();
      options.forceStaging = staged;
      options.chunksInFlight = 1;
      options.maxChunkBytes = budget;
      options.profile = true;  // counts the chunks
      VulkanBackend serial(context(), options);
      const Delivery expected = runInOrder(serial, clips, jobs);
      if (budget == 2048) {
        EXPECT_GT(serial.profile().chunks, 3u) << "fewer chunks than sets";
      }
      for (const std::uint32_t inFlight : inFlightCounts()) {
        SCOPED_TRACE(std::to_string(inFlight) + " in flight, budget " + std::to_string(budget) +
                     (staged ? ", staged" : ", mapped"));
        options.chunksInFlight = inFlight;
        options.maxChunkBytes = budget * inFlight;  // the same chunks as the serial run's
        VulkanBackend overlapped(context(), options);
        const Delivery got = runInOrder(overlapped, clips, jobs);
        EXPECT_EQ(got.order, expected.order);
        for (std::size_t j = 0; j < jobs.size(); ++j) {
          EXPECT_TRUE(sameBits(got.outputs.at(j).values, expected.outputs.at(j).values))
              << "job " << j;
        }
        options.maxChunkBytes = budget;  // the budget shared: smaller chunks, the same bits
        VulkanBackend shared(context(), options);
        const Delivery smaller = runInOrder(shared, clips, jobs);
        EXPECT_EQ(smaller.order, expected.order) << "shared budget";
        for (std::size_t j = 0; j < jobs.size(); ++j) {
          EXPECT_TRUE(sameBits(smaller.outputs.at(j).values, expected.outputs.at(j).values))
              << "job " << j << ", shared budget";
        }
      }
    }
  }
}

// Runs `jobs` whole and in frame windows of each of `windows` frames; every output the same bits.
void expectSameInEveryWindow(const Context& context, DataLayout layout,
                             const std::vector<Clip>& clips, const std::vector<Job>& jobs,
                             std::initializer_list<std::uint32_t> windows) {
  VulkanOptions options;
  options.layout = layout;
  VulkanBackend whole(context, options);
  const Outputs reference = runAll(whole, clips, jobs);
  for (const std::uint32_t window : windows) {
    options.maxWindowFrames = window;
    VulkanBackend windowed(context, options);
    const Outputs out = runAll(windowed, clips, jobs);
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      EXPECT_TRUE(sameBits(reference.at(j).values, out.at(j).values))
          << "job " << j << ", windows of " << window << " frames";
    }
  }
}

// Frame windows (one dispatch each, lavapipe's loop budget) do not change a bit: every pass
// reads the halo it needs, however small the window (4 frames is below Sustained's 24-frame
// halo and the envelope's 8-frame reach).
TEST_P(VulkanBatchingTest, OutputDoesNotDependOnFrameWindows) {
  const std::vector<Clip> clips = someClips();
  expectSameInEveryWindow(context(), GetParam(), clips, everyEffort(clips), {4, 64, 100});
}

// The same for Sustained's spread passes at high rates (at level 2 a pass reads taps 3 * 8
// frames away, across windows).
TEST_P(VulkanBatchingTest, SpreadPassesDoNotDependOnFrameWindows) {
  const std::vector<Clip> clips{synthesizeClip({.seed = 9, .frames = 401, .fps = 1000})};
  const std::vector<Job> jobs{{0, Effort{0, 0, -1, 0}}, {0, Effort{0, 0, -0.004f, -1}}};
  expectSameInEveryWindow(context(), GetParam(), clips, jobs, {64, 100});
}

TEST_P(VulkanBatchingTest, PassThroughAndNeutralIdentity) {
  const std::vector<Clip> clips = someClips();
  std::vector<Job> jobs;
  for (std::uint32_t c = 0; c < clips.size(); ++c) {
    jobs.push_back({c, Effort{}});
    jobs.push_back({c, Effort{-1, 1, -1, -1}});
  }
  VulkanOptions options;
  options.layout = GetParam();
  VulkanBackend backend(context(), options);
  const Outputs out = runAll(backend, clips, jobs);
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const Clip& in = clips[jobs[j].clip];
    const Clip& o = out.at(j);
    EXPECT_EQ(o.mask, in.mask);
    EXPECT_EQ(o.visemes, in.visemes);
    EXPECT_EQ(o.expressions, in.expressions);
    EXPECT_EQ(o.frames, in.frames);
    EXPECT_EQ(o.fps, in.fps);
    if (jobs[j].effort.neutral()) {
      EXPECT_TRUE(sameBits(o.values, in.values)) << "neutral job " << j;
      continue;
    }
    for (const FapInfo& info : fapTable()) {
      if (info.affected) continue;
      for (int f = 0; f < in.frames; ++f) {
        ASSERT_EQ(std::memcmp(&o.values[Clip::index(f, info.number)],
                              &in.values[Clip::index(f, info.number)], sizeof(float)),
                  0)
            << info.name << " frame " << f;
      }
    }
  }
}

// runUnheld gives the values run() gives on the clips with every affected frame masked in, bit
// for bit, and leaves each output its input's masks. The synthesized clips mask out the FAPs they
// never animate and, in some, the eyelids between blinks, so run() on them holds values.
TEST_P(VulkanBatchingTest, RunUnheldIsARunOnEveryAffectedFrameMaskedIn) {
  const std::vector<Clip> clips = someClips();
  std::vector<Clip> everyFrame;
  for (const Clip& clip : clips) everyFrame.push_back(maskEveryAffectedFrame(clip));
  std::vector<Job> jobs = everyEffort(clips);
  jobs.push_back({1, Effort{}});
  VulkanOptions options;
  options.layout = GetParam();
  VulkanBackend backend(context(), options);
  const Outputs expected = runAll(backend, everyFrame, jobs);
  const Outputs unheld = runAll(backend, clips, jobs, Holding::kNone);
  const Outputs held = runAll(backend, clips, jobs);
  std::size_t holding = 0;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    EXPECT_TRUE(sameBits(unheld.at(j).values, expected.at(j).values)) << "job " << j;
    EXPECT_EQ(unheld.at(j).mask, clips[jobs[j].clip].mask) << "job " << j;
    holding += sameBits(held.at(j).values, expected.at(j).values) ? 0 : 1;
  }
  EXPECT_GT(holding, 0u) << "run() held no value: the clips test nothing";
}

INSTANTIATE_TEST_SUITE_P(Layouts, VulkanBatchingTest,
                         ::testing::Values(DataLayout::kChannel, DataLayout::kInterleaved),
                         [](const ::testing::TestParamInfo<DataLayout>& info) {
                           return std::string(layoutName(info.param));
                         });

using VulkanBackendErrorTest = VkTest;

TEST_F(VulkanBackendErrorTest, BadJobsAndTooLongClipsFailBeforeAnyOutput) {
  const std::vector<Clip> clips{synthesizeClip({.seed = 1, .frames = 600})};
  VulkanOptions options;
  options.maxChunkBytes = 1024;  // 256 frames per channel at most
  VulkanBackend backend(context(), options);
  const Model model{defaultTables(), std::nullopt};
  int delivered = 0;
  const JobSink sink = [&](std::size_t, const Clip&) { ++delivered; };
  const std::vector<Job> tooLong{{0, Effort{}}, {0, Effort{1, 0, 0, 0}}};
  try {
    backend.run(clips, tooLong, model, sink);
    ADD_FAILURE() << "a 600-frame clip fit 1 KiB bindings";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("600 frames"), std::string::npos) << e.what();
  }
  const std::vector<Job> bad{{0, Effort{}}, {1, Effort{}}};
  EXPECT_THROW(backend.run(clips, bad, model, sink), InputError);
  const std::vector<Job> outOfRange{{0, Effort{}}, {0, Effort{2, 0, 0, 0}}};
  EXPECT_THROW(backend.run(clips, outOfRange, model, sink), InputError);
  EXPECT_EQ(delivered, 0);
}

// A clip whose values the modifier could push past the float range is refused before the run
// (validateClip, docs/algorithm.md "Bounds"), naming the frame and FAP of its largest value, and
// nothing is delivered: in both layouts, on a short clip and on a long one.
TEST_F(VulkanBackendErrorTest, AClipThatCouldLeaveFloatRangeIsRefusedBeforeAnyOutput) {
  const Model model{defaultTables(), std::nullopt};
  for (const auto& [frames, bad] : {std::pair{40, 17}, std::pair{40000, 31000}}) {
    Clip clip = synthesizeClip({.seed = 5, .frames = frames});
    clip.value(bad, 3) = 3.0e38f;  // open_jaw, masked in: synthesized clips mask every FAP in
    const std::vector<Clip> clips{clip};
    const std::vector<Job> jobs{{0, Effort{}}, {0, Effort{1, 1, 0, 0}}};  // direct, strong
    const std::string expected =
        "clip 0: frame " + std::to_string(bad) + ", open_jaw: the value 3e+38 could become";
    EXPECT_THROW(modifyClip(clip, jobs[1].effort, model), InputError);
    for (const DataLayout layout : {DataLayout::kChannel, DataLayout::kInterleaved}) {
      VulkanOptions options;
      options.layout = layout;
      VulkanBackend backend(context(), options);
      int delivered = 0;
      try {
        backend.run(clips, jobs, model, [&](std::size_t, const Clip&) { ++delivered; });
        ADD_FAILURE() << layoutName(layout) << ", " << frames << " frames: no error";
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(expected), std::string::npos)
            << layoutName(layout) << ": " << e.what();
        EXPECT_NE(std::string(e.what()).find("under the default tables"), std::string::npos);
      }
      EXPECT_EQ(delivered, 0) << layoutName(layout);
    }
  }
}

// `--device N` beyond the devices is the user's mistake (exit 2 in the CLI), not a device failure.
TEST(VulkanBackendDeviceTest, ADeviceIndexOutOfRangeIsBadInput) {
  VulkanOptions options;
  options.context.deviceIndex = 1000;
  try {
    VulkanBackend backend(options);
    ADD_FAILURE() << "--device 1000 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--device 1000 is out of range"), std::string::npos)
        << e.what();
  }
}

// The backstop behind it: an output the device left non-finite is refused as it is read back,
// naming the frame and FAP, in both layouts, on one thread and on several (a long clip, the bad
// frame in the second thread's half).
TEST_F(VulkanBackendErrorTest, ANonFiniteOutputIsRefusedNamingItsFrameAndFap) {
  for (const auto& [frames, bad] : {std::pair{40, 17}, std::pair{40000, 31000}}) {
    const std::vector<Clip> clips{synthesizeClip({.seed = 5, .frames = frames})};
    const std::uint64_t rows = paddedFrames(static_cast<std::uint64_t>(frames));
    for (const DataLayout layout : {DataLayout::kChannel, DataLayout::kInterleaved}) {
      std::vector<float> outputs(rows * gpu::kChannels, 0.0f);
      // Channel 0 is open_jaw (FAP 3): frame `bad` of it in either layout.
      outputs[layout == DataLayout::kChannel ? bad : bad * gpu::kChannels] = INFINITY;
      const JobPart part{.job = 0, .input = 0, .firstChannel = 0, .channels = gpu::kChannels};
      Clip out = clips[0];
      try {
        readPart(part, layout, outputs, channelMasks(clips)[0], out, 2);
        ADD_FAILURE() << layoutName(layout) << ", " << frames << " frames: no error";
      } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "frame " + std::to_string(bad) +
                                             ", open_jaw: modified value does not fit a float")
            << layoutName(layout);
      }
    }
  }
}

// A discrete GPU (memory not unified) reaches its DEVICE_LOCAL buffers through staging copies on
// its own; lavapipe maps them unless a test forces the staged path.
TEST(ChunkStagingTest, DevicesWithoutUnifiedMemoryStageAndOthersOnlyWhenForced) {
  DeviceInfo discrete;
  discrete.type = VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU;
  discrete.unifiedMemory = false;
  EXPECT_TRUE(stagedTransfers(discrete, false));
  EXPECT_TRUE(stagedTransfers(discrete, true));
  DeviceInfo unified;
  unified.unifiedMemory = true;
  EXPECT_FALSE(stagedTransfers(unified, false));
  EXPECT_TRUE(stagedTransfers(unified, true));
}

TEST_F(VulkanBackendErrorTest, AutoLayoutIsChannelContiguousOnCpuDevices) {
  const VulkanBackend backend(context(), VulkanOptions{});
  const bool cpu = context().info().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  EXPECT_EQ(backend.layout(), cpu ? DataLayout::kChannel : DataLayout::kInterleaved);
  EXPECT_LE(planLimits(context().info(), VulkanOptions{}).bindingBytes,
            context().info().maxStorageBufferRange);
}

TEST_F(VulkanBackendErrorTest, ChunksInFlightAreTwoButOneOnCpuDevicesForLongClips) {
  DeviceInfo info = context().info();
  info.type = VK_PHYSICAL_DEVICE_TYPE_CPU;
  VulkanOptions asked;
  EXPECT_EQ(chunksInFlightFor(info, asked, kParallelUnpackFrames - 1), 2u);
  EXPECT_EQ(chunksInFlightFor(info, asked, kParallelUnpackFrames), 1u);
  EXPECT_EQ(chunksInFlightFor(info, asked, 0), 1u);  // not known
  asked.chunksInFlight = 3;
  EXPECT_EQ(chunksInFlightFor(info, asked, kParallelUnpackFrames), 3u);
  info.type = VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU;
  EXPECT_EQ(chunksInFlightFor(info, VulkanOptions{}, kParallelUnpackFrames), 2u);
  asked.chunksInFlight = 1;
  EXPECT_EQ(chunksInFlightFor(info, asked, 100), 1u);
  VulkanOptions two;
  two.chunksInFlight = 2;
  // Two sets share the budget: each binding gets half of what one set would.
  VulkanOptions one;
  one.chunksInFlight = 1;
  EXPECT_LE(planLimits(info, two).bindingBytes * 2, planLimits(info, one).bindingBytes);
}

}  // namespace
}  // namespace facemote::vk::test
