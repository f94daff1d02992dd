#include "host/chunk_buffers.h"

#include <algorithm>

#include "host/chunk_io.h"

namespace facemote::vk {
namespace {

constexpr VkDeviceSize kFloat = sizeof(float);
constexpr VkDeviceSize kTexel = gpu::kQuad * kFloat;

// The passes' data buffers: storage buffers, read as texels too (modifier_common.glsl).
Buffer makeData(const Context& context, std::uint64_t floats) {
  const std::uint64_t quads = (floats + gpu::kQuad - 1) / gpu::kQuad;
  return Buffer(context, quads * kTexel, kStorageUsage | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT);
}

BufferView texelsOf(const Context& context, const Buffer& buffer) {
  return BufferView(context, buffer, VK_FORMAT_R32G32B32A32_SFLOAT, kTexel);
}

Buffer makeStage(const Context& context, VkDeviceSize bytes, MemoryRequest memory) {
  return Buffer(context, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                memory);
}

}  // namespace

std::uint32_t chunksInFlightFor(const DeviceInfo& info, const VulkanOptions& options,
                                std::uint64_t longestClipFrames) {
  if (options.chunksInFlight != 0) return options.chunksInFlight;
  if (info.type != VK_PHYSICAL_DEVICE_TYPE_CPU) return 2;
  return longestClipFrames != 0 && longestClipFrames < kParallelUnpackFrames ? 2 : 1;
}

PlanLimits planLimits(const DeviceInfo& info, const VulkanOptions& options) {
  const std::uint32_t sets = chunksInFlightFor(info, options, 0);
  std::uint64_t binding =
      std::min<std::uint64_t>(options.maxChunkBytes / sets, info.maxStorageBufferRange);
  if (info.maxMemoryAllocationSize != 0) {
    binding = std::min<std::uint64_t>(binding, info.maxMemoryAllocationSize);
  }
  binding = std::min<std::uint64_t>(binding, std::uint64_t{info.maxTexelBufferElements} * kTexel);
  const std::uint64_t perPart = gpu::kChannels * sizeof(gpu::ChannelStats);  // the stats binding
  const std::uint64_t parts = std::max<std::uint64_t>(1, binding / perPart);
  const std::uint32_t maxParts = std::max(options.maxPartsPerChunk / sets, 1u);
  return {binding, static_cast<std::uint32_t>(std::min<std::uint64_t>(maxParts, parts))};
}

bool stagedTransfers(const DeviceInfo& info, bool forced) {
  return forced || !info.unifiedMemory;
}

ChunkBuffers::ChunkBuffers(const Context& context, const ChunkCapacity& capacity,
                           const gpu::ModelTables& model, bool staging)
    : context_(&context),
      capacity_(capacity),
      input_(makeData(context, capacity.inputFloats)),
      output_(makeData(context, capacity.outputFloats)),
      envelope_(makeData(context, capacity.outputFloats)),
      jobs_(context, VkDeviceSize{capacity.parts} * kPartBytes),
      stats_(context, VkDeviceSize{capacity.parts} * gpu::kChannels * sizeof(gpu::ChannelStats)),
      model_(context, sizeof(gpu::ModelTables)),
      inputTexels_(texelsOf(context, input_)),
      outputTexels_(texelsOf(context, output_)),
      envelopeTexels_(texelsOf(context, envelope_)) {
  if (staging || !input_.mapped() || !output_.mapped() || !jobs_.mapped() || !stats_.mapped()) {
    stageIn_ = makeStage(context, input_.size(), kUploadMemory);
    stageJobs_ = makeStage(context, jobs_.size(), kUploadMemory);
    stageStats_ = makeStage(context, stats_.size(), kUploadMemory);
    stageOut_ = makeStage(context, output_.size(), kReadbackMemory);
  }
  writeModel(model);
}

bool ChunkBuffers::holds(const ChunkCapacity& capacity) const {
  return capacity.inputFloats <= capacity_.inputFloats &&
         capacity.outputFloats <= capacity_.outputFloats && capacity.parts <= capacity_.parts;
}

void ChunkBuffers::writeModel(const gpu::ModelTables& model) {
  if (stageIn_ || !model_.mapped()) {
    // Through a one-off staging copy when the device buffer is not mapped (or staging is
    // forced), submitted and ordered before later kernels.
    Buffer stage = makeStage(*context_, model_.size(), kUploadMemory);
    stage.write(std::as_bytes(std::span(&model, 1)));
    submitOnce(*context_, [&](CommandBuffer& commands) {
      commands.copy(stage, model_, model_.size());
      // Orders the model's copy before the passes of every later submission that read it.
      commands.transferToCompute();
    });
  } else {
    model_.write(std::as_bytes(std::span(&model, 1)));
  }
}

void ChunkBuffers::recordUpload(CommandBuffer& commands, std::uint64_t inputFloats,
                                std::uint32_t parts) const {
  const VkDeviceSize inBytes = inputFloats * kFloat;
  const VkDeviceSize jobBytes = VkDeviceSize{parts} * kPartBytes;
  const VkDeviceSize statBytes = VkDeviceSize{parts} * gpu::kChannels * sizeof(gpu::ChannelStats);
  hostIn().flush(0, inBytes);
  hostJobs().flush(0, jobBytes);
  hostStats().flush(0, statBytes);
  if (!stageIn_) return;  // the passes read the mapped device buffers the host just wrote
  commands.copy(*stageIn_, input_, inBytes);
  commands.copy(*stageJobs_, jobs_, jobBytes);
  commands.copy(*stageStats_, stats_, statBytes);
  // Orders the staging copies' writes of input, jobs and stats before the passes read them.
  commands.transferToCompute();
}

void ChunkBuffers::recordDownload(CommandBuffer& commands, std::uint64_t outputFloats) const {
  if (!stageOut_) {
    // Orders the last pass's writes of output before the host reads it after the fence wait.
    commands.computeToHost();
    return;
  }
  // Orders the last pass's writes of output before the copy to the readback buffer reads it.
  commands.computeToTransfer();
  commands.copy(output_, *stageOut_, outputFloats * kFloat);
  // Orders the copy's writes of the readback buffer before the host reads it after the wait.
  commands.transferToHost();
}

void ChunkBuffers::invalidateOutputs(std::uint64_t outputFloats) const {
  hostOut().invalidate(0, outputFloats * kFloat);
}

DescriptorSet ChunkBuffers::makeSet(const DescriptorLayout& layout) const {
  DescriptorSet set(*context_, layout);
  set.bind(gpu::kBindingInput, input_);
  set.bind(gpu::kBindingOutput, output_);
  set.bind(gpu::kBindingEnvelope, envelope_);
  set.bind(gpu::kBindingJobs, jobs_);
  set.bind(gpu::kBindingStats, stats_);
  set.bind(gpu::kBindingModel, model_);
  set.bindTexels(gpu::kBindingInputTexels, inputTexels_);
  set.bindTexels(gpu::kBindingOutputTexels, outputTexels_);
  set.bindTexels(gpu::kBindingEnvelopeTexels, envelopeTexels_);
  return set;
}

}  // namespace facemote::vk
