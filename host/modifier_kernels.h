#pragma once
// The modifier's seven passes (shaders/fused.comp, modulate.comp ... clamp.comp) and their order.
#include <array>
#include <cstdint>

#include "host/vk/command.h"
#include "host/vk/context.h"
#include "host/vk/descriptor.h"
#include "host/vk/pipeline.h"
#include "host/vk/timestamp.h"
#include "host/vulkan_options.h"

namespace facemote::vk {

// Which passes a chunk needs: a pass no part uses is skipped. Fused parts run fused.comp; the
// others modulate and, as they need, analyze, free and quick.
struct PassMask {
  bool fused = false;      // some part is fused (JobDesc::fused 1)
  bool fusedWide = false;  // some part is fused wide (JobDesc::fused 2)
  bool modulate = false;   // some part is not
  bool analyze = false;    // some unfused part has Quick, or Free on a Free region
  bool free = false;       // some unfused part has flow < 0
  bool quick = false;      // some unfused part has time > 0
  bool sustain = false;    // some part has time < 0
  bool clamp = false;      // the model has ranges
};

// What a chunk asks of the passes: which run, and how many frame windows and box passes.
struct ChunkWork {
  PassMask mask;
  std::uint32_t frames = 0;        // the longest part's frames
  std::uint32_t analyzeTaps = 1;   // the most window taps one frame of analyze.comp reads
  std::uint32_t sustainSteps = 0;  // sustain.comp dispatches: groups of box passes + copy back
};

// Loop iterations one invocation may run in one dispatch: lavapipe ends an invocation silently
// after 65535 (shaders/modifier_layout.h, PassConstants); the margin covers channelFunction.
inline constexpr std::uint32_t kLoopBudget = 65535 - 511;

// Timestamp marks record() writes when profiling: one before the first pass, one after each kind.
inline constexpr std::uint32_t kPassMarks = kPassKinds + 1;

// The pipelines, built once per device. All seven share one descriptor layout: bindings 0 input,
// 1 output, 2 envelope, 3 jobs, 4 stats, 5 model as storage buffers, and 6 input, 7 output,
// 8 envelope as uniform texel buffers (shaders/modifier_common.glsl).
class ModifierKernels {
 public:
  // `channelLayout`: the data is in DataLayout::kChannel (quads are vec4s there), else
  // kInterleaved.
  // `maxWindowFrames` (0: none) caps every dispatch's frame window below what kLoopBudget
  // allows, rounded down to a quad: tests use it to cut clips into many windows.
  ModifierKernels(const Context& context, std::uint32_t workgroupSize, bool channelLayout,
                  std::uint32_t maxWindowFrames = 0);

  // The layout the chunk's descriptor set is made from.
  const DescriptorLayout& descriptorLayout() const { return pipelines_[0].descriptorLayout(); }
  // Records every needed pass over `parts` job parts, in the order fused (M, A, F, T(Quick) of
  // the fused parts), M, A, F, T(Quick) of the others, T(Sustained), C, each in frame windows
  // within kLoopBudget, with a barrier between dependent dispatches. With `marks`, resets it and
  // writes mark 0 before the passes and mark p + 1 after pass kind p (run or skipped). Throws
  // InputError when one frame alone needs more than the budget.
  void record(CommandBuffer& commands, const DescriptorSet& set, std::uint32_t parts,
              const ChunkWork& work, const TimestampPool* marks = nullptr) const;

 private:
  enum Pass { kFused, kModulate, kAnalyze, kFree, kQuick, kSustain, kClamp, kPassCount };
  static_assert(kPassCount == kPassKinds);

  // Dispatches `pass` over every window of `work.frames` frames, each within kLoopBudget and
  // starting on a quad.
  void recordWindows(CommandBuffer& commands, const DescriptorSet& set,
                     const ComputePipeline& pipeline, Pass pass, std::uint32_t parts,
                     std::uint32_t step, const ChunkWork& work) const;

  const Context* context_;
  std::uint32_t maxWindowFrames_;
  std::array<ComputePipeline, kPassCount> pipelines_;
  ComputePipeline fusedWide_;  // fused.comp at reach kFusedReachWide
};

}  // namespace facemote::vk
