#include "host/modifier_kernels.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>

#include "core_cpu/error.h"
#include "host/vk/group_count.h"
#include "host/vk/vk_check.h"
#include "shaders/analyze_spv.h"
#include "shaders/clamp_spv.h"
#include "shaders/free_spv.h"
#include "shaders/fused_spv.h"
#include "shaders/modifier_layout.h"
#include "shaders/modulate_spv.h"
#include "shaders/quick_spv.h"
#include "shaders/sustain_spv.h"

namespace facemote::vk {
namespace {

// sustain.comp's cascade lags by 3 frames per 2 stages and waits kDelay = a whole quad's rest
// more, which it keeps in an array: one of 0 would not compile.
constexpr std::uint32_t kSustainLag = 3 * gpu::kSustainFuse / 2;
static_assert(gpu::kSustainFuse % 2 == 0 && kSustainLag % gpu::kQuad != 0);
// The same for each smaller cascade sustain.comp is built with (host/job_route.h).
constexpr bool stageCountsFit() {
  for (std::uint32_t stages : kSustainStageCounts) {
    if (stages % 2 != 0 || 3 * stages / 2 % gpu::kQuad == 0 || stages > gpu::kSustainFuse)
      return false;
  }
  return kSustainStageCounts.back() == gpu::kSustainFuse;
}
static_assert(stageCountsFit());
static_assert(gpu::kSustainHalo % gpu::kQuad == 0 && gpu::kFusedReach % gpu::kQuad == 0 &&
              gpu::kFusedReachWide % gpu::kQuad == 0);

// The pipeline of `pass`; a failure names the pass. Specialization constant 1 is the layout, 2
// the variant: fused.comp's r0, sustain.comp's stages (the other passes have no constant 2:
// Vulkan ignores it there).
ComputePipeline makePass(const Context& context, PassKind pass,
                         std::span<const std::uint32_t> spirv, std::uint32_t workgroupSize,
                         bool channelLayout, std::uint32_t variant, VkPipelineCache cache,
                         VkResult fault) {
  const std::uint32_t layout = channelLayout ? 1u : 0u;
  try {
    return ComputePipeline(context,
                           KernelSpec{spirv,
                                      gpu::kStorageBindings,
                                      workgroupSize,
                                      {layout, variant},
                                      sizeof(gpu::PassConstants),
                                      gpu::kTexelBindings},
                           cache, fault);
  } catch (const VulkanError& e) {
    throw VulkanError(e.result(), std::string("cannot create the modifier's ") +
                                      passName(static_cast<int>(pass)) + " pipeline: " + e.what());
  }
}

// The most frames one dispatch of a pass may cover within kLoopBudget, a whole number of quads.
// Back-edges: lavapipe counts n + 1 for a loop of n iterations (the exit test is one more trip).
// fused.comp and sustain.comp loop once a quad: fused.comp first slides 2 * its reach frames in
// (kFusedReachWide, the wider build, bounds both); sustain.comp reads kSustainHalo frames more each
// side and drains its lag. The per-frame passes loop once a frame, analyze.comp's window loop taps
// + 1 more.
std::uint32_t windowFrames(bool fused, bool sustain, bool analyze, std::uint32_t analyzeTaps) {
  std::uint32_t quads = 0;
  if (fused) {
    quads = kLoopBudget - (2 * gpu::kFusedReachWide / gpu::kQuad + 2);
  } else if (sustain) {
    quads = kLoopBudget - (2 * gpu::kSustainHalo + kSustainLag) / gpu::kQuad - 3;
  } else {
    const std::uint32_t perFrame = analyze ? analyzeTaps + 2 : 1;
    if (perFrame > kLoopBudget / gpu::kQuad) {
      throw InputError("the time threshold spans " + std::to_string(perFrame) +
                       " frames, more than one shader invocation may loop over (" +
                       std::to_string(kLoopBudget / gpu::kQuad) + ")");
    }
    quads = kLoopBudget / perFrame / gpu::kQuad;
  }
  return quads * gpu::kQuad;
}

// "12.3 ms".
std::string millisecondsText(double ms) {
  std::array<char, 32> text{};
  std::snprintf(text.data(), text.size(), "%.1f ms", ms);
  return text.data();
}

// Each pipeline's SPIR-V, in Pass order.
const std::array<std::span<const std::uint32_t>, kPassKinds>& passSpirv() {
  static const std::array<std::span<const std::uint32_t>, kPassKinds> kSpirv{
      kFusedSpv, kModulateSpv, kAnalyzeSpv, kFreeSpv, kQuickSpv, kSustainSpv, kClampSpv};
  return kSpirv;
}

// The content key of the pipeline cache: every pass's SPIR-V, so a new build never reads a
// cache made from other shaders.
std::uint64_t spirvKey() {
  std::uint64_t key = kHashSeed;
  for (std::span<const std::uint32_t> spirv : passSpirv())
    key = hashBytes(std::as_bytes(spirv), key);
  return key;
}

}  // namespace

ModifierKernels::ModifierKernels(const Context& context, std::uint32_t workgroupSize,
                                 bool channelLayout, std::uint32_t maxWindowFrames,
                                 PipelineCacheOptions cache)
    : context_(&context),
      workgroupSize_(workgroupSize),
      channelLayout_(channelLayout),
      maxWindowFrames_(maxWindowFrames / gpu::kQuad * gpu::kQuad),
      descriptors_(context, gpu::kStorageBindings, gpu::kTexelBindings),
      note_(cache.note),
      cache_(context, spirvKey(), std::move(cache)) {}

ComputePipeline ModifierKernels::make(Variant v, VkResult fault, double& ms) const {
  const auto start = std::chrono::steady_clock::now();
  ComputePipeline made = makePass(*context_, static_cast<PassKind>(v.pass),
                                  passSpirv()[static_cast<std::size_t>(v.pass)], workgroupSize_,
                                  channelLayout_, v.variant, cache_.handle(), fault);
  ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return made;
}

const ComputePipeline& ModifierKernels::keep(Variant v, ComputePipeline made, double ms) {
  std::optional<ComputePipeline>& slot = pipelines_[static_cast<std::size_t>(v.pass)].at(v.variant);
  slot.emplace(std::move(made));
  ++created_;
  if (note_) {
    const std::string what = v.pass == kFused     ? " (r0 " + std::to_string(v.variant) + ")"
                             : v.pass == kSustain ? " (" + std::to_string(v.variant) + " stages)"
                                                  : "";
    note_(std::string("created the ") + passName(v.pass) + " pipeline in " + millisecondsText(ms) +
          what);
  }
  return *slot;
}

const ComputePipeline& ModifierKernels::pipeline(Pass pass, std::uint32_t variant) {
  const std::optional<ComputePipeline>& made =
      pipelines_[static_cast<std::size_t>(pass)].at(variant);
  if (made) return *made;
  double ms = 0;
  ComputePipeline created = make({pass, variant}, context_->faults().beforePipeline(), ms);
  return keep({pass, variant}, std::move(created), ms);
}

void ModifierKernels::prepare(const PipelineNeeds& needs, bool clamp) {
  std::vector<Variant> wanted;
  const auto want = [&](Pass pass, std::uint32_t variant) {
    if (!pipelines_[static_cast<std::size_t>(pass)].at(variant)) wanted.push_back({pass, variant});
  };
  // The choices record() makes, in the order it makes them.
  for (std::uint32_t r = 0; r < gpu::kFusedReachWide; ++r) {
    if ((needs.fusedRadii >> r & 1u) != 0) want(kFused, r);
  }
  if (needs.fusedPlain && needs.fusedRadii == 0) want(kFused, madeVariant(kFused, 0));
  const std::array<std::pair<Pass, std::uint32_t>, 4> separate{{{kModulate, gpu::kRouteModulate},
                                                                {kAnalyze, gpu::kRouteAnalyze},
                                                                {kFree, gpu::kRouteFree},
                                                                {kQuick, gpu::kRouteQuick}}};
  for (const auto& [pass, route] : separate) {
    if ((needs.routes & route) != 0) want(pass, 0);
  }
  for (std::uint32_t stages : kSustainStageCounts) {
    if ((needs.sustainStages >> stages & 1u) != 0) want(kSustain, stages);
  }
  if (needs.sustainPast && needs.sustainStages == 0) {
    want(kSustain, madeVariant(kSustain, gpu::kSustainFuse));
  }
  if (clamp) want(kClamp, 0);
  createTogether(wanted);
}

void ModifierKernels::createTogether(std::span<const Variant> wanted) {
  // Asked here, in order: which pipeline an injected fault hits does not depend on the threads.
  std::vector<VkResult> faults;
  for (std::size_t i = 0; i < wanted.size(); ++i)
    faults.push_back(context_->faults().beforePipeline());
  std::vector<std::optional<ComputePipeline>> made(wanted.size());
  std::vector<double> ms(wanted.size());
  std::vector<std::exception_ptr> errors(wanted.size());
  std::atomic<std::size_t> next{0};
  const auto start = std::chrono::steady_clock::now();
  const std::size_t threads =
      std::min<std::size_t>(wanted.size(), std::max(1u, std::thread::hardware_concurrency()));
  const auto work = [&] {
    for (std::size_t i = next++; i < wanted.size(); i = next++) {
      try {
        made[i].emplace(make(wanted[i], faults[i], ms[i]));
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  {
    std::vector<std::jthread> helpers;
    for (std::size_t t = 1; t < threads; ++t) helpers.emplace_back(work);
    work();
  }  // joined
  for (std::size_t i = 0; i < wanted.size(); ++i) {
    if (made[i]) keep(wanted[i], std::move(*made[i]), ms[i]);
  }
  if (note_ && wanted.size() > 1) {
    const std::chrono::duration<double, std::milli> took = std::chrono::steady_clock::now() - start;
    note_("created " + std::to_string(wanted.size()) + " pipelines in " +
          millisecondsText(took.count()) + " on " + std::to_string(threads) + " threads");
  }
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);  // the first in record()'s order
  }
}

std::uint32_t ModifierKernels::madeVariant(Pass pass, std::uint32_t fallback) const {
  const auto& variants = pipelines_[static_cast<std::size_t>(pass)];
  for (std::uint32_t v = 0; v < variants.size(); ++v) {
    if (variants[v]) return v;
  }
  return fallback;
}

void ModifierKernels::recordSustain(CommandBuffer& commands, const DescriptorSet& set,
                                    const ChunkWork& work, std::uint32_t step) {
  // The dispatches serve disjoint parts: no barrier between them.
  for (const SustainDispatch& d : sustainDispatches(work, step)) {
    // Parts past their groups run no cascade: any size will do; prefer one made already.
    const std::uint32_t stages =
        d.stages != 0 ? d.stages : madeVariant(kSustain, gpu::kSustainFuse);
    recordWindows(commands, set, pipeline(kSustain, stages), kSustain, d.places, step, work);
  }
}

namespace {

// The smallest range holding both.
PartRange spanning(PartRange a, PartRange b) {
  if (a.count == 0) return b;
  if (b.count == 0) return a;
  const std::uint32_t first = std::min(a.first, b.first);
  return {first, std::max(a.first + a.count, b.first + b.count) - first};
}

}  // namespace

void ModifierKernels::recordFused(CommandBuffer& commands, const DescriptorSet& set,
                                  const ChunkWork& work) {
  // Parts without an envelope alone: any r0's pipeline serves them; prefer one made already.
  const std::uint32_t radii =
      work.fusedRadii != 0 ? work.fusedRadii : std::uint32_t{1} << madeVariant(kFused, 0);
  bool plain = work.fusedPlain.count != 0;
  // The dispatches serve disjoint parts and read only the input: no barrier between them.
  for (std::uint32_t r = 0; r < gpu::kFusedReachWide; ++r) {
    if ((radii >> r & 1u) == 0) continue;
    const PartRange parts =
        plain ? spanning(work.fusedParts[r], work.fusedPlain) : work.fusedParts[r];
    recordWindows(commands, set, pipeline(kFused, r), kFused, parts, plain ? 1 : 0, work);
    plain = false;
  }
}

void ModifierKernels::recordWindows(CommandBuffer& commands, const DescriptorSet& set,
                                    const ComputePipeline& pipeline, Pass pass, PartRange parts,
                                    std::uint32_t step, const ChunkWork& work) const {
  std::uint32_t window =
      windowFrames(pass == kFused, pass == kSustain, pass == kAnalyze, work.analyzeTaps);
  if (maxWindowFrames_ != 0) window = std::min(window, maxWindowFrames_);
  const std::uint32_t local = pipeline.workgroupSize();
  const Grid grid = gridFor(groupCount(std::uint64_t{parts.count} * gpu::kChannels, local),
                            context_->info().maxWorkGroupCount);
  for (std::uint32_t begin = 0; begin < work.frames; begin += window) {
    // modulate.comp accumulates each channel's statistics window by window: orders one
    // window's writes of stats before the next window reads them. Other passes' windows write
    // disjoint frames and read only what earlier passes wrote, so they need no barrier.
    if (pass == kModulate && begin > 0) commands.computeToCompute();
    const std::uint32_t end = begin + std::min(window, work.frames - begin);
    commands.dispatch(
        pipeline, set, grid,
        gpu::PassConstants{parts.count, begin, end, step, parts.first, work.orderWords});
  }
}

void ModifierKernels::record(CommandBuffer& commands, const DescriptorSet& set, std::uint32_t parts,
                             const ChunkWork& work, const TimestampPool* marks,
                             std::uint32_t firstMark) {
  const std::array<bool, kPassCount> run{work.runs(gpu::kRouteFused | gpu::kRouteFusedWide),
                                         work.runs(gpu::kRouteModulate),
                                         work.runs(gpu::kRouteAnalyze),
                                         work.runs(gpu::kRouteFree),
                                         work.runs(gpu::kRouteQuick),
                                         work.runs(gpu::kRouteSustain),
                                         work.clamp};
  if (marks) {
    commands.resetTimestamps(*marks, firstMark, kPassMarks);
    commands.writeTimestamp(*marks, firstMark);
  }
  bool first = true;
  for (int p = 0; p < kPassCount; ++p) {
    if (marks && p > 0) commands.writeTimestamp(*marks, firstMark + static_cast<std::uint32_t>(p));
    if (!run[p]) continue;
    const auto pass = static_cast<Pass>(p);
    const std::uint32_t steps = pass == kSustain ? work.sustainSteps : 1;
    for (std::uint32_t step = 0; step < steps; ++step) {
      // Orders the previous dispatch's writes (output, envelope, stats) before this pass reads
      // them: every pass, and every box pass of Sustained, reads what the one before it wrote
      // (modulate, after fused, only writes other parts: the barrier is harmless there).
      if (!first) commands.computeToCompute();
      first = false;
      if (pass == kFused) {
        recordFused(commands, set, work);
      } else if (pass == kSustain) {
        recordSustain(commands, set, work, step);
      } else {
        recordWindows(commands, set, pipeline(pass, 0), pass, PartRange{0, parts}, step, work);
      }
    }
  }
  if (marks) commands.writeTimestamp(*marks, firstMark + kPassCount);
}

}  // namespace facemote::vk
