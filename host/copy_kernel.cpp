#include "host/copy_kernel.h"

#include "host/vk/group_count.h"
#include "shaders/copy_spv.h"

namespace facemote::vk {

CopyKernel::CopyKernel(const Context& context, std::uint32_t workgroupSize,
                       std::uint32_t itemsPerInvocation)
    : context_(&context),
      itemsPerInvocation_(itemsPerInvocation),
      pipeline_(
          context,
          KernelSpec{kCopySpv, 2, workgroupSize, {itemsPerInvocation}, sizeof(shaders::CopyPush)}) {
}

DescriptorSet CopyKernel::bind(const Buffer& src, const Buffer& dst, VkDeviceSize srcByteOffset,
                               VkDeviceSize dstByteOffset, VkDeviceSize bytes) const {
  DescriptorSet set(*context_, pipeline_.descriptorLayout());
  set.bind(0, src, srcByteOffset, bytes);
  set.bind(1, dst, dstByteOffset, bytes);
  return set;
}

void CopyKernel::record(CommandBuffer& commands, const DescriptorSet& set,
                        const shaders::CopyPush& push) const {
  commands.dispatch(pipeline_, set, grid(push.count), push);
}

Grid CopyKernel::grid(std::uint32_t count) const {
  const std::uint64_t perGroup = std::uint64_t{pipeline_.workgroupSize()} * itemsPerInvocation_;
  const std::uint32_t groups = groupCount(count, static_cast<std::uint32_t>(perGroup));
  return gridFor(groups, context_->info().maxWorkGroupCount);
}

}  // namespace facemote::vk
