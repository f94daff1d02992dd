#pragma once
// The Vulkan loader (through volk) and one VkInstance, with optional validation.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include <volk.h>

#include "host/vk/handle.h"
#include "host/vk/validation_log.h"

namespace facemote::vk {

// Loads the Vulkan loader once per process; throws VulkanError if there is none.
void loadVulkan();

// A VkInstance (Vulkan 1.2 or newer). With validation it enables VK_LAYER_KHRONOS_validation and
// a debug messenger that records every warning and error in validationLog(); a missing layer is
// an error (DeviceError), never a silent fallback. Movable, not assignable: the
// messengers write into the log, which must outlive them, and an assignment would free the old
// log before the old instance's last messages.
class Instance {
 public:
  explicit Instance(bool validation);
  Instance(Instance&&) noexcept = default;
  Instance& operator=(Instance&&) = delete;

  VkInstance handle() const { return instance_.get(); }
  // The API version the instance was created with: the loader's, capped at 1.3.
  std::uint32_t apiVersion() const { return apiVersion_; }
  // The validation messages; null when validation is off. Shared, so the log can be read after
  // the instance is gone (messages from vkDestroyDevice / vkDestroyInstance included).
  const std::shared_ptr<ValidationLog>& validationLog() const { return log_; }

 private:
  void createMessenger(const VkDebugUtilsMessengerCreateInfoEXT& info);

  // Destroyed after the messenger, which is declared after it.
  Owned<VkInstance, std::nullptr_t> instance_;
  Owned<VkDebugUtilsMessengerEXT, VkInstance> messenger_;
  std::uint32_t apiVersion_ = 0;
  // Heap-held so the messenger's user-data pointer survives moves of the Instance.
  std::shared_ptr<ValidationLog> log_;
};

// "1.3.230" for a VK_MAKE_API_VERSION value.
std::string versionString(std::uint32_t version);

}  // namespace facemote::vk
