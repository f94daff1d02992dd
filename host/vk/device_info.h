#pragma once
// The physical devices: what each offers, whether facemote can use it and why not, and selection.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <volk.h>

#include "host/vk/instance.h"

namespace facemote::vk {

// What a device must offer to be usable.
struct DeviceRequirements {
  std::uint32_t minApiVersion = VK_API_VERSION_1_2;
  // Feature names as FeatureChain knows them, e.g. "shaderInt64"; enabled on the device.
  std::vector<std::string> features;
};

// One memory heap.
struct HeapInfo {
  VkDeviceSize size = 0;
  bool deviceLocal = false;
};

// One physical device, its limits that matter to facemote, and the verdict of the requirements.
struct DeviceInfo {
  std::uint32_t index = 0;  // Position in vkEnumeratePhysicalDevices: the `--device` number.
  VkPhysicalDevice handle = VK_NULL_HANDLE;
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  std::uint32_t apiVersion = 0;
  std::string driverName;  // "llvmpipe"; empty for devices older than Vulkan 1.2.
  std::string driverInfo;  // "Mesa 22.3.6 (LLVM 15.0.6)".
  // What a pipeline cache is valid for (VkPipelineCacheHeaderVersionOne, host/vk/pipeline_cache.h).
  std::uint32_t vendorId = 0;
  std::uint32_t deviceId = 0;
  std::uint32_t driverVersion = 0;
  std::array<std::uint8_t, VK_UUID_SIZE> pipelineCacheUuid{};
  std::uint32_t subgroupSize = 0;
  VkDeviceSize maxStorageBufferRange = 0;
  VkDeviceSize maxMemoryAllocationSize = 0;  // Vulkan 1.1 (maintenance3).
  VkDeviceSize minStorageBufferOffsetAlignment = 0;
  std::uint32_t maxTexelBufferElements = 0;
  VkDeviceSize minTexelBufferOffsetAlignment = 0;
  VkDeviceSize nonCoherentAtomSize = 0;
  std::array<std::uint32_t, 3> maxWorkGroupCount{};
  std::array<std::uint32_t, 3> maxWorkGroupSize{};
  std::uint32_t maxWorkGroupInvocations = 0;
  std::uint32_t maxPushConstantsSize = 0;
  double timestampPeriod = 0.0;                // Nanoseconds per timestamp tick.
  std::optional<std::uint32_t> computeFamily;  // The queue family facemote would use.
  std::uint32_t timestampValidBits = 0;        // Of computeFamily; 0 means no timestamps.
  std::vector<HeapInfo> heaps;
  // Every device-local memory type is also host-visible (lavapipe, most integrated GPUs):
  // buffers can be mapped directly and staging copies are pure overhead.
  bool unifiedMemory = false;
  // Why the device cannot be used ("API 1.1.0 < 1.2.0; no compute queue"); empty if usable.
  std::string rejection;

  bool usable() const { return rejection.empty(); }
};

// Every physical device, judged against `requirements`.
std::vector<DeviceInfo> surveyDevices(const Instance& instance,
                                      const DeviceRequirements& requirements);

// The device to use: `index` if given (DeviceIndexError when out of range, DeviceError when
// rejected), else the best usable type (discrete > integrated > virtual > cpu > other), lowest
// index first. With none usable, the DeviceError lists every device and why it was rejected.
const DeviceInfo& selectDevice(const std::vector<DeviceInfo>& devices,
                               std::optional<std::uint32_t> index);

// "discrete", "integrated", "virtual", "cpu" or "other".
std::string_view typeName(VkPhysicalDeviceType type);

}  // namespace facemote::vk
