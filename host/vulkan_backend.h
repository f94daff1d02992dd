#pragma once
// The Vulkan backend: every (clip x parameter set) job of a batch on one device, in chunks that
// fit its limits, one dispatch per pass per chunk (docs/vulkan.md, "The modifier backend"). Its
// engine (planner, chunk buffers and I/O, kernels) is internal to host/.
#include <memory>
#include <span>
#include <string>

#include "core_cpu/batch.h"
#include "host/vulkan_options.h"

namespace facemote::vk {

class Context;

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
  // The same with every channel treated as masked in on every frame (no clip copied); the
  // outputs keep their inputs' masks.
  void runUnheld(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
                 const JobSink& sink) override;

  const Context& context() const;
  // The layout in use (never kAuto).
  DataLayout layout() const;
  // Pipelines created so far: each pass's on the first run that needs it.
  std::uint32_t pipelinesCreated() const;
  // The profile (all zero unless options.profile), and resetting it.
  const StageProfile& profile() const;
  void resetProfile();

 private:
  class Engine;  // host/vulkan_backend.cpp: the pipelines, the kept buffers and each run

  std::unique_ptr<Context> owned_;  // null when the context is borrowed
  std::unique_ptr<Engine> engine_;
};

}  // namespace facemote::vk
