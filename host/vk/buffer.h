#pragma once
// A VkBuffer with its own VkDeviceMemory, persistently mapped when the memory is host-visible.
#include <cstddef>
#include <span>
#include <stdexcept>

#include <volk.h>

#include "host/vk/context.h"
#include "host/vk/handle.h"

namespace facemote::vk {

// Which memory a buffer needs (every `required` flag) and would like (most `preferred` flags).
struct MemoryRequest {
  VkMemoryPropertyFlags required = 0;
  VkMemoryPropertyFlags preferred = 0;
};
// For kernels' working data: device-local, which on unified devices is also mappable.
inline constexpr MemoryRequest kDeviceMemory{0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT};
// For the host writing data the device reads.
inline constexpr MemoryRequest kUploadMemory{
    VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT,
    VK_MEMORY_PROPERTY_HOST_COHERENT_BIT | VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT};
// For the host reading results back: cached memory makes the reads fast.
inline constexpr MemoryRequest kReadbackMemory{
    VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT,
    VK_MEMORY_PROPERTY_HOST_CACHED_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT};

// Storage + transfer usage: what kernels' buffers and staging copies need.
inline constexpr VkBufferUsageFlags kStorageUsage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                                                    VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                                    VK_BUFFER_USAGE_TRANSFER_DST_BIT;

// Move-only (a moved-from Buffer may only be destroyed or assigned); the Context must outlive it.
// Throws DeviceError when `size` exceeds the device's maxMemoryAllocationSize, VulkanError when
// the allocation fails, std::invalid_argument for size 0.
class Buffer {
 public:
  Buffer(const Context& context, VkDeviceSize size, VkBufferUsageFlags usage = kStorageUsage,
         MemoryRequest memory = kDeviceMemory);

  VkBuffer handle() const { return buffer_.get(); }
  VkDeviceSize size() const { return size_; }
  VkMemoryPropertyFlags memoryFlags() const { return flags_; }
  // Whether the buffer is mapped (its memory is host-visible).
  bool mapped() const { return mapped_ != nullptr; }
  // The mapped bytes; throws std::logic_error when the buffer is not host-visible.
  std::span<std::byte> bytes() const;
  // The mapped contents as `T`s (size() / sizeof(T) of them).
  template <class T>
  std::span<T> as() const {
    std::span<std::byte> b = bytes();
    return {reinterpret_cast<T*>(b.data()), b.size() / sizeof(T)};
  }

  // Copies `data` in at `offset` and flushes it (host-visible buffers only).
  void write(std::span<const std::byte> data, VkDeviceSize offset = 0);
  // Invalidates and copies out.size() bytes from `offset` (host-visible buffers only).
  void read(std::span<std::byte> out, VkDeviceSize offset = 0) const;
  // Makes host writes in the range visible to the device; a no-op for coherent memory.
  void flush(VkDeviceSize offset = 0, VkDeviceSize size = VK_WHOLE_SIZE) const;
  // Makes device writes in the range visible to the host; a no-op for coherent memory.
  void invalidate(VkDeviceSize offset = 0, VkDeviceSize size = VK_WHOLE_SIZE) const;

 private:
  // vkAllocateMemory into memory_; the VulkanError names the size, type and device.
  void allocate(const VkMemoryAllocateInfo& alloc);
  VkMappedMemoryRange atomRange(VkDeviceSize offset, VkDeviceSize size) const;
  void checkRange(VkDeviceSize offset, VkDeviceSize size) const;

  const Context* context_ = nullptr;
  Owned<VkDeviceMemory> memory_;  // freed after the buffer (also unmaps)
  Owned<VkBuffer> buffer_;
  VkDeviceSize size_ = 0;
  VkDeviceSize allocationSize_ = 0;
  VkMemoryPropertyFlags flags_ = 0;
  std::byte* mapped_ = nullptr;
};

}  // namespace facemote::vk
