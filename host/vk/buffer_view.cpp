#include "host/vk/buffer_view.h"

#include <stdexcept>
#include <string>

#include "host/vk/vk_check.h"
#include "host/vk/vk_struct.h"

namespace facemote::vk {

BufferView::BufferView(const Context& context, const Buffer& buffer, VkFormat format,
                       VkDeviceSize texelBytes, VkDeviceSize offset, VkDeviceSize range)
    : view_(context.device(), vkDestroyBufferView) {
  const DeviceInfo& info = context.info();
  const VkDeviceSize bytes = range == VK_WHOLE_SIZE ? buffer.size() - offset : range;
  if (offset >= buffer.size() || bytes > buffer.size() - offset || texelBytes == 0 ||
      bytes % texelBytes != 0 || bytes / texelBytes > info.maxTexelBufferElements ||
      offset % info.minTexelBufferOffsetAlignment != 0) {
    throw std::invalid_argument(
        "BufferView: " + std::to_string(bytes) + " bytes at offset " + std::to_string(offset) +
        " of a " + std::to_string(buffer.size()) + "-byte buffer are not whole " +
        std::to_string(texelBytes) + "-byte texels within maxTexelBufferElements " +
        std::to_string(info.maxTexelBufferElements) + " and minTexelBufferOffsetAlignment " +
        std::to_string(info.minTexelBufferOffsetAlignment));
  }
  auto create = vkStruct<VkBufferViewCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO);
  create.buffer = buffer.handle();
  create.format = format;
  create.offset = offset;
  create.range = bytes;
  VK_CHECK(vkCreateBufferView(context.device(), &create, nullptr, view_.out()));
}

}  // namespace facemote::vk
