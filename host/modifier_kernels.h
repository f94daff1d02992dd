#pragma once
// The modifier's seven passes (shaders/fused.comp, modulate.comp ... clamp.comp) and their order.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "host/job_route.h"
#include "host/vk/command.h"
#include "host/vk/context.h"
#include "host/vk/descriptor.h"
#include "host/vk/pipeline.h"
#include "host/vk/pipeline_cache.h"
#include "host/vk/timestamp.h"
#include "host/vulkan_options.h"
#include "shaders/modifier_layout.h"

namespace facemote::vk {

// Loop iterations one invocation may run in one dispatch: lavapipe ends an invocation silently
// after 65535 (shaders/modifier_layout.h, PassConstants); the margin covers channelFunction.
inline constexpr std::uint32_t kLoopBudget = 65535 - 511;

// Timestamp marks record() writes when profiling: one before the first pass, one after each kind.
inline constexpr std::uint32_t kPassMarks = kPassKinds + 1;

// The passes' pipelines, those a run needs created before its first chunk (prepare) or on first
// use, then kept (a small run needs one to three: docs/vulkan.md, "Lazy pipelines"); fused.comp's
// one per envelope r0 a run meets, sustain.comp's one per cascade size. All share
// one descriptor layout, the kBinding* of shaders/modifier_layout.h.
class ModifierKernels {
 public:
  // `channelLayout`: the data is in DataLayout::kChannel (quads are vec4s there), else
  // kInterleaved.
  // `maxWindowFrames` (0: none) caps every dispatch's frame window below what kLoopBudget
  // allows, rounded down to a quad: tests use it to cut clips into many windows.
  // `cache`: where the pipeline cache is kept (host/vk/pipeline_cache.h; none by default); its
  // note also hears of each pipeline created and how long it took.
  ModifierKernels(const Context& context, std::uint32_t workgroupSize, bool channelLayout,
                  std::uint32_t maxWindowFrames = 0, PipelineCacheOptions cache = {});

  // The layout the chunk's descriptor set is made from.
  const DescriptorLayout& descriptorLayout() const { return descriptors_; }
  // Records the passes the parts' routes name over `parts` job parts, in the order fused (M, A,
  // F, T(Quick) of the fused parts), M, A, F, T(Quick) of the others, T(Sustained), C (when
  // work.clamp), each in frame windows
  // within kLoopBudget, with a barrier between dependent dispatches; creates the pipelines of
  // those passes not made yet (a failure throws VulkanError naming the pass). With `marks`,
  // resets its kPassMarks marks from `firstMark` and writes the first before the passes and
  // firstMark + p + 1 after pass kind p (run or skipped). Throws InputError when one frame alone
  // needs more than the budget.
  void record(CommandBuffer& commands, const DescriptorSet& set, std::uint32_t parts,
              const ChunkWork& work, const TimestampPool* marks = nullptr,
              std::uint32_t firstMark = 0);
  // Creates the pipelines `needs` names (every part of a run: addPipelineNeeds) that are not
  // made yet, on as many threads as there are cores: a driver that compiles a pipeline on the
  // calling thread (lavapipe) takes ~13-36 ms for each, one at a time. Throws VulkanError naming
  // the first pass, in the order record() uses them, whose pipeline failed; the others are kept.
  void prepare(const PipelineNeeds& needs, bool clamp);
  // Pipelines created so far (tests count them).
  std::uint32_t pipelinesCreated() const { return created_; }
  // The pipeline cache they were created through.
  const PipelineCache& pipelineCache() const { return cache_; }

 private:
  enum Pass { kFused, kModulate, kAnalyze, kFree, kQuick, kSustain, kClamp, kPassCount };
  static_assert(kPassCount == kPassKinds);

  // A pass and its specialization constant 2: fused.comp's r0, sustain.comp's stages; 0 for the
  // others.
  struct Variant {
    Pass pass;
    std::uint32_t variant;
  };
  // The pipeline of `pass` in `variant`, created now if it is the first use.
  const ComputePipeline& pipeline(Pass pass, std::uint32_t variant = 0);
  // Creates v's pipeline with the fault injector's answer `fault`; `ms`: how long it took.
  // Thread-safe.
  ComputePipeline make(Variant v, VkResult fault, double& ms) const;
  // Keeps a created pipeline, counts it and tells the note.
  const ComputePipeline& keep(Variant v, ComputePipeline made, double ms);
  // Creates `wanted` on several threads, then keeps each that was made.
  void createTogether(std::span<const Variant> wanted);
  // The lowest variant of `pass` made so far, else `fallback`.
  std::uint32_t madeVariant(Pass pass, std::uint32_t fallback) const;
  // Dispatches sustain.comp's step `step`: once per cascade size its parts need in that group,
  // each over its range of the sustain order (sustainDispatches).
  void recordSustain(CommandBuffer& commands, const DescriptorSet& set, const ChunkWork& work,
                     std::uint32_t step);
  // Dispatches fused.comp once for each r0 of `work.fusedRadii` over that r0's parts, the first
  // also serving the parts without an envelope (with no r0, the lowest made serves those alone).
  void recordFused(CommandBuffer& commands, const DescriptorSet& set, const ChunkWork& work);
  // Dispatches `pass` for `parts` over every window of `work.frames` frames, each within
  // kLoopBudget and starting on a quad.
  void recordWindows(CommandBuffer& commands, const DescriptorSet& set,
                     const ComputePipeline& pipeline, Pass pass, PartRange parts,
                     std::uint32_t step, const ChunkWork& work) const;

  const Context* context_;
  std::uint32_t workgroupSize_;
  bool channelLayout_;
  std::uint32_t maxWindowFrames_;
  DescriptorLayout descriptors_;  // identical to each pipeline's own, so compatible with all
  std::function<void(const std::string&)> note_;  // hears of each pipeline created
  PipelineCache cache_;  // declared before the pipelines: outlives their creation
  // By pass and variant (the r0 of fused.comp reaches kFusedReachWide - 1, the most).
  std::array<std::array<std::optional<ComputePipeline>, gpu::kFusedReachWide>, kPassCount>
      pipelines_;
  std::uint32_t created_ = 0;
};

}  // namespace facemote::vk
