#include "host/vulkan_backend.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core_cpu/error.h"
#include "core_cpu/phase_trace.h"
#include "host/batch_planner.h"
#include "host/chunk_buffers.h"
#include "host/chunk_io.h"
#include "host/job_route.h"
#include "host/modifier_kernels.h"
#include "host/modifier_model.h"
#include "host/output_assembly.h"
#include "host/stopwatch.h"
#include "host/vk/command.h"
#include "host/vk/context.h"
#include "host/vk/timestamp.h"
#include "host/vk/vk_check.h"

namespace facemote::vk {
namespace {

DataLayout resolveLayout(DataLayout asked, const DeviceInfo& info) {
  if (asked != DataLayout::kAuto) return asked;
  return info.type == VK_PHYSICAL_DEVICE_TYPE_CPU ? DataLayout::kChannel : DataLayout::kInterleaved;
}

unsigned resolveHostThreads(unsigned asked) {
  return asked != 0 ? asked : std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
}

std::uint32_t resolveWorkgroup(std::uint32_t asked, const DeviceInfo& info) {
  if (asked != 0) return asked;
  const bool cpu = info.type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  return cpu && info.subgroupSize != 0 ? info.subgroupSize : 64;
}

bool outOfMemory(const VulkanError& e) {
  return e.result() == VK_ERROR_OUT_OF_DEVICE_MEMORY || e.result() == VK_ERROR_OUT_OF_HOST_MEMORY;
}

ChunkCapacity capacityOf(const BatchPlan& plan) {
  return {std::max<std::uint64_t>(plan.maxInputFloats(), 1),
          std::max<std::uint64_t>(plan.maxOutputFloats(), 1), std::max(plan.maxParts(), 1u)};
}

// The backend's own Context. A `--device N` naming no device is the user's input, so it is
// reported as InputError (exit 2), not as a device failure.
std::unique_ptr<Context> makeContext(const VulkanOptions& options) {
  try {
    return std::make_unique<Context>(options.context, options.faults);
  } catch (const DeviceIndexError& e) {
    throw InputError(e.what());
  }
}

}  // namespace

// What VulkanBackend runs on: one device's pipelines, the buffer sets kept from run to run (fresh
// memory costs a page fault a page on first touch, docs/performance.md) and the profile.
class VulkanBackend::Engine {
 public:
  Engine(const Context& context, const VulkanOptions& options)
      : context_(context),
        options_(options),
        layout_(resolveLayout(options.layout, context.info())),
        kernels_(context, resolveWorkgroup(options.workgroupSize, context.info()),
                 layout_ == DataLayout::kChannel, options.maxWindowFrames,
                 {options.pipelineCacheDirectory, options.notice}),
        hostThreads_(resolveHostThreads(options.hostThreads)),
        staged_(stagedTransfers(context.info(), options.forceStaging)) {}

  void run(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
           Holding holding, const JobSink& sink);

  const Context& context_;
  const VulkanOptions options_;
  const DataLayout layout_;
  ModifierKernels kernels_;  // creates each pipeline on its first use
  const unsigned hostThreads_;
  const bool staged_;
  std::vector<ChunkBuffers> buffers_;  // one set a chunk in flight, kept while they hold its chunks
  StageProfile profile_;

 private:
  class Run;
};

// One set of chunk buffers as a chunk in flight uses it: its descriptor set, command buffer and
// what its input buffer holds. The command buffer's destructor waits for a submission still in
// flight (an error ends a run with chunks in flight), before the buffers and marks it uses go.
struct ChunkSlot {
  ChunkSlot(const Context& context, ChunkBuffers& buffers, const DescriptorLayout& layout)
      : buffers(&buffers), set(buffers.makeSet(layout)), commands(context) {}

