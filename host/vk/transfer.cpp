#include "host/vk/transfer.h"

#include "host/vk/command.h"

namespace facemote::vk {

void upload(const Context& context, Buffer& dst, std::span<const std::byte> data,
            VkDeviceSize offset) {
  if (data.empty()) {
    return;
  }
  if (dst.mapped()) {
    dst.write(data, offset);
    return;
  }
  Buffer staging(context, data.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, kUploadMemory);
  staging.write(data);
  submitOnce(context, [&](CommandBuffer& commands) {
    commands.copy(staging, dst, data.size(), 0, offset);
    // A barrier's second scope reaches later submissions to the same queue: this orders the
    // copy before the kernels that will read dst.
    commands.transferToCompute();
  });
}

void download(const Context& context, const Buffer& src, std::span<std::byte> out,
              VkDeviceSize offset) {
  if (out.empty()) {
    return;
  }
  if (src.mapped()) {
    src.read(out, offset);
    return;
  }
  Buffer staging(context, out.size(), VK_BUFFER_USAGE_TRANSFER_DST_BIT, kReadbackMemory);
  submitOnce(context, [&](CommandBuffer& commands) {
    commands.copy(src, staging, out.size(), offset, 0);
    commands.transferToHost();
  });
  staging.read(out);
}

}  // namespace facemote::vk
