#pragma once
// The buffers one chunk runs in, allocated once at the largest chunk's size and reused: device
// buffers the passes bind, and on devices whose storage memory the host cannot map (discrete
// GPUs), host-visible staging buffers copied to and from them in the chunk's submission.
#include <cstdint>
#include <optional>
#include <span>

#include "host/batch_planner.h"
#include "host/vk/buffer.h"
#include "host/vk/buffer_view.h"
#include "host/vk/command.h"
#include "host/vk/context.h"
#include "host/vk/descriptor.h"
#include "host/vulkan_options.h"
#include "shaders/modifier_layout.h"

namespace facemote::vk {

// The chunks in flight: options.chunksInFlight, or for 0 two, but one on a CPU device unless
// every clip is shorter than kParallelUnpackFrames (0 frames: not known). On lavapipe the device's
// threads are the host's cores: with long clips a second set halves each chunk and splits jobs
// into narrower dispatches (W2 ran at 4.7x the CPU reference with two against 7.2x with one; at
// 20,000 frames two were 3-5% slower). Short clips gain from two: the host formats one chunk's
// outputs while the device runs the next (W1's FAP output -7%, docs/performance.md, "Chunks in
// flight").
std::uint32_t chunksInFlightFor(const DeviceInfo& info, const VulkanOptions& options,
                                std::uint64_t longestClipFrames);

// The limits of one set of chunk buffers that the options and the device allow: a binding within
// maxChunkBytes / chunksInFlight (so every set in flight together holds what one did before),
// maxStorageBufferRange, maxMemoryAllocationSize and maxTexelBufferElements texels (the passes
// read the data buffers as RGBA32F texels too); as many parts as maxPartsPerChunk /
// chunksInFlight and the stats binding allow.
PlanLimits planLimits(const DeviceInfo& info, const VulkanOptions& options);

// Whether the host reaches the chunk buffers through staging buffers: when `forced` (tests run
// the discrete-GPU path on lavapipe) or when the device's memory is not unified (a discrete GPU:
// its storage buffers live in DEVICE_LOCAL memory the host does not map, docs/vulkan.md).
bool stagedTransfers(const DeviceInfo& info, bool forced);

// What the buffers must hold: the largest chunk of a BatchPlan.
struct ChunkCapacity {
  std::uint64_t inputFloats = 1;
  std::uint64_t outputFloats = 1;
  std::uint32_t parts = 1;
};

// Move-only (the Buffers are). Throws VulkanError (VK_ERROR_OUT_OF_DEVICE_MEMORY or
// _HOST_MEMORY) when an allocation fails, so the caller can retry with smaller chunks.
class ChunkBuffers {
 public:
  // The bytes a part takes in the Jobs binding: its JobDesc and one word of the sustain order.
  static constexpr std::uint32_t kPartBytes = sizeof(gpu::JobDesc) + 4;

  // `staging` (stagedTransfers): go through staging buffers; also where a device buffer is not
  // mapped.
  ChunkBuffers(const Context& context, const ChunkCapacity& capacity, const gpu::ModelTables& model,
               bool staging);

  // Whether these buffers hold chunks of `capacity`.
  bool holds(const ChunkCapacity& capacity) const;
  // Replaces the model the passes read (the constructor writes the first); not while a
  // submission runs.
  void writeModel(const gpu::ModelTables& model);

  // Where the host writes the chunk's inputs and job parts, and reads its outputs.
  std::span<float> inputs() const { return hostIn().as<float>(); }
  std::span<gpu::JobDesc> jobs() const { return hostJobs().as<gpu::JobDesc>(); }
  // The words after a chunk's `parts` JobDescs, where its sustain order goes (one a part at
  // most; PassConstants::orderWords).
  std::span<std::uint32_t> orderAfter(std::uint32_t parts) const {
    return hostJobs().as<std::uint32_t>().subspan(parts * gpu::kJobDescWords, parts);
  }
  std::span<gpu::ChannelStats> stats() const { return hostStats().as<gpu::ChannelStats>(); }
  std::span<const float> outputs() const { return hostOut().as<const float>(); }

  // Flushes what the host wrote (the first `inputFloats`, and `parts` jobs, their order and
  // stats) and,
  // when staged, records the copies to the device buffers and the barrier before the passes.
  void recordUpload(CommandBuffer& commands, std::uint64_t inputFloats, std::uint32_t parts) const;
  // Records what makes the first `outputFloats` outputs readable by the host after the wait.
  void recordDownload(CommandBuffer& commands, std::uint64_t outputFloats) const;
  // Invalidates the outputs' host view; call after the wait, before outputs().
  void invalidateOutputs(std::uint64_t outputFloats) const;

  // A set binding every buffer to its gpu::kBinding* (input, output and envelope twice: as
  // storage and as texels).
  DescriptorSet makeSet(const DescriptorLayout& layout) const;

 private:
  const Buffer& hostIn() const { return stageIn_ ? *stageIn_ : input_; }
  const Buffer& hostJobs() const { return stageJobs_ ? *stageJobs_ : jobs_; }
  const Buffer& hostStats() const { return stageStats_ ? *stageStats_ : stats_; }
  const Buffer& hostOut() const { return stageOut_ ? *stageOut_ : output_; }

  const Context* context_;
  ChunkCapacity capacity_;
  Buffer input_, output_, envelope_, jobs_, stats_, model_;
  BufferView inputTexels_, outputTexels_, envelopeTexels_;             // RGBA32F: one texel a quad
  std::optional<Buffer> stageIn_, stageJobs_, stageStats_, stageOut_;  // only when staged
};

}  // namespace facemote::vk
