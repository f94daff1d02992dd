#include "host/vk/device_info.h"

#include <algorithm>
#include <iterator>
#include <string>

#include "host/vk/device_features.h"
#include "host/vk/vk_check.h"
#include "host/vk/vk_struct.h"

namespace facemote::vk {
namespace {

void readProperties(DeviceInfo& info) {
  auto props =
      vkStruct<VkPhysicalDeviceProperties2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2);
  auto v11 = vkStruct<VkPhysicalDeviceVulkan11Properties>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_PROPERTIES);
  auto v12 = vkStruct<VkPhysicalDeviceVulkan12Properties>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_PROPERTIES);
  vkGetPhysicalDeviceProperties(info.handle, &props.properties);
  info.apiVersion = props.properties.apiVersion;
  if (info.apiVersion >= VK_API_VERSION_1_2) {
    // The 1.1/1.2 property structs may only be chained for devices that support them.
    props.pNext = &v11;
    v11.pNext = &v12;
    vkGetPhysicalDeviceProperties2(info.handle, &props);
    info.subgroupSize = v11.subgroupSize;
    info.maxMemoryAllocationSize = v11.maxMemoryAllocationSize;
    info.driverName = v12.driverName;
    info.driverInfo = v12.driverInfo;
  }
  const VkPhysicalDeviceLimits& limits = props.properties.limits;
  info.name = props.properties.deviceName;
  info.type = props.properties.deviceType;
  info.vendorId = props.properties.vendorID;
  info.deviceId = props.properties.deviceID;
  info.driverVersion = props.properties.driverVersion;
  std::copy(std::begin(props.properties.pipelineCacheUUID),
            std::end(props.properties.pipelineCacheUUID), info.pipelineCacheUuid.begin());
  info.maxStorageBufferRange = limits.maxStorageBufferRange;
  info.minStorageBufferOffsetAlignment = limits.minStorageBufferOffsetAlignment;
  info.maxTexelBufferElements = limits.maxTexelBufferElements;
  info.minTexelBufferOffsetAlignment = limits.minTexelBufferOffsetAlignment;
  info.nonCoherentAtomSize = limits.nonCoherentAtomSize;
  for (int i = 0; i < 3; ++i) {
    info.maxWorkGroupCount[i] = limits.maxComputeWorkGroupCount[i];
    info.maxWorkGroupSize[i] = limits.maxComputeWorkGroupSize[i];
  }
  info.maxWorkGroupInvocations = limits.maxComputeWorkGroupInvocations;
  info.maxPushConstantsSize = limits.maxPushConstantsSize;
  info.timestampPeriod = static_cast<double>(limits.timestampPeriod);
}

// The first compute family with timestamps, else the first compute family.
void readQueues(DeviceInfo& info) {
  std::uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(info.handle, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(info.handle, &count, families.data());
  for (std::uint32_t i = 0; i < count; ++i) {
    if ((families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) == 0) {
      continue;
    }
    if (!info.computeFamily || (info.timestampValidBits == 0 && families[i].timestampValidBits)) {
      info.computeFamily = i;
      info.timestampValidBits = families[i].timestampValidBits;
    }
  }
}

void readMemory(DeviceInfo& info) {
  VkPhysicalDeviceMemoryProperties memory{};
  vkGetPhysicalDeviceMemoryProperties(info.handle, &memory);
  for (std::uint32_t i = 0; i < memory.memoryHeapCount; ++i) {
    info.heaps.push_back({memory.memoryHeaps[i].size,
                          (memory.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) != 0});
  }
  bool anyDeviceLocal = false;
  bool allMappable = true;
  for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
    const VkMemoryPropertyFlags flags = memory.memoryTypes[i].propertyFlags;
    if (flags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT) {
      anyDeviceLocal = true;
      allMappable = allMappable && (flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) != 0;
    }
  }
  info.unifiedMemory = anyDeviceLocal && allMappable;
}

std::string judge(const DeviceInfo& info, const DeviceRequirements& requirements) {
  std::string reasons;
  auto add = [&](const std::string& reason) { reasons += (reasons.empty() ? "" : "; ") + reason; };
  if (info.apiVersion < requirements.minApiVersion) {
    add("API " + versionString(info.apiVersion) + " < " +
        versionString(requirements.minApiVersion));
  }
  if (!info.computeFamily) {
    add("no compute queue family");
  }
  if (info.apiVersion >= VK_API_VERSION_1_2 && !requirements.features.empty()) {
    FeatureChain features;
    features.query(info.handle);
    for (const std::string& name : requirements.features) {
      if (!features[name]) {
        add("missing feature " + name);
      }
    }
  }
  return reasons;
}

int typeRank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return 1;
    default:
      return 0;
  }
}

}  // namespace

std::vector<DeviceInfo> surveyDevices(const Instance& instance,
                                      const DeviceRequirements& requirements) {
  std::uint32_t count = 0;
  VK_CHECK(vkEnumeratePhysicalDevices(instance.handle(), &count, nullptr));
  std::vector<VkPhysicalDevice> handles(count);
  VK_CHECK(vkEnumeratePhysicalDevices(instance.handle(), &count, handles.data()));
  std::vector<DeviceInfo> devices(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    DeviceInfo& info = devices[i];
    info.index = i;
    info.handle = handles[i];
    readProperties(info);
    readQueues(info);
    readMemory(info);
    info.rejection = judge(info, requirements);
  }
  return devices;
}

const DeviceInfo& selectDevice(const std::vector<DeviceInfo>& devices,
                               std::optional<std::uint32_t> index) {
  if (devices.empty()) {
    throw DeviceError(
        "no Vulkan physical devices found (is a driver installed? lavapipe is in "
        "mesa-vulkan-drivers)");
  }
  if (index) {
    if (*index >= devices.size()) {
      throw DeviceIndexError("--device " + std::to_string(*index) + " is out of range: there are " +
                             std::to_string(devices.size()) + " Vulkan device(s), numbered 0.." +
                             std::to_string(devices.size() - 1));
    }
    const DeviceInfo& chosen = devices[*index];
    if (!chosen.usable()) {
      throw DeviceError("Vulkan device " + std::to_string(*index) + " (" + chosen.name +
                        ") is not usable: " + chosen.rejection);
    }
    return chosen;
  }
  const DeviceInfo* best = nullptr;
  for (const DeviceInfo& d : devices) {
    if (d.usable() && (best == nullptr || typeRank(d.type) > typeRank(best->type))) {
      best = &d;
    }
  }
  if (best == nullptr) {
    std::string reasons;
    for (const DeviceInfo& d : devices) {
      reasons += "\n  [" + std::to_string(d.index) + "] " + d.name + ": " + d.rejection;
    }
    throw DeviceError("no usable Vulkan device:" + reasons);
  }
  return *best;
}

std::string_view typeName(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return "cpu";
    default:
      return "other";
  }
}

}  // namespace facemote::vk
