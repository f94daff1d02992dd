#include "host/vk/device_features.h"

#include <stdexcept>

namespace facemote::vk {
namespace {

struct Entry {
  const char* name;
  VkBool32& (*get)(VkPhysicalDeviceFeatures2&, VkPhysicalDeviceVulkan11Features&,
                   VkPhysicalDeviceVulkan12Features&);
};

#define FACEMOTE_CORE(f)                                                \
  {                                                                     \
#f, [](auto& c, auto&, auto&) -> VkBool32& { return c.features.f; } \
  }
#define FACEMOTE_V11(f)                                            \
  {                                                                \
#f, [](auto&, auto& v11, auto&) -> VkBool32& { return v11.f; } \
  }
#define FACEMOTE_V12(f)                                            \
  {                                                                \
#f, [](auto&, auto&, auto& v12) -> VkBool32& { return v12.f; } \
  }

// The features compute kernels plausibly need; extend the table when a kernel needs another.
const Entry kEntries[] = {
    FACEMOTE_CORE(shaderInt64),
    FACEMOTE_CORE(shaderInt16),
    FACEMOTE_CORE(shaderFloat64),
    FACEMOTE_CORE(sparseBinding),
    FACEMOTE_CORE(robustBufferAccess),
    FACEMOTE_V11(storageBuffer16BitAccess),
    FACEMOTE_V12(storageBuffer8BitAccess),
    FACEMOTE_V12(shaderFloat16),
    FACEMOTE_V12(shaderInt8),
    FACEMOTE_V12(bufferDeviceAddress),
    FACEMOTE_V12(vulkanMemoryModel),
    FACEMOTE_V12(hostQueryReset),
    FACEMOTE_V12(timelineSemaphore),
    FACEMOTE_V12(scalarBlockLayout),
};

#undef FACEMOTE_CORE
#undef FACEMOTE_V11
#undef FACEMOTE_V12

}  // namespace

FeatureChain::FeatureChain() {
  core_.pNext = &v11_;
  v11_.pNext = &v12_;
}

void FeatureChain::query(VkPhysicalDevice device) {
  vkGetPhysicalDeviceFeatures2(device, &core_);
}

VkBool32& FeatureChain::operator[](std::string_view name) {
  for (const Entry& e : kEntries) {
    if (name == e.name) {
      return e.get(core_, v11_, v12_);
    }
  }
  throw std::invalid_argument("unknown Vulkan feature '" + std::string(name) + "'");
}

std::vector<std::string> FeatureChain::knownNames() {
  std::vector<std::string> names;
  for (const Entry& e : kEntries) {
    names.emplace_back(e.name);
  }
  return names;
}

}  // namespace facemote::vk
