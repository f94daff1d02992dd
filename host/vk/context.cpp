#include "host/vk/context.h"

#include <bit>
#include <cstdio>
#include <string>

#include "host/vk/device_features.h"
#include "host/vk/vk_check.h"
#include "host/vk/vk_struct.h"

namespace facemote::vk {

Context::Context(const ContextOptions& options, const FaultInjection& faults)
    : instance_(options.validation), faults_(faults) {
  const std::vector<DeviceInfo> devices = surveyDevices(instance_, options.requirements);
  info_ = selectDevice(devices, options.deviceIndex);
  vkGetPhysicalDeviceMemoryProperties(info_.handle, &memory_);

  const float priority = 1.0f;
  auto queueInfo = vkStruct<VkDeviceQueueCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO);
  queueInfo.queueFamilyIndex = *info_.computeFamily;
  queueInfo.queueCount = 1;
  queueInfo.pQueuePriorities = &priority;
  FeatureChain features;  // Zeroed: only the required features are enabled.
  for (const std::string& name : options.requirements.features) {
    features[name] = VK_TRUE;
  }
  auto info = vkStruct<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO);
  info.pNext = features.head();
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queueInfo;
  VK_CHECK(vkCreateDevice(info_.handle, &info, nullptr, &device_));
  vkGetDeviceQueue(device_, *info_.computeFamily, 0, &queue_);
}

Context::~Context() {
  if (device_ != VK_NULL_HANDLE) {
    // Objects borrowing the context are gone by now; drain anything still queued.
    vkDeviceWaitIdle(device_);
    vkDestroyDevice(device_, nullptr);
  }
}

std::uint32_t Context::memoryType(std::uint32_t typeBits, VkMemoryPropertyFlags required,
                                  VkMemoryPropertyFlags preferred) const {
  int bestScore = -1;
  std::uint32_t best = 0;
  for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
    const VkMemoryPropertyFlags flags = memory_.memoryTypes[i].propertyFlags;
    if ((typeBits & (1u << i)) == 0 || (flags & required) != required) {
      continue;
    }
    const int score = std::popcount(flags & preferred);
    if (score > bestScore) {
      bestScore = score;
      best = i;
    }
  }
  if (bestScore < 0) {
    char text[160];
    std::snprintf(text, sizeof text, "no memory type with property flags 0x%x among types 0x%x on ",
                  required, typeBits);
    throw DeviceError(text + info_.name);
  }
  return best;
}

VkMemoryPropertyFlags Context::memoryFlags(std::uint32_t type) const {
  return memory_.memoryTypes[type].propertyFlags;
}

void Context::waitIdle() const {
  VK_CHECK(vkDeviceWaitIdle(device_));
}

}  // namespace facemote::vk
