// The outputs of a finished chunk reach the sink whole, in job order and bit for bit the same
// however many threads unpack them; a non-finite output fails the run at its job, after every
// job before it and before any after it.
#include "host/output_assembly.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core_cpu/error.h"
#include "core_cpu/synth.h"

namespace facemote::vk {
namespace {

// `count` whole jobs of short clips (alternating between two), one part each, their outputs in
// the channel layout filled with values that differ per job, channel and frame.
struct ChunkOfWholeJobs {
  explicit ChunkOfWholeJobs(std::size_t count)
      : clips{synthesizeClip({.seed = 1, .frames = 107}),
              synthesizeClip({.seed = 2, .frames = 9})} {
    std::uint64_t offset = 0;
    for (std::size_t j = 0; j < count; ++j) {
      const auto clip = static_cast<std::uint32_t>(j % 2);
      jobs.push_back({clip, Effort{0.5f, 0, 0, 0}});
      chunk.parts.push_back({.job = j,
                             .input = clip,
                             .firstChannel = 0,
                             .channels = gpu::kChannels,
                             .offset = offset});
      offset += paddedFrames(static_cast<std::uint64_t>(clips[clip].frames)) * gpu::kChannels;
    }
    outputs.resize(offset);
    for (std::size_t i = 0; i < outputs.size(); ++i) outputs[i] = static_cast<float>(i % 1000);
    masks = channelMasks(clips);
  }

  std::vector<Clip> clips;
  std::vector<Job> jobs;
  Chunk chunk;
  std::vector<float> outputs;
  std::vector<ClipMasks> masks;
};

struct Delivered {
  std::vector<std::size_t> order;
  std::vector<std::vector<float>> values;
};

Delivered deliverAll(const ChunkOfWholeJobs& c, unsigned threads) {
  OutputAssembly assembly(c.clips, c.jobs, c.masks, DataLayout::kChannel, threads);
  Delivered got;
  assembly.deliver(c.chunk, c.outputs, [&](std::size_t job, const Clip& out) {
    got.order.push_back(job);
    got.values.push_back(out.values);
  });
  return got;
}

TEST(OutputAssemblyTest, ThreadsChangeNeitherTheOutputsNorTheirOrder) {
  const ChunkOfWholeJobs chunk(203);  // several blocks of jobs and a partial one
  const Delivered one = deliverAll(chunk, 1);
  ASSERT_EQ(one.order.size(), 203u);
  for (std::size_t j = 0; j < one.order.size(); ++j) EXPECT_EQ(one.order[j], j);
  // The unpacked values are the chunk's: channel 0 (open_jaw, FAP 3) of job 1's frame 2.
  const std::uint64_t job1 = paddedFrames(107) * gpu::kChannels;
  EXPECT_EQ(one.values[1][std::size_t{2} * kFapCount + 2], chunk.outputs[job1 + 2]);
  for (const unsigned threads : {2u, 3u}) {
    const Delivered many = deliverAll(chunk, threads);
    EXPECT_EQ(many.order, one.order) << threads << " threads";
    for (std::size_t j = 0; j < one.values.size(); ++j) {
      ASSERT_EQ(many.values[j].size(), one.values[j].size());
      EXPECT_EQ(std::memcmp(many.values[j].data(), one.values[j].data(),
                            one.values[j].size() * sizeof(float)),
                0)
          << "job " << j << ", " << threads << " threads";
    }
  }
}

TEST(OutputAssemblyTest, ANonFiniteOutputFailsAtItsJobAfterEveryJobBeforeIt) {
  for (const unsigned threads : {1u, 2u}) {
    ChunkOfWholeJobs chunk(150);
    chunk.outputs[chunk.chunk.parts[101].offset + 3] = NAN;  // job 101, open_jaw, frame 3
    OutputAssembly assembly(chunk.clips, chunk.jobs, chunk.masks, DataLayout::kChannel, threads);
    std::vector<std::size_t> order;
    try {
      assembly.deliver(chunk.chunk, chunk.outputs,
                       [&](std::size_t job, const Clip&) { order.push_back(job); });
      ADD_FAILURE() << threads << " threads: no error";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                "job 101 (clip 1): frame 3, open_jaw: modified value does not fit a float");
    }
    ASSERT_EQ(order.size(), 101u) << threads << " threads";
    for (std::size_t j = 0; j < order.size(); ++j) EXPECT_EQ(order[j], j);
  }
}

}  // namespace
}  // namespace facemote::vk
