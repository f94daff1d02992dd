#include "host/vulkan_backend.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core_cpu/error.h"
#include "host/batch_planner.h"
#include "host/chunk_buffers.h"
#include "host/chunk_io.h"
#include "host/job_route.h"
#include "host/modifier_kernels.h"
#include "host/modifier_model.h"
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
  return {std::max<std::uint64_t>(plan.maxInputFloats, 1),
          std::max<std::uint64_t>(plan.maxOutputFloats, 1), std::max(plan.maxParts, 1u)};
}

// Nanoseconds since `start`.
double nsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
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

// What VulkanBackend runs on: one device's pipelines, the buffers kept from run to run (fresh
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
        hostThreads_(resolveHostThreads(options.hostThreads)) {}

  void run(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
           const JobSink& sink);

  const Context& context_;
  const VulkanOptions options_;
  const DataLayout layout_;
  ModifierKernels kernels_;  // creates each pipeline on its first use
  const unsigned hostThreads_;
  std::optional<ChunkBuffers> buffers_;  // kept from run to run while they hold its chunks
  StageProfile profile_;

 private:
  class Run;
};

// One run(): the plan, the buffers it runs in and the outputs of jobs split across chunks.
class VulkanBackend::Engine::Run {
 public:
  Run(Engine& engine, std::span<const Clip> clips, std::span<const Job> jobs, const Model& model)
      : engine_(engine),
        clips_(clips),
        jobs_(jobs),
        model_(model),
        buffers_(engine.buffers_),
        profile_(engine.options_.profile ? &engine.profile_ : nullptr) {
    if (profile_) marks_.emplace(engine.context_, kPassMarks);
  }

