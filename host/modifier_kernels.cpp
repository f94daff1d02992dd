#include "modifier_kernels.h"

#include <algorithm>
#include <string>

#include "analyze_spv.h"
#include "clamp_spv.h"
#include "error.h"
#include "free_spv.h"
#include "fused_spv.h"
#include "group_count.h"
#include "modifier_layout.h"
#include "modulate_spv.h"
#include "quick_spv.h"
#include "sustain_spv.h"

namespace facemote::vk {
namespace {

constexpr std::uint32_t kBindings = 6;

ComputePipeline makePass(const Context& context, std::span<const std::uint32_t> spirv,
                         std::uint32_t workgroupSize) {
  return ComputePipeline(
      context, KernelSpec{spirv, kBindings, workgroupSize, {}, sizeof(gpu::PassConstants)});
}

}  // namespace

const char* passName(int pass) {
  static constexpr const char* kNames[kPassKinds] = {"fused", "modulate", "analyze", "free",
                                                     "quick", "sustain",  "clamp"};
  return pass >= 0 && pass < kPassKinds ? kNames[pass] : "?";
}

ModifierKernels::ModifierKernels(const Context& context, std::uint32_t workgroupSize)
    : context_(&context), pipelines_{makePass(context, kFusedSpv, workgroupSize),
                                     makePass(context, kModulateSpv, workgroupSize),
                                     makePass(context, kAnalyzeSpv, workgroupSize),
                                     makePass(context, kFreeSpv, workgroupSize),
                                     makePass(context, kQuickSpv, workgroupSize),
                                     makePass(context, kSustainSpv, workgroupSize),
                                     makePass(context, kClampSpv, workgroupSize)} {}

void ModifierKernels::recordWindows(CommandBuffer& commands, const DescriptorSet& set, Pass pass,
                                    std::uint32_t parts, std::uint32_t step, std::uint32_t cost,
                                    std::uint32_t extra, const ChunkWork& work) const {
  if (std::uint64_t{cost} * (extra + 1) > kLoopBudget) {
    throw InputError("the time threshold spans " + std::to_string(cost) +
                     " frames, more than one shader invocation may loop over (" +
                     std::to_string(kLoopBudget) + ")");
  }
  const std::uint32_t window = kLoopBudget / cost - extra;
  const std::uint32_t local = pipelines_[pass].workgroupSize();
  const Grid grid = gridFor(groupCount(std::uint64_t{parts} * gpu::kChannels, local),
                            context_->info().maxWorkGroupCount);
  for (std::uint32_t begin = 0; begin < work.frames; begin += window) {
    // modulate.comp accumulates each channel's statistics window by window: orders one
    // window's writes of stats before the next window reads them. Other passes' windows write
    // disjoint frames and read only what earlier passes wrote, so they need no barrier.
    if (pass == kModulate && begin > 0) commands.computeToCompute();
    const std::uint32_t end = begin + std::min(window, work.frames - begin);
    commands.dispatch(pipelines_[pass], set, grid, gpu::PassConstants{parts, begin, end, step});
  }
}

void ModifierKernels::record(CommandBuffer& commands, const DescriptorSet& set, std::uint32_t parts,
                             const ChunkWork& work, const TimestampPool* marks) const {
  const PassMask& m = work.mask;
  const std::array<bool, kPassCount> run{m.fused, m.modulate, m.analyze, m.free,
                                         m.quick, m.sustain,  m.clamp};
  if (marks) {
    commands.resetTimestamps(*marks, 0, kPassMarks);
    commands.writeTimestamp(*marks, 0);
  }
  bool first = true;
  for (int p = 0; p < kPassCount; ++p) {
    if (marks && p > 0) commands.writeTimestamp(*marks, static_cast<std::uint32_t>(p));
    if (!run[p]) continue;
    const auto pass = static_cast<Pass>(p);
    const std::uint32_t steps = pass == kSustain ? work.sustainSteps : 1;
    for (std::uint32_t step = 0; step < steps; ++step) {
      // Orders the previous dispatch's writes (output, envelope, stats) before this pass reads
      // them: every pass, and every box pass of Sustained, reads what the one before it wrote
      // (modulate, after fused, only writes other parts: the barrier is harmless there).
      if (!first) commands.computeToCompute();
      first = false;
      // Back-edges a frame costs: lavapipe counts n + 1 for a loop of n iterations (the exit
      // test is one more trip), so analyze's window loop costs taps + 1, plus the frame loop's.
      // sustain.comp's cascade runs kSustainFuse + 2 a step, and up to 6 * kSustainFuse steps
      // more than its window: the halo of 2 * kSustainFuse each side, and 2 a stage to drain.
      // fused.comp costs what analyze does, plus a window's worth twice (filling the ring and
      // its first scan, each at most taps + 2).
      const bool sustain = pass == kSustain;
      const std::uint32_t cost = pass == kAnalyze ? work.analyzeTaps + 2
                                 : pass == kFused ? work.fusedTaps + 2
                                 : sustain        ? gpu::kSustainFuse + 2
                                                  : 1;
      const std::uint32_t extra = sustain ? 6 * gpu::kSustainFuse : pass == kFused ? 2 : 0;
      recordWindows(commands, set, pass, parts, step, cost, extra, work);
    }
  }
  if (marks) commands.writeTimestamp(*marks, kPassCount);
}

}  // namespace facemote::vk
