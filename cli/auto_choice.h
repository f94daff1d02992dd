#pragma once
// What `--backend auto` runs: the CPU reference below the measured crossover in samples, else
// Vulkan (docs/performance.md, "Small jobs"). Pure arithmetic, no device: unit-tested with numbers
// in tests/core/auto_choice_test.cpp.
#include <cstdint>
#include <span>
#include <string>

#include "core_cpu/batch.h"

namespace facemote::cli {

// What one run costs a backend: a fixed part (for Vulkan: the instance, the device, the
// pipelines, the first buffers) and a part per sample.
struct RunCost {
  double fixedSeconds = 0;
  double secondsPerSample = 0;
  double seconds(std::uint64_t samples) const {
    return fixedSeconds + secondsPerSample * static_cast<double>(samples);
  }
};
// Measured on lavapipe (2 shared cores) with `facemote apply` of synthesized clips, the Vulkan
// pipeline cache warm: bench/small_jobs.py, docs/performance.md ("Small jobs").
extern const RunCost kCpuRunCost;
extern const RunCost kVulkanRunCost;
// What `--backend auto` runs for `samples` (a number, no device is made), and why.
struct AutoChoice {
  std::string name;    // "cpu" or "vulkan"
  std::string reason;  // what --verbose prints
};
// "cpu" when its cost is below Vulkan's, else "vulkan".
AutoChoice chooseAutoBackend(std::uint64_t samples, const RunCost& cpu = kCpuRunCost,
                             const RunCost& vulkan = kVulkanRunCost);
// The samples a run makes: frames x affected FAPs of every job that is not neutral (neutral jobs
// never reach a device).
std::uint64_t runSamples(std::span<const Clip> clips, std::span<const Job> jobs);
}  // namespace facemote::cli
