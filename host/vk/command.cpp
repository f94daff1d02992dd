#include "host/vk/command.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "host/vk/timestamp.h"
#include "host/vk/vk_check.h"
#include "host/vk/vk_struct.h"

namespace facemote::vk {

CommandBuffer::CommandBuffer(const Context& context)
    : context_(&context),
      pool_(context.device(), vkDestroyCommandPool),
      fence_(context.device(), vkDestroyFence) {
  VkDevice device = context.device();
  auto poolInfo = vkStruct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
  poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  poolInfo.queueFamilyIndex = context.queueFamily();
  VK_CHECK(vkCreateCommandPool(device, &poolInfo, nullptr, pool_.out()));
  auto info = vkStruct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
  info.commandPool = pool_.get();
  info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  info.commandBufferCount = 1;
  VK_CHECK(vkAllocateCommandBuffers(device, &info, &buffer_));
  auto fenceInfo = vkStruct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
  VK_CHECK(vkCreateFence(device, &fenceInfo, nullptr, fence_.out()));
}

CommandBuffer::~CommandBuffer() {
  if (inFlight_ && fence_.get() != VK_NULL_HANDLE) {
    // Destroying a pending command buffer is invalid: wait (a lost device returns at once).
    const VkFence fence = fence_.get();
    vkWaitForFences(context_->device(), 1, &fence, VK_TRUE, UINT64_MAX);
  }
}

void CommandBuffer::begin() {
  if (inFlight_) {
    throw std::logic_error("CommandBuffer::begin while the last submission is in flight");
  }
  VK_CHECK(vkResetCommandBuffer(buffer_, 0));
  auto info = vkStruct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
  info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(buffer_, &info));
}

void CommandBuffer::end() {
  VK_CHECK(vkEndCommandBuffer(buffer_));
}

void CommandBuffer::dispatch(const ComputePipeline& pipeline, const DescriptorSet& set, Grid grid,
                             std::span<const std::byte> push) {
  if (push.size() != pipeline.pushConstantBytes()) {
    throw std::invalid_argument("CommandBuffer::dispatch: " + std::to_string(push.size()) +
                                " push-constant bytes for a pipeline that declares " +
                                std::to_string(pipeline.pushConstantBytes()));
  }
  vkCmdBindPipeline(buffer_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.handle());
  VkDescriptorSet handle = set.handle();
  vkCmdBindDescriptorSets(buffer_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout(), 0, 1, &handle,
                          0, nullptr);
  if (!push.empty()) {
    vkCmdPushConstants(buffer_, pipeline.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0,
                       static_cast<std::uint32_t>(push.size()), push.data());
  }
  if (grid.groups() > 0) {
    vkCmdDispatch(buffer_, grid.x, grid.y, grid.z);
  }
}

void CommandBuffer::copy(const Buffer& src, const Buffer& dst, VkDeviceSize size,
                         VkDeviceSize srcOffset, VkDeviceSize dstOffset) {
  VkBufferCopy region{srcOffset, dstOffset, size};
  vkCmdCopyBuffer(buffer_, src.handle(), dst.handle(), 1, &region);
}

void CommandBuffer::memoryBarrier(VkPipelineStageFlags srcStage, VkAccessFlags srcAccess,
                                  VkPipelineStageFlags dstStage, VkAccessFlags dstAccess) {
  auto barrier = vkStruct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
  barrier.srcAccessMask = srcAccess;
  barrier.dstAccessMask = dstAccess;
  vkCmdPipelineBarrier(buffer_, srcStage, dstStage, 0, 1, &barrier, 0, nullptr, 0, nullptr);
}

void CommandBuffer::computeToCompute() {
  // Shader writes of earlier dispatches -> shader reads and writes of later dispatches (RAW, and
  // WAW/WAR through the execution dependency).
  memoryBarrier(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
}

void CommandBuffer::computeToHost() {
  // Shader writes -> host reads of mapped memory once the fence has signalled.
  memoryBarrier(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
}

void CommandBuffer::transferToCompute() {
  // Copy writes (staging uploads) -> shader reads and writes of later dispatches.
  memoryBarrier(VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
}

void CommandBuffer::computeToTransfer() {
  // Shader writes -> copy reads (results copied to a staging buffer).
  memoryBarrier(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
}

void CommandBuffer::transferToHost() {
  // Copy writes (staging downloads) -> host reads of mapped memory once the fence has signalled.
  memoryBarrier(VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
}

void CommandBuffer::resetTimestamps(const TimestampPool& pool, std::uint32_t first,
                                    std::uint32_t count) {
  vkCmdResetQueryPool(buffer_, pool.handle(), first, count);
}

void CommandBuffer::writeTimestamp(const TimestampPool& pool, std::uint32_t index) {
  // BOTTOM_OF_PIPE: the timestamp is taken once every earlier command has completed.
  vkCmdWriteTimestamp(buffer_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool.handle(), index);
}

void CommandBuffer::submit() {
  const VkFence fence = fence_.get();
  VK_CHECK(vkResetFences(context_->device(), 1, &fence));
  auto info = vkStruct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
  info.commandBufferCount = 1;
  info.pCommandBuffers = &buffer_;
  // Host writes made before this call (mapped, flushed) are visible to the commands: a queue
  // submission is an implicit host -> device memory dependency.
  VK_CHECK(vkQueueSubmit(context_->queue(), 1, &info, fence));
  inFlight_ = true;
}

void CommandBuffer::wait(std::chrono::nanoseconds timeout) {
  if (!inFlight_) {
    throw std::logic_error("CommandBuffer::wait without a submission");
  }
  const VkFence fence = fence_.get();
  VkResult result = vkWaitForFences(context_->device(), 1, &fence, VK_TRUE,
                                    static_cast<std::uint64_t>(timeout.count()));
  result = context_->faults().afterWait(result);  // tests may turn success into a lost device
  if (result == VK_TIMEOUT) {
    throw VulkanError(VK_TIMEOUT, "CommandBuffer::wait: the submission did not finish within " +
                                      std::to_string(timeout.count() / 1000000) + " ms");
  }
  if (result == VK_ERROR_DEVICE_LOST) {
    inFlight_ = false;  // Nothing will complete on a lost device.
    throw VulkanError(result, "the Vulkan device " + context_->info().name +
                                  " was lost (VK_ERROR_DEVICE_LOST) while running a submission; "
                                  "its results are gone");
  }
  if (result != VK_SUCCESS) throwVkError(result, "vkWaitForFences", __FILE__, __LINE__);
  inFlight_ = false;
}

void submitOnce(const Context& context, const std::function<void(CommandBuffer&)>& record,
                std::chrono::nanoseconds timeout) {
  CommandBuffer commands(context);
  commands.begin();
  record(commands);
  commands.end();
  commands.submitAndWait(timeout);
}

}  // namespace facemote::vk
