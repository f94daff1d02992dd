#pragma once
// The Vulkan layer's errors, and VK_CHECK: every VkResult is checked, in release builds too.
#include <stdexcept>
#include <string>

#include <volk.h>

namespace facemote::vk {

// Vulkan here cannot do what was asked, found without a failed call: no physical device or none
// usable, a missing layer or extension, a loader too old, a device limit, no suitable memory type,
// no timestamps. Catch it for "Vulkan is unavailable": VulkanError is one too.
class DeviceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A failed Vulkan call: the VkResult it returned, the call's text and where it was made.
class VulkanError : public DeviceError {
 public:
  VulkanError(VkResult result, const std::string& what) : DeviceError(what), result_(result) {}
  VkResult result() const { return result_; }

 private:
  VkResult result_;
};

// `--device N` names no device (N and how many there are). The caller's mistake, not the
// device's: the backend reports it as bad input.
class DeviceIndexError : public std::out_of_range {
 public:
  using std::out_of_range::out_of_range;
};

const char* resultName(VkResult result);
[[noreturn]] void throwVkError(VkResult result, const char* call, const char* file, int line);

}  // namespace facemote::vk

#define VK_CHECK(call)                                                           \
  do {                                                                           \
    VkResult vk_check_result_ = (call);                                          \
    if (vk_check_result_ != VK_SUCCESS) {                                        \
      ::facemote::vk::throwVkError(vk_check_result_, #call, __FILE__, __LINE__); \
    }                                                                            \
  } while (0)
