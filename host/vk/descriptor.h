#pragma once
// Descriptor set layout of N storage buffers and M uniform texel buffers, and a descriptor set
// that points them at buffers and buffer views.
#include <cstdint>

#include <volk.h>

#include "host/vk/buffer.h"
#include "host/vk/buffer_view.h"
#include "host/vk/context.h"
#include "host/vk/handle.h"

namespace facemote::vk {

// Storage buffers at bindings 0..N-1 of set 0 and uniform texel buffers at N..N+M-1, visible to
// the compute stage. Move-only.
class DescriptorLayout {
 public:
  DescriptorLayout(const Context& context, std::uint32_t storageBuffers,
                   std::uint32_t texelBuffers = 0);

  VkDescriptorSetLayout handle() const { return layout_.get(); }
  std::uint32_t storageBuffers() const { return count_; }
  std::uint32_t texelBuffers() const { return texels_; }

 private:
  Owned<VkDescriptorSetLayout> layout_;
  std::uint32_t count_ = 0;
  std::uint32_t texels_ = 0;
};

// One descriptor set with its own pool, so it is freed with the object. Move-only; the layout
// may be destroyed before it, the Context may not.
class DescriptorSet {
 public:
  DescriptorSet(const Context& context, const DescriptorLayout& layout);

  // Points `binding` at `range` bytes of `buffer` from `offset` (VK_WHOLE_SIZE: to its end).
  // Throws std::invalid_argument when the range exceeds maxStorageBufferRange or the offset is
  // not a multiple of minStorageBufferOffsetAlignment. Not while a submission uses the set.
  void bind(std::uint32_t binding, const Buffer& buffer, VkDeviceSize offset = 0,
            VkDeviceSize range = VK_WHOLE_SIZE);
  // Points texel-buffer `binding` (N..N+M-1) at `view`, which must outlive the set's use.
  void bindTexels(std::uint32_t binding, const BufferView& view);

  VkDescriptorSet handle() const { return set_; }

 private:
  // One descriptor of `binding`: a buffer range or a texel view.
  void write(std::uint32_t binding, VkDescriptorType type, const VkDescriptorBufferInfo* buffer,
             const VkBufferView* view);

  const Context* context_ = nullptr;
  Owned<VkDescriptorPool> pool_;          // frees the set with it
  VkDescriptorSet set_ = VK_NULL_HANDLE;  // allocated from pool_
  std::uint32_t count_ = 0;
  std::uint32_t texels_ = 0;
};

}  // namespace facemote::vk
