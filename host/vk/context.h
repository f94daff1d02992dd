#pragma once
// The context (Kompute's Manager): instance, the selected device, its compute queue and limits.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <volk.h>

#include "host/vk/device_info.h"
#include "host/vk/fault_injection.h"
#include "host/vk/instance.h"
#include "host/vk/validation_log.h"

namespace facemote::vk {

// How to make a Context.
struct ContextOptions {
  bool validation = false;                   // VK_LAYER_KHRONOS_validation + message counter.
  std::optional<std::uint32_t> deviceIndex;  // `--device N`; automatic when empty.
  DeviceRequirements requirements;
};

// Owns the instance, the logical device and its compute queue. Every other Vulkan object borrows
// a Context, which must outlive them; it is neither copyable nor movable, so they may keep a
// reference to it.
class Context {
 public:
  // `faults`: test-only failures of its Vulkan calls (host/fault_injection.h); none by default.
  explicit Context(const ContextOptions& options = {}, const FaultInjection& faults = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_.handle(); }
  VkPhysicalDevice physicalDevice() const { return info_.handle; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  std::uint32_t queueFamily() const { return *info_.computeFamily; }
  // The selected device's properties and limits.
  const DeviceInfo& info() const { return info_; }
  // The validation messages recorded so far; null when validation is off. Keep a copy to read
  // the messages recorded while the context is destroyed.
  std::shared_ptr<ValidationLog> validationLog() const { return instance_.validationLog(); }

  // The memory type among `typeBits` that has every `required` flag and the most `preferred`
  // ones (lowest index on ties); throws DeviceError if none has the required flags.
  std::uint32_t memoryType(std::uint32_t typeBits, VkMemoryPropertyFlags required,
                           VkMemoryPropertyFlags preferred) const;
  // The property flags of memory type `type`.
  VkMemoryPropertyFlags memoryFlags(std::uint32_t type) const;
  // vkDeviceWaitIdle, checked.
  void waitIdle() const;
  // Consulted by Buffer, CommandBuffer and ComputePipeline around the calls that can fail.
  const FaultInjector& faults() const { return faults_; }

 private:
  Instance instance_;
  DeviceInfo info_;
  VkPhysicalDeviceMemoryProperties memory_{};
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  FaultInjector faults_;
};

}  // namespace facemote::vk