  ChunkBuffers* buffers;
  DescriptorSet set;
  CommandBuffer commands;
  std::vector<InputSlice> written;  // the input slices its input buffer holds
  std::optional<Chunk> chunk;       // the chunk in flight; empty when the slot is free
};

// One run(): the plan, the buffer sets it runs in and the outputs of jobs split across chunks.
class VulkanBackend::Engine::Run {
 public:
  Run(Engine& engine, std::span<const Clip> clips, std::span<const Job> jobs, const Model& model)
      : engine_(engine),
        clips_(clips),
        jobs_(jobs),
        model_(model),
        buffers_(engine.buffers_),
        profile_(engine.options_.profile ? &engine.profile_ : nullptr) {}

  // Plans the jobs that are not neutral and allocates a buffer set a chunk in flight, unless those
  // of an earlier run hold the plan's chunks; on a failed allocation plans again with chunks half
  // the size, down to the smallest chunk the longest clip allows.
  // `todo` moves into the plan.
  void prepare(std::vector<PlanJob> todo, Holding holding) {
    std::vector<std::uint64_t> frames;
    for (const Clip& c : clips_) frames.push_back(static_cast<std::uint64_t>(c.frames));
    std::uint64_t longest = 0;  // frames of the longest clip a job runs on
    for (const PlanJob& j : todo) longest = std::max(longest, frames[j.clip]);
    // The smallest binding the plan can use: one channel, padded to a quad, of its longest clip.
    const std::uint64_t smallest = paddedFrames(longest) * sizeof(float);
    const gpu::ModelTables tables = packModel(model_);
    ranges_ = inputRanges(clips_, engine_.hostThreads_);
    masks_ = channelMasks(clips_, engine_.hostThreads_, holding);
    tracePhase("vulkan: input ranges and channel masks");
    assembly_.emplace(clips_, jobs_, masks_, engine_.layout_, engine_.hostThreads_);
    PipelineNeeds needs;
    for (const PlanJob& j : todo) {
      addPipelineNeeds(
          describeJob(jobs_[j.job].effort, clips_[j.clip].fps, model_.tables.constants), needs);
    }
    engine_.kernels_.prepare(needs, model_.ranges.has_value());
    tracePhase("vulkan: pipelines made");
    PlanLimits limits = limitsFor(longest, smallest);
    plan_ = BatchPlan(frames, std::move(todo), limits);
    for (;;) {
      sets_ = std::min<std::size_t>(inFlight_, plan_.chunkCount());
      try {
        allocate(capacityOf(plan_), tables);
        if (engine_.options_.notice) {
          engine_.options_.notice(std::to_string(plan_.chunkCount()) + " chunks of up to " +
                                  std::to_string(limits.bindingBytes) + " bytes a binding, " +
                                  std::to_string(sets_) + " in flight");
        }
        return;
      } catch (const VulkanError& e) {
        if (!outOfMemory(e)) throw;  // e.g. a device lost while the model was staged
        buffers_.clear();
        if (limits.bindingBytes / 2 < smallest) {
          throw VulkanError(e.result(), std::string("cannot allocate the modifier's buffers, ") +
                                            "even for chunks of " +
                                            std::to_string(limits.bindingBytes) +
                                            " bytes: " + e.what());
        }
        limits.bindingBytes /= 2;
        limits.maxParts = std::max(1u, limits.maxParts / 2);
        const std::span<const PlanJob> planned = plan_.jobs();
        plan_ = BatchPlan(frames, {planned.begin(), planned.end()}, limits);
      }
    }
  }

  // Runs every chunk in order, up to `sets_` in flight: while the device runs one, the host waits
  // for the oldest, hands its complete jobs to `sink` (in chunk order, on this thread) and packs
  // and submits the next into the freed set.
  void execute(const JobSink& sink) {
    const std::size_t chunks = plan_.chunkCount();
    // Every chunk's pass marks, read once the last chunk is done: lavapipe's
    // vkGetQueryPoolResults waits for the device to go idle, which would end the overlap.
    std::optional<TimestampPool> marks;
    if (profile_) marks.emplace(engine_.context_, markCount(chunks));
    std::vector<ChunkSlot> slots;
    slots.reserve(sets_);
    for (std::size_t s = 0; s < sets_; ++s) {
      slots.emplace_back(engine_.context_, buffers_[s], engine_.kernels_.descriptorLayout());
    }
    for (std::size_t c = 0; c < chunks; ++c) {
      ChunkSlot& slot = slots[c % sets_];
      if (slot.chunk) finish(slot, sink);  // chunk c - sets_, the oldest in flight
      submit(slot, c, marks ? &*marks : nullptr);
    }
    for (std::size_t c = chunks; c < chunks + sets_; ++c) {  // the rest, oldest first
      ChunkSlot& slot = slots[c % sets_];
      if (slot.chunk) finish(slot, sink);
    }
    if (marks) addGpuTimes(*marks, chunks);
  }

