#pragma once
// A VkBufferView: a buffer's bytes as texels of one format, for texel-buffer descriptors.
#include <volk.h>

#include "host/vk/buffer.h"
#include "host/vk/context.h"
#include "host/vk/handle.h"

namespace facemote::vk {

// Move-only. The buffer must have been made with a texel-buffer usage and outlive the view.
class BufferView {
 public:
  // `range` bytes of `buffer` from `offset` (VK_WHOLE_SIZE: to its end) as texels of `format`,
  // `texelBytes` each. Throws std::invalid_argument when the range is not whole texels, exceeds
  // maxTexelBufferElements or the offset breaks minTexelBufferOffsetAlignment; VulkanError when
  // the view cannot be made.
  BufferView(const Context& context, const Buffer& buffer, VkFormat format, VkDeviceSize texelBytes,
             VkDeviceSize offset = 0, VkDeviceSize range = VK_WHOLE_SIZE);

  VkBufferView handle() const { return view_.get(); }

 private:
  Owned<VkBufferView> view_;
};

}  // namespace facemote::vk
