#pragma once
// Device features by name: what a kernel requires, checked at selection and enabled at creation.
#include <string>
#include <string_view>
#include <vector>

#include <volk.h>

#include "host/vk/vk_struct.h"

namespace facemote::vk {

// VkPhysicalDeviceFeatures2 with the Vulkan 1.1 and 1.2 feature structs chained behind it.
// Not copyable: the pNext chain points into the object itself.
class FeatureChain {
 public:
  FeatureChain();
  FeatureChain(const FeatureChain&) = delete;
  FeatureChain& operator=(const FeatureChain&) = delete;

  // Fills the chain with what `device` supports (device API 1.2 or newer).
  void query(VkPhysicalDevice device);
  // The head of the chain, for vkGetPhysicalDeviceFeatures2 or VkDeviceCreateInfo::pNext.
  VkPhysicalDeviceFeatures2* head() { return &core_; }
  // The named feature's flag, e.g. "shaderInt64", "storageBuffer8BitAccess"; throws
  // std::invalid_argument for a name facemote does not know.
  VkBool32& operator[](std::string_view name);

  // Every feature name operator[] accepts.
  static std::vector<std::string> knownNames();

 private:
  VkPhysicalDeviceFeatures2 core_ =
      vkStruct<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2);
  VkPhysicalDeviceVulkan11Features v11_ = vkStruct<VkPhysicalDeviceVulkan11Features>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES);
  VkPhysicalDeviceVulkan12Features v12_ = vkStruct<VkPhysicalDeviceVulkan12Features>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES);
};

}  // namespace facemote::vk
