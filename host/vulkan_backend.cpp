#include "vulkan_backend.h"

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "chunk_buffers.h"
#include "modifier_model.h"
#include "vk_check.h"

namespace facemote::vk {
namespace {

DataLayout resolveLayout(DataLayout asked, const DeviceInfo& info) {
  if (asked != DataLayout::kAuto) return asked;
  return info.type == VK_PHYSICAL_DEVICE_TYPE_CPU ? DataLayout::kChannel : DataLayout::kInterleaved;
}

bool outOfMemory(const VulkanError& e) {
  return e.result() == VK_ERROR_OUT_OF_DEVICE_MEMORY || e.result() == VK_ERROR_OUT_OF_HOST_MEMORY;
}

ChunkCapacity capacityOf(const BatchPlan& plan) {
  return {std::max<std::uint64_t>(plan.maxInputFloats, 1),
          std::max<std::uint64_t>(plan.maxOutputFloats, 1), std::max(plan.maxParts, 1u)};
}

}  // namespace

// One run(): the plan, the buffers it runs in and the outputs of jobs split across chunks.
class VulkanBackend::Run {
 public:
  Run(const VulkanBackend& backend, std::span<const Clip> clips, std::span<const Job> jobs,
      const Model& model)
      : backend_(backend), clips_(clips), jobs_(jobs), model_(model) {}

  // Plans the jobs that are not neutral and allocates the buffers; on a failed allocation plans
  // again with chunks half the size, down to the smallest chunk the longest clip allows.
  void prepare(std::span<const PlanJob> todo) {
    std::vector<std::uint64_t> frames;
    std::uint64_t longest = 0;
    for (const Clip& c : clips_) {
      frames.push_back(static_cast<std::uint64_t>(c.frames));
      longest = std::max(longest, frames.back());
    }
    const gpu::ModelTables tables = packModel(model_);
    PlanLimits limits = backend_.limits();
    for (;;) {
      plan_ = planBatch(frames, todo, limits);
      try {
        buffers_.emplace(*backend_.context_, capacityOf(plan_), tables,
                         backend_.options_.forceStaging);
        return;
      } catch (const VulkanError& e) {
        if (!outOfMemory(e) || limits.bindingBytes / 2 < longest * sizeof(float)) {
          throw VulkanError(e.result(), std::string("cannot allocate the modifier's buffers, ") +
                                            "even for chunks of " +
                                            std::to_string(limits.bindingBytes) +
                                            " bytes: " + e.what());
        }
        limits.bindingBytes /= 2;
        limits.maxParts = std::max(1u, limits.maxParts / 2);
      }
    }
  }

  // Runs every chunk in order and hands each job's output to `sink` once it is complete.
  void execute(const JobSink& sink) {
    const DescriptorSet set = buffers_->makeSet(backend_.kernels_.descriptorLayout());
    CommandBuffer commands(*backend_.context_);
    for (const Chunk& chunk : plan_.chunks) {
      submit(commands, set, chunk);
      deliver(chunk, sink);
    }
  }

 private:
  void submit(CommandBuffer& commands, const DescriptorSet& set, const Chunk& chunk) {
    const DataLayout layout = backend_.layout_;
    writeInputs(chunk, clips_, layout, buffers_->inputs());
    writeJobs(chunk, clips_, jobs_, model_, layout, buffers_->jobs());
    const auto parts = static_cast<std::uint32_t>(chunk.parts.size());
    commands.begin();
    buffers_->recordUpload(commands, chunk.inputFloats, parts);
    backend_.kernels_.record(commands, set, parts, chunkWork(chunk, clips_, jobs_, model_));
    buffers_->recordDownload(commands, chunk.outputFloats);
    commands.end();
    commands.submitAndWait();
    buffers_->invalidateOutputs(chunk.outputFloats);
  }

  void deliver(const Chunk& chunk, const JobSink& sink) {
    for (const JobPart& part : chunk.parts) {
      auto it = pending_.find(part.job);
      if (it == pending_.end()) it = pending_.emplace(part.job, clips_[jobs_[part.job].clip]).first;
      readPart(part, backend_.layout_, buffers_->outputs(), it->second);
      if (part.lastOfJob) {
        sink(part.job, it->second);
        pending_.erase(it);
      }
    }
  }

  const VulkanBackend& backend_;
  std::span<const Clip> clips_;
  std::span<const Job> jobs_;
  const Model& model_;
  BatchPlan plan_;
  std::optional<ChunkBuffers> buffers_;
  std::map<std::size_t, Clip> pending_;  // outputs of jobs whose parts are not all done
};

VulkanBackend::VulkanBackend(const VulkanOptions& options)
    : owned_(std::make_unique<Context>(options.context)),
      context_(owned_.get()),
      options_(options),
      layout_(resolveLayout(options.layout, context_->info())),
      kernels_(*context_, options.workgroupSize) {}

VulkanBackend::VulkanBackend(const Context& context, const VulkanOptions& options)
    : context_(&context),
      options_(options),
      layout_(resolveLayout(options.layout, context.info())),
      kernels_(context, options.workgroupSize) {}

VulkanBackend::~VulkanBackend() = default;

PlanLimits VulkanBackend::limits() const {
  const DeviceInfo& info = context_->info();
  std::uint64_t binding =
      std::min<std::uint64_t>(options_.maxChunkBytes, info.maxStorageBufferRange);
  if (info.maxMemoryAllocationSize != 0) {
    binding = std::min<std::uint64_t>(binding, info.maxMemoryAllocationSize);
  }
  const std::uint64_t perPart = gpu::kChannels * sizeof(gpu::ChannelStats);  // the stats binding
  const std::uint64_t parts = std::max<std::uint64_t>(1, binding / perPart);
  return {binding,
          static_cast<std::uint32_t>(std::min<std::uint64_t>(options_.maxPartsPerChunk, parts))};
}

void VulkanBackend::run(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
                        const JobSink& sink) {
  validateJobs(clips, jobs, model);
  std::vector<PlanJob> todo;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (!jobs[j].effort.neutral()) todo.push_back({j, jobs[j].clip});
  }
  Run run(*this, clips, jobs, model);
  if (!todo.empty()) run.prepare(todo);
  // Neutral is the identity, bit for bit (docs/algorithm.md): no device work.
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (jobs[j].effort.neutral()) sink(j, clips[jobs[j].clip]);
  }
  if (!todo.empty()) run.execute(sink);
}

}  // namespace facemote::vk
