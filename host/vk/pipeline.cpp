#include "host/vk/pipeline.h"

#include <stdexcept>
#include <string>

#include "host/vk/vk_check.h"
#include "host/vk/vk_struct.h"

namespace facemote::vk {
namespace {

constexpr std::uint32_t kMaxPushBytes = 128;  // The minimum every device guarantees.

void checkSpec(const DeviceInfo& info, const KernelSpec& spec) {
  if (spec.workgroupSize == 0 || spec.workgroupSize > info.maxWorkGroupSize[0] ||
      spec.workgroupSize > info.maxWorkGroupInvocations) {
    throw std::invalid_argument("ComputePipeline: workgroup size " +
                                std::to_string(spec.workgroupSize) + " outside 1.." +
                                std::to_string(info.maxWorkGroupSize[0]) + " on " + info.name);
  }
  if (spec.pushConstantBytes % 4 != 0 || spec.pushConstantBytes > kMaxPushBytes) {
    throw std::invalid_argument("ComputePipeline: push constants of " +
                                std::to_string(spec.pushConstantBytes) +
                                " bytes; need a multiple of 4, at most 128");
  }
  if (spec.spirv.empty()) {
    throw std::invalid_argument("ComputePipeline: empty SPIR-V");
  }
}

}  // namespace

ComputePipeline::ComputePipeline(const Context& context, const KernelSpec& spec,
                                 VkPipelineCache cache)
    : ComputePipeline(context, spec, cache, context.faults().beforePipeline()) {}

ComputePipeline::ComputePipeline(const Context& context, const KernelSpec& spec,
                                 VkPipelineCache cache, VkResult fault)
    : context_(&context),
      descriptors_(context, spec.storageBuffers, spec.texelBuffers),
      layout_(context.device(), vkDestroyPipelineLayout),
      pipeline_(context.device(), vkDestroyPipeline),
      workgroupSize_(spec.workgroupSize),
      pushBytes_(spec.pushConstantBytes) {
  checkSpec(context.info(), spec);
  create(spec, cache, fault);  // a throw destroys what was made: the handles are members
}

void ComputePipeline::create(const KernelSpec& spec, VkPipelineCache cache, VkResult fault) {
  VkDevice device = context_->device();
  VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, spec.pushConstantBytes};
  VkDescriptorSetLayout setLayout = descriptors_.handle();
  auto layoutInfo =
      vkStruct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
  layoutInfo.setLayoutCount = 1;
  layoutInfo.pSetLayouts = &setLayout;
  layoutInfo.pushConstantRangeCount = spec.pushConstantBytes > 0 ? 1 : 0;
  layoutInfo.pPushConstantRanges = &push;
  VK_CHECK(vkCreatePipelineLayout(device, &layoutInfo, nullptr, layout_.out()));

  // Constant 0 is the workgroup size; constants 1..N follow it, one uint32 each.
  std::vector<std::uint32_t> values{spec.workgroupSize};
  values.insert(values.end(), spec.constants.begin(), spec.constants.end());
  std::vector<VkSpecializationMapEntry> entries(values.size());
  for (std::uint32_t i = 0; i < values.size(); ++i) {
    entries[i] = {i, i * 4u, 4u};
  }
  VkSpecializationInfo specialization{static_cast<std::uint32_t>(entries.size()), entries.data(),
                                      values.size() * 4, values.data()};

  // The shader module is only needed while the pipeline is created.
  auto moduleInfo = vkStruct<VkShaderModuleCreateInfo>(VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
  moduleInfo.codeSize = spec.spirv.size_bytes();
  moduleInfo.pCode = spec.spirv.data();
  Owned<VkShaderModule> module(device, vkDestroyShaderModule);
  VK_CHECK(vkCreateShaderModule(device, &moduleInfo, nullptr, module.out()));
  auto info = vkStruct<VkComputePipelineCreateInfo>(VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO);
  info.stage = vkStruct<VkPipelineShaderStageCreateInfo>(
      VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO);
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module.get();
  info.stage.pName = "main";
  info.stage.pSpecializationInfo = &specialization;
  info.layout = layout_.get();
  VkResult result = fault;
  if (result == VK_SUCCESS) {
    result = vkCreateComputePipelines(device, cache, 1, &info, nullptr, pipeline_.out());
  }
  if (result != VK_SUCCESS) {
    throwVkError(result, "vkCreateComputePipelines", __FILE__, __LINE__);
  }
}

}  // namespace facemote::vk
