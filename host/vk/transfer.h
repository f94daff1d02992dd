#pragma once
// Moving data between host memory and any Buffer: mapped directly, or through a staging buffer.
#include <cstddef>
#include <span>

#include <volk.h>

#include "host/vk/buffer.h"
#include "host/vk/context.h"

namespace facemote::vk {

// Writes `data` into `dst` at `offset`: a memcpy + flush when dst is mapped (unified memory),
// else a staging buffer and a copy submitted and waited for.
void upload(const Context& context, Buffer& dst, std::span<const std::byte> data,
            VkDeviceSize offset = 0);
// Reads out.size() bytes of `src` from `offset`, mapped or through a staging buffer. The caller
// has waited for the writes (a fence wait after CommandBuffer::computeToHost or ...ToTransfer).
void download(const Context& context, const Buffer& src, std::span<std::byte> out,
              VkDeviceSize offset = 0);

template <class T>
void upload(const Context& context, Buffer& dst, std::span<const T> data, VkDeviceSize offset = 0) {
  upload(context, dst, std::as_bytes(data), offset);
}
template <class T>
void download(const Context& context, const Buffer& src, std::span<T> out,
              VkDeviceSize offset = 0) {
  download(context, src, std::as_writable_bytes(out), offset);
}

}  // namespace facemote::vk
