#pragma once
// The streaming-copy kernel (shaders/copy.comp): the bandwidth ceiling later kernels compare to.
#include <cstdint>

#include "host/vk/buffer.h"
#include "host/vk/command.h"
#include "host/vk/context.h"
#include "host/vk/descriptor.h"
#include "host/vk/pipeline.h"
#include "shaders/copy.h"

namespace facemote::vk {

// Copies 16-byte items (shaders::CopyPush counts and offsets) between two storage buffers.
class CopyKernel {
 public:
  // `itemsPerInvocation` is specialization constant 1: items each invocation copies, unrolled.
  explicit CopyKernel(const Context& context, std::uint32_t workgroupSize = 64,
                      std::uint32_t itemsPerInvocation = 1);

  // A descriptor set reading `bytes` of src from srcByteOffset and writing dst from
  // dstByteOffset (VK_WHOLE_SIZE: to the end). Offsets and ranges obey DescriptorSet::bind.
  DescriptorSet bind(const Buffer& src, const Buffer& dst, VkDeviceSize srcByteOffset = 0,
                     VkDeviceSize dstByteOffset = 0, VkDeviceSize bytes = VK_WHOLE_SIZE) const;
  // Records the dispatch for `push.count` items; the set must live until the submission ends.
  void record(CommandBuffer& commands, const DescriptorSet& set,
              const shaders::CopyPush& push) const;
  // The grid that covers `count` items.
  Grid grid(std::uint32_t count) const;

  const ComputePipeline& pipeline() const { return pipeline_; }

 private:
  const Context* context_;
  std::uint32_t itemsPerInvocation_;
  ComputePipeline pipeline_;
};

}  // namespace facemote::vk
