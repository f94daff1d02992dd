#include "host/vk/fault_injection.h"

namespace facemote::vk {

VkResult FaultInjector::beforeAllocation(VkDeviceSize bytes) const {
  const VkDeviceSize from = faults_.failAllocationsFromBytes;
  return from != 0 && bytes >= from ? VK_ERROR_OUT_OF_DEVICE_MEMORY : VK_SUCCESS;
}

VkResult FaultInjector::afterWait(VkResult waited) const {
  const std::uint32_t n = ++submissions_;
  const std::uint32_t at = faults_.loseDeviceAtSubmission;
  return waited == VK_SUCCESS && at != 0 && n >= at ? VK_ERROR_DEVICE_LOST : waited;
}

VkResult FaultInjector::beforePipeline() const {
  const std::uint32_t n = ++pipelines_;
  const std::uint32_t from = faults_.failPipelinesFrom;
  return from != 0 && n >= from ? VK_ERROR_OUT_OF_HOST_MEMORY : VK_SUCCESS;
}

}  // namespace facemote::vk
