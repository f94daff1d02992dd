#include "cli/auto_choice.h"

#include <algorithm>
#include <cmath>

#include "core_cpu/dataset_layout.h"

namespace facemote::cli {
namespace {

std::string millisecondsText(double seconds) {
  return std::to_string(static_cast<long long>(std::lround(seconds * 1000))) + " ms";
}

}  // namespace

// docs/performance.md, "Small jobs" (2 cores, quiet): the per-sample costs are the marginal ones
// of facemote_bench_kernel_rate over the six Xface clips from 1,000 to 10,000 sets (cpu on one
// thread 10.9 ns, on two 5.56 ns; vulkan 3.3 ns), Vulkan's fixed cost its intercept there (0.195 s:
// the eleven pipelines such a run needs, the first buffers) plus the instance and device (23 ms).
// Crossover: 0.22 s / 7.6 ns = 29 M samples on one thread, 0.22 s / 2.26 ns = 97 M on two.
const RunCost kCpuRunCost{0.0, 10.9e-9};
const RunCost kVulkanRunCost{0.22, 3.3e-9};
const double kCpuThreadEfficiency = 0.98;  // 10.9 / (2 x 5.56)

namespace {

// The CPU reference's threads that run side by side: at most one a job.
std::uint64_t sideBySide(unsigned threads, std::uint64_t jobs) {
  return std::max<std::uint64_t>(1, std::min<std::uint64_t>(threads, jobs));
}

}  // namespace

RunCost cpuRunCost(unsigned threads, std::uint64_t jobs) {
  const std::uint64_t side = sideBySide(threads, jobs);
  if (side == 1) return kCpuRunCost;
  return {kCpuRunCost.fixedSeconds,
          kCpuRunCost.secondsPerSample / (static_cast<double>(side) * kCpuThreadEfficiency)};
}

AutoChoice chooseAutoBackend(std::uint64_t samples, const RunCost& cpu, const RunCost& vulkan,
                             const std::string& cpuNote) {
  const double cpuSeconds = cpu.seconds(samples);
  const double vulkanSeconds = vulkan.seconds(samples);
  const std::string reason = std::to_string(samples) + " samples: the cost model gives cpu " +
                             millisecondsText(cpuSeconds) + cpuNote + ", vulkan " +
                             millisecondsText(vulkanSeconds) +
                             " (docs/performance.md, \"Small jobs\")";
  return {cpuSeconds < vulkanSeconds ? "cpu" : "vulkan", reason};
}

AutoChoice chooseAutoBackend(const RunSize& size, unsigned cpuThreads) {
  const std::uint64_t side = sideBySide(cpuThreads, size.jobs);
  return chooseAutoBackend(size.samples, cpuRunCost(cpuThreads, size.jobs), kVulkanRunCost,
                           " on " + std::to_string(side) + (side == 1 ? " thread" : " threads"));
}

RunSize runSize(std::span<const Clip> clips, std::span<const Job> jobs) {
  static const auto kAffected = static_cast<std::uint64_t>(affectedFaps().size());
  RunSize size;
  for (const Job& job : jobs) {
    if (job.effort.neutral()) continue;
    size.samples += static_cast<std::uint64_t>(clips[job.clip].frames) * kAffected;
    ++size.jobs;
  }
  return size;
}

}  // namespace facemote::cli