  // Plans the jobs that are not neutral and allocates the buffers, unless those of an earlier
  // run hold the plan's chunks; on a failed allocation plans again with chunks half the size,
  // down to the smallest chunk the longest clip allows.
  void prepare(std::span<const PlanJob> todo) {
    std::vector<std::uint64_t> frames;
    for (const Clip& c : clips_) frames.push_back(static_cast<std::uint64_t>(c.frames));
    // The smallest binding the plan can use: one channel, padded to a quad, of its longest clip.
    std::uint64_t smallest = 0;
    for (const PlanJob& j : todo) {
      smallest = std::max(smallest, paddedFrames(frames[j.clip]) * sizeof(float));
    }
    const gpu::ModelTables tables = packModel(model_);
    ranges_ = inputRanges(clips_);
    masks_ = channelMasks(clips_);
    PlanLimits limits = planLimits(engine_.context_.info(), engine_.options_);
    for (;;) {
      plan_ = planBatch(frames, todo, limits);
      const ChunkCapacity need = capacityOf(plan_);
      if (buffers_ && buffers_->holds(need)) {
        buffers_->writeModel(tables);
        return;
      }
      buffers_.reset();  // the old buffers go before the new ones are made
      try {
        buffers_.emplace(engine_.context_, need, tables, engine_.options_.forceStaging);
        return;
      } catch (const VulkanError& e) {
        if (!outOfMemory(e)) throw;  // e.g. a device lost while the model was staged
        if (limits.bindingBytes / 2 < smallest) {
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
    const DescriptorSet set = buffers_->makeSet(engine_.kernels_.descriptorLayout());
    CommandBuffer commands(engine_.context_);
    for (const Chunk& chunk : plan_.chunks) {
      submit(commands, set, chunk);
      deliver(chunk, sink);
    }
  }

 private:
  void submit(CommandBuffer& commands, const DescriptorSet& set, const Chunk& chunk) {
    const DataLayout layout = engine_.layout_;
    auto start = std::chrono::steady_clock::now();
    // Chunks are ordered by clip: a chunk whose inputs are the previous chunk's, at the same
    // offsets, finds them in the buffer already (one upload per clip of a long clip's jobs).
    if (chunk.inputs != written_) {
      writeInputs(chunk, clips_, layout, buffers_->inputs());
      written_ = chunk.inputs;
    }
    describeParts(chunk, clips_, jobs_, model_, layout, descs_);
    std::copy(descs_.begin(), descs_.end(), buffers_->jobs().begin());
    writeStats(chunk, jobs_, ranges_, buffers_->stats());
    if (profile_) profile_->packNs += nsSince(start);
    const auto parts = static_cast<std::uint32_t>(chunk.parts.size());
    commands.begin();
    buffers_->recordUpload(commands, chunk.inputFloats, parts);
    engine_.kernels_.record(commands, set, parts, chunkWork(descs_, model_.ranges.has_value()),
                            marks_ ? &*marks_ : nullptr);
    buffers_->recordDownload(commands, chunk.outputFloats);
    commands.end();
    start = std::chrono::steady_clock::now();
    commands.submitAndWait();
    buffers_->invalidateOutputs(chunk.outputFloats);
    if (profile_) addGpuTimes(nsSince(start));
  }

  // Adds the chunk's per-pass GPU times (its timestamp marks) and its submit-to-wait time.
  void addGpuTimes(double submitNs) {
    const std::vector<std::uint64_t> ticks = marks_->ticks();
    for (int p = 0; p < kPassKinds; ++p) {
      profile_->gpuNs[static_cast<std::size_t>(p)] += marks_->elapsedNs(
          ticks[static_cast<std::size_t>(p)], ticks[static_cast<std::size_t>(p) + 1]);
    }
    profile_->submitNs += submitNs;
    ++profile_->chunks;
  }

  void deliver(const Chunk& chunk, const JobSink& sink) {
    double unpackNs = 0;
    for (const JobPart& part : chunk.parts) {
      const auto start = std::chrono::steady_clock::now();
      const std::uint32_t clip = jobs_[part.job].clip;
      if (!output_ || outputClip_ != clip) {
        output_.emplace(clips_[clip]);
        outputClip_ = clip;
      }
      try {
        readPart(part, engine_.layout_, buffers_->outputs(), masks_[clip], *output_,
                 engine_.hostThreads_);
      } catch (const InputError& e) {  // what validateJobs cannot see: name the job
        throw InputError("job " + std::to_string(part.job) + " (clip " + std::to_string(clip) +
                         "): " + e.what());
      }
      unpackNs += nsSince(start);
      if (part.lastOfJob) sink(part.job, *output_);
    }
    if (profile_) profile_->unpackNs += unpackNs;
  }

  Engine& engine_;
  std::span<const Clip> clips_;
  std::span<const Job> jobs_;
  const Model& model_;
  BatchPlan plan_;
  std::optional<ChunkBuffers>& buffers_;
  // The output being assembled: a copy of its job's clip. Every job rewrites all 51 affected
  // channels and nothing else differs between jobs of one clip, so the next job of the same clip
  // reuses it (the plan orders jobs by clip, a job's parts in order; the sink's clip is only
  // valid during the call). A job split across chunks is held here until its last part.
  std::optional<Clip> output_;
  std::uint32_t outputClip_ = 0;
  std::vector<InputSlice> written_;     // the input slices the input buffer holds
  std::vector<gpu::JobDesc> descs_;     // the chunk's parts, routed, as the passes read them
  std::vector<ClipRanges> ranges_;      // each clip's channels' input ranges
  std::vector<ClipMasks> masks_;        // how each clip's channels are masked
  StageProfile* profile_;               // null unless profiling
  std::optional<TimestampPool> marks_;  // the chunk's pass marks, when profiling
};

void VulkanBackend::Engine::run(std::span<const Clip> clips, std::span<const Job> jobs,
                                const Model& model, const JobSink& sink) {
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

VulkanBackend::VulkanBackend(const VulkanOptions& options)
    : owned_(makeContext(options)), engine_(std::make_unique<Engine>(*owned_, options)) {}

VulkanBackend::VulkanBackend(const Context& context, const VulkanOptions& options)
    : engine_(std::make_unique<Engine>(context, options)) {}

VulkanBackend::~VulkanBackend() = default;

void VulkanBackend::run(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
                        const JobSink& sink) {
  engine_->run(clips, jobs, model, sink);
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
