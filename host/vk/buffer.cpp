#include "host/vk/buffer.h"

#include <cstring>
#include <string>
#include <utility>

#include "host/vk/vk_check.h"
#include "host/vk/vk_struct.h"

namespace facemote::vk {

Buffer::Buffer(const Context& context, VkDeviceSize size, VkBufferUsageFlags usage,
               MemoryRequest memory)
    : context_(&context),
      memory_(context.device(), vkFreeMemory),
      buffer_(context.device(), vkDestroyBuffer),
      size_(size) {
  if (size == 0) {
    throw std::invalid_argument("Buffer: size 0");
  }
  const VkDeviceSize limit = context.info().maxMemoryAllocationSize;
  if (limit != 0 && size > limit) {
    throw DeviceError("Buffer: " + std::to_string(size) + " bytes exceed maxMemoryAllocationSize " +
                      std::to_string(limit) + " of " + context.info().name);
  }
  auto info = vkStruct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkDevice device = context.device();
  VK_CHECK(vkCreateBuffer(device, &info, nullptr, buffer_.out()));
  // From here a throw destroys the buffer and frees its memory: they are members.
  VkMemoryRequirements needs{};
  vkGetBufferMemoryRequirements(device, buffer_.get(), &needs);
  const std::uint32_t type =
      context.memoryType(needs.memoryTypeBits, memory.required, memory.preferred);
  flags_ = context.memoryFlags(type);
  allocationSize_ = needs.size;
  auto alloc = vkStruct<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
  alloc.allocationSize = needs.size;
  alloc.memoryTypeIndex = type;
  allocate(alloc);
  VK_CHECK(vkBindBufferMemory(device, buffer_.get(), memory_.get(), 0));
  if (flags_ & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
    void* pointer = nullptr;
    VK_CHECK(vkMapMemory(device, memory_.get(), 0, VK_WHOLE_SIZE, 0, &pointer));
    mapped_ = static_cast<std::byte*>(pointer);
  }
}

void Buffer::allocate(const VkMemoryAllocateInfo& alloc) {
  VkResult result = context_->faults().beforeAllocation(alloc.allocationSize);
  if (result == VK_SUCCESS) {
    result = vkAllocateMemory(context_->device(), &alloc, nullptr, memory_.out());
  }
  if (result != VK_SUCCESS) {
    throw VulkanError(result, "cannot allocate " + std::to_string(alloc.allocationSize) +
                                  " bytes of memory type " + std::to_string(alloc.memoryTypeIndex) +
                                  " for a buffer on " + context_->info().name +
                                  ": vkAllocateMemory failed with " + resultName(result));
  }
}

std::span<std::byte> Buffer::bytes() const {
  if (mapped_ == nullptr) {
    throw std::logic_error("Buffer: memory is not host-visible; use upload()/download()");
  }
  return {mapped_, static_cast<std::size_t>(size_)};
}

void Buffer::checkRange(VkDeviceSize offset, VkDeviceSize size) const {
  if (offset > size_ || size > size_ - offset) {
    throw std::out_of_range("Buffer: range [" + std::to_string(offset) + ", +" +
                            std::to_string(size) + ") exceeds size " + std::to_string(size_));
  }
}

void Buffer::write(std::span<const std::byte> data, VkDeviceSize offset) {
  checkRange(offset, data.size());
  std::memcpy(bytes().data() + offset, data.data(), data.size());
  flush(offset, data.size());
}

void Buffer::read(std::span<std::byte> out, VkDeviceSize offset) const {
  checkRange(offset, out.size());
  invalidate(offset, out.size());
  std::memcpy(out.data(), bytes().data() + offset, out.size());
}

// The range widened to nonCoherentAtomSize, as vkFlush/vkInvalidateMappedMemoryRanges require.
VkMappedMemoryRange Buffer::atomRange(VkDeviceSize offset, VkDeviceSize size) const {
  const VkDeviceSize atom = context_->info().nonCoherentAtomSize;
  auto range = vkStruct<VkMappedMemoryRange>(VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE);
  range.memory = memory_.get();
  range.offset = offset / atom * atom;
  const VkDeviceSize end = size == VK_WHOLE_SIZE ? allocationSize_ : offset + size;
  const VkDeviceSize alignedEnd = (end + atom - 1) / atom * atom;
  range.size = alignedEnd >= allocationSize_ ? VK_WHOLE_SIZE : alignedEnd - range.offset;
  return range;
}

void Buffer::flush(VkDeviceSize offset, VkDeviceSize size) const {
  bytes();  // Throws for unmapped buffers.
  if ((flags_ & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) == 0) {
    const VkMappedMemoryRange range = atomRange(offset, size);
    VK_CHECK(vkFlushMappedMemoryRanges(context_->device(), 1, &range));
  }
}

void Buffer::invalidate(VkDeviceSize offset, VkDeviceSize size) const {
  bytes();
  if ((flags_ & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) == 0) {
    const VkMappedMemoryRange range = atomRange(offset, size);
    VK_CHECK(vkInvalidateMappedMemoryRanges(context_->device(), 1, &range));
  }
}

}  // namespace facemote::vk
