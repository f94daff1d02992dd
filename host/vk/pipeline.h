#pragma once
// A compute pipeline (Kompute's Algorithm, minus the buffers) built from embedded SPIR-V.
#include <cstdint>
#include <span>
#include <vector>

#include <volk.h>

#include "host/vk/context.h"
#include "host/vk/descriptor.h"
#include "host/vk/handle.h"

namespace facemote::vk {

// Everything a kernel's pipeline needs. The shader declares `layout(local_size_x_id = 0) in;`,
// `layout(constant_id = 1..N) const uint ...` for `constants`, storage buffers at set 0,
// bindings 0..storageBuffers-1, uniform texel buffers after them, and one push-constant block
// of pushConstantBytes.
struct KernelSpec {
  std::span<const std::uint32_t> spirv;  // A generated k<Name>Spv array.
  std::uint32_t storageBuffers = 1;
  std::uint32_t workgroupSize = 64;      // Specialization constant 0 (local_size_x).
  std::vector<std::uint32_t> constants;  // Specialization constants 1, 2, ...
  std::uint32_t pushConstantBytes = 0;   // A multiple of 4, at most 128.
  std::uint32_t texelBuffers = 0;        // Bindings storageBuffers.. as samplerBuffers.
};

// Move-only; owns the descriptor set layout, the pipeline layout and the pipeline. Throws
// std::invalid_argument when the workgroup size or push-constant size break device limits.
class ComputePipeline {
 public:
  // `cache`: a VkPipelineCache (host/vk/pipeline_cache.h) the driver may reuse work from.
  ComputePipeline(const Context& context, const KernelSpec& spec,
                  VkPipelineCache cache = VK_NULL_HANDLE);
  // The same with the context's fault injector already asked (FaultInjector::beforePipeline,
  // `fault`), for a caller that creates several pipelines at once on many threads: it asks in
  // its own order, so which one an injected fault hits does not depend on the threads.
  ComputePipeline(const Context& context, const KernelSpec& spec, VkPipelineCache cache,
                  VkResult fault);

  VkPipeline handle() const { return pipeline_.get(); }
  VkPipelineLayout layout() const { return layout_.get(); }
  // The layout descriptor sets for this pipeline are made from.
  const DescriptorLayout& descriptorLayout() const { return descriptors_; }
  std::uint32_t workgroupSize() const { return workgroupSize_; }
  std::uint32_t pushConstantBytes() const { return pushBytes_; }

 private:
  void create(const KernelSpec& spec, VkPipelineCache cache, VkResult fault);

  const Context* context_ = nullptr;
  // Destroyed in reverse: the pipeline, its layout, the descriptor set layout.
  DescriptorLayout descriptors_;
  Owned<VkPipelineLayout> layout_;
  Owned<VkPipeline> pipeline_;
  std::uint32_t workgroupSize_ = 0;
  std::uint32_t pushBytes_ = 0;
};

}  // namespace facemote::vk
