#pragma once
// The Vulkan backend: every (clip x parameter set) job of a batch on one device, in chunks that
// fit its limits, one dispatch per pass per chunk (docs/vulkan.md, "The modifier backend").
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core_cpu/batch.h"
#include "host/batch_planner.h"
#include "host/chunk_buffers.h"
#include "host/chunk_io.h"
#include "host/modifier_kernels.h"
#include "host/vk/context.h"
#include "host/vk/fault_injection.h"

namespace facemote::vk {

// How the backend runs. The defaults suit every device; tests force the rest.
struct VulkanOptions {
  ContextOptions context;                   // validation and `--device N`
  DataLayout layout = DataLayout::kAuto;    // auto: kChannel on CPU devices, else kInterleaved
  bool forceStaging = false;                // staging copies even where buffers are mapped
  std::uint64_t maxChunkBytes = 32u << 20;  // per binding, below the device's own limits
  std::uint32_t maxPartsPerChunk = 16384;   // job parts (x 51 invocations) per chunk
  // 0: the subgroup size on CPU devices (lavapipe runs each workgroup on one thread, so small
  // groups spread a chunk's few channels over its threads: W2 1.5x measured), else 64.
  std::uint32_t workgroupSize = 0;
  bool profile = false;  // per-stage GPU timestamps and host times, into VulkanBackend::profile()
  // Caps each dispatch's frame window (0: only lavapipe's loop budget does; test-only: many
  // windows on short clips).
  std::uint32_t maxWindowFrames = 0;
  // Threads that unpack a long clip's outputs (the device is idle then); 0: the hardware's, at
  // most 8.
  unsigned hostThreads = 0;
  // Test-only failures of the Context the backend makes (host/fault_injection.h).
  FaultInjection faults;
};

// Where a profiled backend's time went, summed over the runs since the last resetProfile().
struct StageProfile {
  std::array<double, kPassKinds> gpuNs{};  // per pass kind (passName), all chunks
  double packNs = 0;    // host: writing inputs and JobDescs into the mapped buffers
  double submitNs = 0;  // host wall time from submit to the fence wait's return
  double unpackNs = 0;  // host: reading outputs back into clips (the sink excluded)
  std::uint64_t chunks = 0;
  // GPU time of all passes; submitNs minus this is the submission's overhead.
  double gpuTotalNs() const;
};

class VulkanBackend final : public Backend {
 public:
  // Makes its own Context from options.context and options.faults; throws DeviceError (no device:
  // with every device's rejection; VulkanError for a failed call) or InputError (bad `--device`).
  explicit VulkanBackend(const VulkanOptions& options = {});
  // Borrows `context`, which must outlive the backend (options.context and options.faults are
  // ignored: the context's own faults apply).
  VulkanBackend(const Context& context, const VulkanOptions& options);
  ~VulkanBackend() override;

  std::string name() const override { return "vulkan"; }
  // Every output equals modifyClip within docs/conformance.md's tolerances. The sink gets each
  // job's complete output as its chunk finishes; neutral jobs get their input, unchanged, first.
  // On an error (DeviceError, InputError) no further output is delivered.
  void run(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
           const JobSink& sink) override;

  const Context& context() const { return *context_; }
  // The layout in use (never kAuto).
  DataLayout layout() const { return layout_; }
  // The chunk limits from the options and the device's maxStorageBufferRange and
  // maxMemoryAllocationSize.
  PlanLimits limits() const;
  // The profile (all zero unless options.profile), and resetting it.
  const StageProfile& profile() const { return profile_; }
  void resetProfile() { profile_ = {}; }

 private:
  class Run;

  std::unique_ptr<Context> owned_;
  const Context* context_;
  VulkanOptions options_;
  DataLayout layout_;
  ModifierKernels kernels_;
  unsigned hostThreads_;
  std::optional<ChunkBuffers> buffers_;  // kept from run to run while they hold its chunks
  StageProfile profile_;
};

}  // namespace facemote::vk
