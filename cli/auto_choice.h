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
// Measured on lavapipe (2 cores) and the CPU reference on one thread, at a quiet load:
// docs/performance.md ("Small jobs").
extern const RunCost kCpuRunCost;
extern const RunCost kVulkanRunCost;
// What one of several CPU threads does of one thread alone, per sample (they share the caches
// and the memory bus; measured, docs/performance.md).
extern const double kCpuThreadEfficiency;

// What a run asks of a backend: the samples it makes and its jobs that are not neutral.
struct RunSize {
  std::uint64_t samples = 0;
  std::uint64_t jobs = 0;
};
// Frames x affected FAPs of every job that is not neutral (neutral jobs never reach a device).
RunSize runSize(std::span<const Clip> clips, std::span<const Job> jobs);

// The CPU reference's cost on `threads` threads (CpuBackend): jobs run side by side, at most one
// thread a job, each at kCpuThreadEfficiency of one alone.
RunCost cpuRunCost(unsigned threads, std::uint64_t jobs);

// What `--backend auto` runs for `samples` (a number, no device is made), and why.
struct AutoChoice {
  std::string name;    // "cpu" or "vulkan"
  std::string reason;  // what --verbose prints
};
// "cpu" when its cost is below Vulkan's, else "vulkan".
// `cpuNote` follows the CPU's cost in the reason.
AutoChoice chooseAutoBackend(std::uint64_t samples, const RunCost& cpu, const RunCost& vulkan,
                             const std::string& cpuNote = "");
// The measured model for a run of `size` with the CPU reference on `cpuThreads` threads.
AutoChoice chooseAutoBackend(const RunSize& size, unsigned cpuThreads);
}  // namespace facemote::cli
