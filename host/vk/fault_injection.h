#pragma once
// Test-only fault injection: a Context's allocations, submissions and pipeline creations fail on
// demand with the VkResult a driver would return, so tests can prove every error path above them
// (docs/vulkan.md, "Faults"). Off unless a test, or the CLI's FACEMOTE_INJECT_FAULT
// (parseFaultInjection, host/vulkan_options.h), asks.
#include <atomic>
#include <cstdint>

#include <volk.h>

namespace facemote::vk {

// Which calls fail. The defaults inject nothing.
struct FaultInjection {
  // Every vkAllocateMemory of at least this many bytes fails: VK_ERROR_OUT_OF_DEVICE_MEMORY.
  VkDeviceSize failAllocationsFromBytes = 0;  // 0: none
  // The n-th submission (1-based, counted at its fence wait) and every later one end in
  // VK_ERROR_DEVICE_LOST, as when the device is lost while the work runs.
  std::uint32_t loseDeviceAtSubmission = 0;  // 0: none
  // The n-th vkCreateComputePipelines (1-based) and every later one fail:
  // VK_ERROR_OUT_OF_HOST_MEMORY.
  std::uint32_t failPipelinesFrom = 0;  // 0: none

  bool operator==(const FaultInjection&) const = default;
};

// A Context's faults and the counts they are judged by. Each hook returns what the Vulkan call it
// guards must report: VK_SUCCESS means "make the real call" (or keep its result).
class FaultInjector {
 public:
  explicit FaultInjector(const FaultInjection& faults = {}) : faults_(faults) {}

  // Before vkAllocateMemory of `bytes`.
  VkResult beforeAllocation(VkDeviceSize bytes) const;
  // After a submission's fence wait returned `waited`: counts the submission. The loss is reported
  // after the real wait so that nothing is left in flight (the validation layer stays quiet).
  VkResult afterWait(VkResult waited) const;
  // Before vkCreateComputePipelines: counts the pipeline.
  VkResult beforePipeline() const;

  // Submissions waited for so far (tests aim loseDeviceAtSubmission with it).
  std::uint32_t submissions() const { return submissions_; }

 private:
  FaultInjection faults_;
  mutable std::atomic<std::uint32_t> submissions_{0};
  mutable std::atomic<std::uint32_t> pipelines_{0};
};

}  // namespace facemote::vk
