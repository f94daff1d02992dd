#include "cli/auto_choice.h"

#include <cmath>

#include "core_cpu/dataset_layout.h"

namespace facemote::cli {
namespace {

std::string millisecondsText(double seconds) {
  return std::to_string(static_cast<long long>(std::lround(seconds * 1000))) + " ms";
}

}  // namespace

// docs/performance.md, "Small jobs": the per-sample costs are the kernel benchmark's W1
// (facemote_bench_modifier, 6000 jobs x 107 frames: cpu 607 ms, vulkan 172 ms a run, load 1.0),
// Vulkan's fixed cost `python3 bench/small_jobs.py --reps 7 --frames 4000`'s (apply of one real
// clip, vulkan minus cpu, warm caches: 0.93 s at load 17). The CPU reference has no setup worth
// counting. Crossover: 0.93 s / 13.2 ns = 70 M samples.
const RunCost kCpuRunCost{0.0, 18.5e-9};
const RunCost kVulkanRunCost{0.93, 5.3e-9};

AutoChoice chooseAutoBackend(std::uint64_t samples, const RunCost& cpu, const RunCost& vulkan) {
  const double cpuSeconds = cpu.seconds(samples);
  const double vulkanSeconds = vulkan.seconds(samples);
  const std::string reason = std::to_string(samples) + " samples: the cost model gives cpu " +
                             millisecondsText(cpuSeconds) + ", vulkan " +
                             millisecondsText(vulkanSeconds) +
                             " (docs/performance.md, \"Small jobs\")";
  return {cpuSeconds < vulkanSeconds ? "cpu" : "vulkan", reason};
}

std::uint64_t runSamples(std::span<const Clip> clips, std::span<const Job> jobs) {
  static const auto kAffected = static_cast<std::uint64_t>(affectedFaps().size());
  std::uint64_t samples = 0;
  for (const Job& job : jobs) {
    if (!job.effort.neutral())
      samples += static_cast<std::uint64_t>(clips[job.clip].frames) * kAffected;
  }
  return samples;
}

}  // namespace facemote::cli
