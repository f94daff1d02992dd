#pragma once
// Counts and keeps every validation-layer warning and error, so tests can demand zero.
#include <cstddef>
#include <mutex>
#include <string>
#include <vector>

#include <volk.h>

namespace facemote::vk {

// The sink of the VK_EXT_debug_utils messenger. Info and verbose messages are ignored.
// Thread-safe: the layer may call back from any thread that makes a Vulkan call.
class ValidationLog {
 public:
  // Warnings plus errors recorded so far.
  std::size_t count() const;
  // The recorded messages, "ERROR: ..." or "WARNING: ...", oldest first.
  std::vector<std::string> messages() const;
  // Forgets everything recorded (for tests that provoke errors on purpose).
  void clear();
  // Records one message if its severity is warning or error.
  void record(VkDebugUtilsMessageSeverityFlagBitsEXT severity, const char* message);

  // The messenger callback; user data is the ValidationLog.
  static VKAPI_ATTR VkBool32 VKAPI_CALL callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                 VkDebugUtilsMessageTypeFlagsEXT types,
                                                 const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                 void* user);
  // A create-info routing warnings and errors of every type to `log`.
  static VkDebugUtilsMessengerCreateInfoEXT messengerInfo(ValidationLog* log);

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> messages_;
};

}  // namespace facemote::vk