 private:
  // The per-set limits of the plan: the options' budget shared by `inFlight_` sets, unless a
  // share cannot hold one channel of the longest clip (`longest` frames, `smallest` bytes): then
  // one set has it all.
  PlanLimits limitsFor(std::uint64_t longest, std::uint64_t smallest) {
    const DeviceInfo& info = engine_.context_.info();
    VulkanOptions options = engine_.options_;
    inFlight_ = options.chunksInFlight = chunksInFlightFor(info, options, longest);
    const PlanLimits shared = planLimits(info, options);
    if (inFlight_ == 1 || shared.bindingBytes >= smallest) return shared;
    VulkanOptions one = engine_.options_;
    one.chunksInFlight = inFlight_ = 1;
    return planLimits(info, one);
  }

  // The first `sets_` buffer sets, each holding the plan's largest chunk: kept sets are reused
  // when every one holds it, else all are freed before new ones are made.
  void allocate(const ChunkCapacity& need, const gpu::ModelTables& tables) {
    const bool hold = std::all_of(buffers_.begin(), buffers_.end(),
                                  [&](const ChunkBuffers& b) { return b.holds(need); });
    if (!hold) buffers_.clear();
    for (std::size_t s = 0; s < std::min(sets_, buffers_.size()); ++s) {
      buffers_[s].writeModel(tables);  // a new set writes its own as it is made
    }
    buffers_.reserve(sets_);
    while (buffers_.size() < sets_) {
      buffers_.emplace_back(engine_.context_, need, tables, engine_.staged_);
    }
  }

  static std::uint32_t markCount(std::size_t chunks) {
    return static_cast<std::uint32_t>(chunks) * kPassMarks;
  }

  // Packs chunk `c` into the slot's buffers, records its passes (and its marks, from
  // c * kPassMarks) and submits it without waiting.
  void submit(ChunkSlot& slot, std::size_t c, const TimestampPool* marks) {
    const Chunk& chunk = slot.chunk.emplace(plan_.chunk(c));
    const DataLayout layout = engine_.layout_;
    ChunkBuffers& buffers = *slot.buffers;
    auto start = std::chrono::steady_clock::now();
    // Chunks are ordered by clip: a chunk whose inputs are the ones this set last held, at the
    // same offsets, finds them in the buffer already (one upload per clip and set).
    if (chunk.inputs != slot.written) {
      writeInputs(chunk, clips_, layout, buffers.inputs());
      slot.written = chunk.inputs;
    }
    describeParts(chunk, clips_, jobs_, model_, layout, descs_);
    orderForFused(descs_);
    const auto parts = static_cast<std::uint32_t>(chunk.parts.size());
    const ChunkWork work = chunkWork(descs_, model_.ranges.has_value());
    std::copy(descs_.begin(), descs_.end(), buffers.jobs().begin());
    std::transform(work.sustainOrder.begin(), work.sustainOrder.end(),
                   buffers.orderAfter(parts).begin(), [](const SustainPart& s) { return s.part; });
    writeStats(chunk, jobs_, ranges_, buffers.stats());
    if (profile_) profile_->packNs += nsSince(start);
    CommandBuffer& commands = slot.commands;
    commands.begin();
    buffers.recordUpload(commands, chunk.inputFloats, parts);
    engine_.kernels_.record(commands, slot.set, parts, work, marks, markCount(c));
    buffers.recordDownload(commands, chunk.outputFloats);
    commands.end();
    start = std::chrono::steady_clock::now();
    commands.submit();
    if (profile_) profile_->submitNs += nsSince(start);
  }

