#pragma once
// Descriptor set layout of N storage buffers, and a descriptor set that points them at buffers.
#include <cstdint>

#include <volk.h>

#include "buffer.h"
#include "context.h"

namespace facemote::vk {

// Storage buffers at bindings 0..count-1 of set 0, visible to the compute stage. Move-only.
class DescriptorLayout {
 public:
  DescriptorLayout(const Context& context, std::uint32_t storageBuffers);
  ~DescriptorLayout();
  DescriptorLayout(DescriptorLayout&& other) noexcept;
  DescriptorLayout& operator=(DescriptorLayout&& other) noexcept;
  DescriptorLayout(const DescriptorLayout&) = delete;
  DescriptorLayout& operator=(const DescriptorLayout&) = delete;

  VkDescriptorSetLayout handle() const { return layout_; }
  std::uint32_t storageBuffers() const { return count_; }

 private:
  void destroy() noexcept;

  const Context* context_ = nullptr;
  VkDescriptorSetLayout layout_ = VK_NULL_HANDLE;
  std::uint32_t count_ = 0;
};

// One descriptor set with its own pool, so it is freed with the object. Move-only; the layout
// may be destroyed before it, the Context may not.
class DescriptorSet {
 public:
  DescriptorSet(const Context& context, const DescriptorLayout& layout);
  ~DescriptorSet();
  DescriptorSet(DescriptorSet&& other) noexcept;
  DescriptorSet& operator=(DescriptorSet&& other) noexcept;
  DescriptorSet(const DescriptorSet&) = delete;
  DescriptorSet& operator=(const DescriptorSet&) = delete;

  // Points `binding` at `range` bytes of `buffer` from `offset` (VK_WHOLE_SIZE: to its end).
  // Throws std::invalid_argument when the range exceeds maxStorageBufferRange or the offset is
  // not a multiple of minStorageBufferOffsetAlignment. Not while a submission uses the set.
  void bind(std::uint32_t binding, const Buffer& buffer, VkDeviceSize offset = 0,
            VkDeviceSize range = VK_WHOLE_SIZE);

  VkDescriptorSet handle() const { return set_; }

 private:
  void destroy() noexcept;

  const Context* context_ = nullptr;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  std::uint32_t count_ = 0;
};

}  // namespace facemote::vk
