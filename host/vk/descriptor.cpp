#include "host/vk/descriptor.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "host/vk/vk_check.h"
#include "host/vk/vk_struct.h"

namespace facemote::vk {

DescriptorLayout::DescriptorLayout(const Context& context, std::uint32_t storageBuffers,
                                   std::uint32_t texelBuffers)
    : layout_(context.device(), vkDestroyDescriptorSetLayout),
      count_(storageBuffers),
      texels_(texelBuffers) {
  std::vector<VkDescriptorSetLayoutBinding> bindings(storageBuffers + texelBuffers);
  for (std::uint32_t i = 0; i < bindings.size(); ++i) {
    bindings[i].binding = i;
    bindings[i].descriptorType = i < storageBuffers ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER
                                                    : VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    bindings[i].descriptorCount = 1;
    bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
  }
  auto info = vkStruct<VkDescriptorSetLayoutCreateInfo>(
      VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
  info.bindingCount = static_cast<std::uint32_t>(bindings.size());
  info.pBindings = bindings.data();
  VK_CHECK(vkCreateDescriptorSetLayout(context.device(), &info, nullptr, layout_.out()));
}

DescriptorSet::DescriptorSet(const Context& context, const DescriptorLayout& layout)
    : context_(&context),
      pool_(context.device(), vkDestroyDescriptorPool),
      count_(layout.storageBuffers()),
      texels_(layout.texelBuffers()) {
  const VkDescriptorPoolSize sizes[] = {
      {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, count_ > 0 ? count_ : 1},
      {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, texels_}};
  auto poolInfo =
      vkStruct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
  poolInfo.maxSets = 1;
  poolInfo.poolSizeCount = texels_ > 0 ? 2 : 1;
  poolInfo.pPoolSizes = sizes;
  VK_CHECK(vkCreateDescriptorPool(context.device(), &poolInfo, nullptr, pool_.out()));
  VkDescriptorSetLayout setLayout = layout.handle();
  auto info = vkStruct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
  info.descriptorPool = pool_.get();
  info.descriptorSetCount = 1;
  info.pSetLayouts = &setLayout;
  VK_CHECK(vkAllocateDescriptorSets(context.device(), &info, &set_));  // a throw frees the pool
}

void DescriptorSet::bind(std::uint32_t binding, const Buffer& buffer, VkDeviceSize offset,
                         VkDeviceSize range) {
  const DeviceInfo& info = context_->info();
  const VkDeviceSize bytes = range == VK_WHOLE_SIZE ? buffer.size() - offset : range;
  if (binding >= count_ || offset >= buffer.size() || bytes > buffer.size() - offset) {
    throw std::invalid_argument("DescriptorSet::bind: binding " + std::to_string(binding) +
                                " or range [" + std::to_string(offset) + ", +" +
                                std::to_string(bytes) + ") is outside the layout or buffer");
  }
  if (bytes > info.maxStorageBufferRange || offset % info.minStorageBufferOffsetAlignment != 0) {
    throw std::invalid_argument(
        "DescriptorSet::bind: " + std::to_string(bytes) + " bytes at offset " +
        std::to_string(offset) + " break maxStorageBufferRange " +
        std::to_string(info.maxStorageBufferRange) + " or minStorageBufferOffsetAlignment " +
        std::to_string(info.minStorageBufferOffsetAlignment) + "; bind it in chunks");
  }
  const VkDescriptorBufferInfo target{buffer.handle(), offset, bytes};
  write(binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &target, nullptr);
}

void DescriptorSet::bindTexels(std::uint32_t binding, const BufferView& view) {
  if (binding < count_ || binding >= count_ + texels_) {
    throw std::invalid_argument("DescriptorSet::bindTexels: binding " + std::to_string(binding) +
                                " is not one of the layout's texel buffers");
  }
  const VkBufferView handle = view.handle();
  write(binding, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, nullptr, &handle);
}

void DescriptorSet::write(std::uint32_t binding, VkDescriptorType type,
                          const VkDescriptorBufferInfo* buffer, const VkBufferView* view) {
  auto update = vkStruct<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
  update.dstSet = set_;
  update.dstBinding = binding;
  update.descriptorCount = 1;
  update.descriptorType = type;
  update.pBufferInfo = buffer;
  update.pTexelBufferView = view;
  vkUpdateDescriptorSets(context_->device(), 1, &update, 0, nullptr);
}

}  // namespace facemote::vk
