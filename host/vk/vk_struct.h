#pragma once
// Zero-initialised Vulkan structs with sType set, without -Wmissing-field-initializers noise.
#include <volk.h>

namespace facemote::vk {

// `auto info = vkStruct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);`: every other member zero.
template <class T>
constexpr T vkStruct(VkStructureType type) {
  T value{};
  value.sType = type;
  return value;
}

}  // namespace facemote::vk
