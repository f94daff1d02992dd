#pragma once
// Command recording and submission (Kompute's Sequence): dispatches, barriers, copies, fences.
#include <chrono>
#include <cstdint>
#include <functional>
#include <span>

#include <volk.h>

#include "host/vk/buffer.h"
#include "host/vk/context.h"
#include "host/vk/descriptor.h"
#include "host/vk/group_count.h"
#include "host/vk/handle.h"
#include "host/vk/pipeline.h"

namespace facemote::vk {

class TimestampPool;

// How long submitAndWait waits before it gives up with VK_TIMEOUT. Generous: lavapipe is slow.
inline constexpr std::chrono::nanoseconds kDefaultTimeout = std::chrono::seconds(120);

// A command pool with one primary command buffer and a fence, re-recordable after each wait.
// Submits to the Context's queue, which is not thread-safe: submit from one thread. The
// destructor waits for a submission still in flight. Movable, not assignable: an assignment would
// destroy the old pool and fence before that wait.
class CommandBuffer {
 public:
  explicit CommandBuffer(const Context& context);
  ~CommandBuffer();
  CommandBuffer(CommandBuffer&&) noexcept = default;
  CommandBuffer& operator=(CommandBuffer&&) = delete;

  VkCommandBuffer handle() const { return buffer_; }

  // Starts recording (one-time submit), discarding what was recorded before.
  void begin();
  // Finishes recording.
  void end();

  // Binds pipeline and set, pushes `push` (exactly pipeline.pushConstantBytes()) and dispatches.
  void dispatch(const ComputePipeline& pipeline, const DescriptorSet& set, Grid grid,
                std::span<const std::byte> push = {});
  template <class Push>
  void dispatch(const ComputePipeline& pipeline, const DescriptorSet& set, Grid grid,
                const Push& push) {
    dispatch(pipeline, set, grid, std::as_bytes(std::span(&push, 1)));
  }
  // Copies `size` bytes from src to dst.
  void copy(const Buffer& src, const Buffer& dst, VkDeviceSize size, VkDeviceSize srcOffset = 0,
            VkDeviceSize dstOffset = 0);

  // Orders compute writes before later compute reads and writes (dependent dispatches).
  void computeToCompute();
  // Orders compute writes before host reads after the fence wait.
  void computeToHost();
  // Orders transfer (copy) writes before compute reads and writes.
  void transferToCompute();
  // Orders compute writes before transfer (copy) reads.
  void computeToTransfer();
  // Orders transfer (copy) writes before host reads after the fence wait.
  void transferToHost();

  // Resets queries [first, first+count) of `pool`; needed before they are written again.
  void resetTimestamps(const TimestampPool& pool, std::uint32_t first, std::uint32_t count);
  // Writes timestamp `index` once all earlier commands have completed.
  void writeTimestamp(const TimestampPool& pool, std::uint32_t index);

  // Submits the recorded commands; pair with wait().
  void submit();
  // Waits for the submission; throws VulkanError with VK_TIMEOUT after `timeout`, and with
  // VK_ERROR_DEVICE_LOST if the device was lost.
  void wait(std::chrono::nanoseconds timeout = kDefaultTimeout);
  void submitAndWait(std::chrono::nanoseconds timeout = kDefaultTimeout) {
    submit();
    wait(timeout);
  }

 private:
  void memoryBarrier(VkPipelineStageFlags srcStage, VkAccessFlags srcAccess,
                     VkPipelineStageFlags dstStage, VkAccessFlags dstAccess);

  const Context* context_ = nullptr;
  Owned<VkCommandPool> pool_;                // frees the command buffer with it
  VkCommandBuffer buffer_ = VK_NULL_HANDLE;  // allocated from pool_
  Owned<VkFence> fence_;                     // destroyed before the pool
  bool inFlight_ = false;                    // submitted and not yet waited for
};

// Records with `record` into a fresh command buffer, submits it and waits.
void submitOnce(const Context& context, const std::function<void(CommandBuffer&)>& record,
                std::chrono::nanoseconds timeout = kDefaultTimeout);

}  // namespace facemote::vk