  // Waits for the slot's chunk, then unpacks it and delivers the jobs it completes.
  void finish(ChunkSlot& slot, const JobSink& sink) {
    const auto start = std::chrono::steady_clock::now();
    slot.commands.wait();
    if (profile_) profile_->waitNs += nsSince(start);
    const Chunk chunk = *std::exchange(slot.chunk, std::nullopt);
    slot.buffers->invalidateOutputs(chunk.outputFloats);
    deliver(chunk, *slot.buffers, sink);
  }

  // Adds every chunk's per-pass GPU times (its timestamp marks) once all are done.
  void addGpuTimes(const TimestampPool& marks, std::size_t chunks) {
    const std::vector<std::uint64_t> ticks = marks.ticks();
    for (std::size_t c = 0; c < chunks; ++c) {
      const std::uint64_t* chunkTicks = ticks.data() + markCount(c);
      for (std::size_t p = 0; p < kPassKinds; ++p) {
        profile_->gpuNs[p] += marks.elapsedNs(chunkTicks[p], chunkTicks[p + 1]);
      }
    }
    profile_->chunks += chunks;
  }

  void deliver(const Chunk& chunk, const ChunkBuffers& buffers, const JobSink& sink) {
    const double unpackNs = assembly_->deliver(chunk, buffers.outputs(), sink);
    if (profile_) profile_->unpackNs += unpackNs;
  }

  Engine& engine_;
  std::span<const Clip> clips_;
  std::span<const Job> jobs_;
  const Model& model_;
  BatchPlan plan_;
  std::vector<ChunkBuffers>& buffers_;
  std::uint32_t inFlight_ = 1;  // the chunks in flight the limits were shared by
  std::size_t sets_ = 1;        // the buffer sets this run uses: inFlight_, at most one a chunk
  std::optional<OutputAssembly> assembly_;  // made once the masks are known
  std::vector<gpu::JobDesc> descs_;  // the chunk being packed's parts, routed, as the passes read
  std::vector<ClipRanges> ranges_;   // each clip's channels' input ranges
  std::vector<ClipMasks> masks_;     // how each clip's channels are masked
  StageProfile* profile_;            // null unless profiling
};

void VulkanBackend::Engine::run(std::span<const Clip> clips, std::span<const Job> jobs,
                                const Model& model, Holding holding, const JobSink& sink) {
  validateJobs(clips, jobs, model);
  std::vector<PlanJob> todo;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (!jobs[j].effort.neutral()) todo.push_back({j, jobs[j].clip});
  }
  Run run(*this, clips, jobs, model);
  const bool work = !todo.empty();
  if (work) run.prepare(std::move(todo), holding);
  // Neutral is the identity, bit for bit (docs/algorithm.md): no device work.
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (jobs[j].effort.neutral()) sink(j, clips[jobs[j].clip]);
  }
  if (work) run.execute(sink);
}

VulkanBackend::VulkanBackend(const VulkanOptions& options)
    : owned_(makeContext(options)), engine_(std::make_unique<Engine>(*owned_, options)) {}

VulkanBackend::VulkanBackend(const Context& context, const VulkanOptions& options)
    : engine_(std::make_unique<Engine>(context, options)) {}

VulkanBackend::~VulkanBackend() = default;

void VulkanBackend::run(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
                        const JobSink& sink) {
  engine_->run(clips, jobs, model, Holding::kMaskedOut, sink);
}

void VulkanBackend::runUnheld(std::span<const Clip> clips, std::span<const Job> jobs,
                              const Model& model, const JobSink& sink) {
  engine_->run(clips, jobs, model, Holding::kNone, sink);
}

const Context& VulkanBackend::context() const {
  return engine_->context_;
}

DataLayout VulkanBackend::layout() const {
  return engine_->layout_;
}

std::uint32_t VulkanBackend::pipelinesCreated() const {
  return engine_->kernels_.pipelinesCreated();
}

const StageProfile& VulkanBackend::profile() const {
  return engine_->profile_;
}

void VulkanBackend::resetProfile() {
  engine_->profile_ = {};
}

}  // namespace facemote::vk
