#pragma once
// VK_CHECK: every VkResult is checked, in release builds too; failures throw VulkanError.
#include <stdexcept>
#include <string>

#include <volk.h>

namespace facemote::vk {

// A failed Vulkan call: the VkResult, the call's text and where it was made.
class VulkanError : public std::runtime_error {
 public:
  VulkanError(VkResult result, const std::string& what)
      : std::runtime_error(what), result_(result) {}
  VkResult result() const { return result_; }

 private:
  VkResult result_;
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
