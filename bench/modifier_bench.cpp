// The modifier kernel's throughput, CPU reference and Vulkan backend side by side, against the
// same device's streaming-copy ceiling, all in one run:
//
//   ceiling (printed first)                     the best shader copy and vkCmdCopyBuffer
//   modifier/<backend>/<W>/Jobs[n]/Frames[m]    one Backend::run over the whole workload
//
// W1: the six real Xface clips x 1,000 seeded parameter sets; W2: 16 synthesized clips of 100,000
// frames x 16 sets. Frames[m] is the mean frames per clip. Kernel only: the clips are in memory
// and the sink only touches each output (no formatting, no file I/O).
//
// samples_per_second counts one affected FAP (51 of 68) of one frame of one job; bytes_per_second
// is 8 bytes per sample, the least a kernel moves: one float read, one float written; vs_cpu is
// the rate over the CPU reference's rate on the same workload, of_copy over the best shader copy
// and of_copy_buffer over vkCmdCopyBuffer (bench/ceiling.h, measured first in the same run).
//
// Before timing, the Vulkan outputs of a sample of jobs are checked against the CPU reference
// (every affected value within 1 count once rounded); a mismatch aborts. Options: --quick (tiny
// workloads, one iteration each: a smoke run that checks, for CI), --device N, --layout NAME
// (auto, channel, interleaved; as `facemote sweep`), --profile (the Vulkan arm with per-stage
// GPU timestamps: a table of where its time went after each of its benchmarks, the samples each
// pass serves and the arithmetic peaks), --workgroup N (the passes' workgroup size), --in-flight N
// (VulkanOptions::chunksInFlight; by default 1 on CPU devices, else 2), --w2-frames N (W2's clip
// length), --w2-fps F (W2's frame rate, 25 by default), plus every --benchmark_* flag. Exit 0; 1 on
// an error or a mismatch; 77 when no Vulkan backend could be made (its arm skipped).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench_common.h"
#include "bench/ceiling.h"
#include "core_cpu/batch.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/modifier.h"
#include "core_cpu/synth.h"
#include "host/chunk_buffers.h"
#include "host/vk/context.h"
#include "host/vulkan_backend.h"

namespace facemote::bench {
namespace {

constexpr int kSkipped = 77;

// The clips and jobs of one workload, and its size in samples.
struct Workload {
  std::string name;
  std::vector<Clip> clips;
  std::vector<Job> jobs;
  double samples = 0;
  int meanFrames = 0;
};

// Rates measured so far in this run, by key ("copy", "cpu/W1", ...): the baselines of ratios.
std::map<std::string, double>& rates() {
  static std::map<std::string, double> kRates;
  return kRates;
}

Workload makeWorkload(std::string name, std::vector<Clip> clips, std::size_t setCount) {
  Workload w{std::move(name), std::move(clips), {}, 0, 0};
  const std::vector<Effort> sets = parameterSets(setCount, 2002);
  double frames = 0;
  for (std::uint32_t c = 0; c < w.clips.size(); ++c) {
    frames += w.clips[c].frames;
    for (const Effort& e : sets) w.jobs.push_back({c, e});
  }
  w.samples = frames * static_cast<double>(sets.size()) * affectedFaps();
  w.meanFrames = static_cast<int>(std::lround(frames / static_cast<double>(w.clips.size())));
  return w;
}

std::vector<Clip> realClips() {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(FACEMOTE_SHARED_DATA "/xface"))
    if (entry.path().extension() == ".fap") paths.push_back(entry.path().string());
  std::sort(paths.begin(), paths.end());
  std::vector<Clip> clips;
  for (const std::string& path : paths) clips.push_back(readFap(path));
  return clips;
}

std::vector<Clip> longClips(int count, int frames, double fps) {
  std::vector<Clip> clips;
  for (int i = 0; i < count; ++i) {
    clips.push_back(synthesizeClip({static_cast<std::uint64_t>(100 + i), frames, fps, i % 2 == 0}));
  }
  return clips;
}

// The jobs checked: the first 8 (presets, full Sustained, full Quick on clip 0), then a spread
// of the rest, as many as the reference outputs fit in about 512 MB.
std::vector<Job> checkSample(const Workload& w) {
  const double clipBytes = static_cast<double>(w.meanFrames) * kFapCount * 5;
  const auto count = static_cast<std::size_t>(std::clamp(512e6 / clipBytes, 8.0, 64.0));
  std::vector<Job> sample(w.jobs.begin(), w.jobs.begin() + std::min<std::size_t>(8, w.jobs.size()));
  const std::size_t stride = w.jobs.size() / (count - 8 + 1) + 1;
  for (std::size_t j = 8 + stride / 2; j < w.jobs.size() && sample.size() < count; j += stride)
    sample.push_back(w.jobs[j]);
  return sample;
}

// Runs a sample of jobs on `backend` and on the CPU reference; true when they agree.
bool checkOnce(Backend& backend, const Workload& w, const Model& model) {
  const std::vector<Job> sample = checkSample(w);
  std::vector<Clip> reference(sample.size());
  CpuBackend cpu;
  cpu.run(w.clips, sample, model, [&](std::size_t j, const Clip& out) { reference[j] = out; });
  double worst = 0;
  backend.run(w.clips, sample, model, [&](std::size_t j, const Clip& out) {
    worst = std::max(worst, worstCountError(reference[j], out, j));
  });
  std::printf("check %s/%s: %zu jobs, worst rounded difference %.0f count(s)\n",
              backend.name().c_str(), w.name.c_str(), sample.size(), worst);
  return worst <= 1;
}

// One timed Backend::run over the workload, in seconds; the sink reads two values of each output.
double timedRun(Backend& backend, const Workload& w, const Model& model) {
  float touched = 0;
  const auto start = std::chrono::steady_clock::now();
  backend.run(w.clips, w.jobs, model, [&](std::size_t, const Clip& out) {
    touched += out.values.front() + out.values.back();
  });
  benchmark::DoNotOptimize(touched);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The samples each pass serves, from the jobs' Effort signs as docs/vulkan.md's Routes give them
// when every job is fused (25 fps): fused.comp gets every non-neutral job's channels but a
// Sustained job's channels without Free (Sustained modulates those on load), with an envelope
// for Quick (time > 0) or Free (flow < 0, on the Free channels); sustain.comp one group (12
// passes) of each Sustained job. Printed with --profile: the roofline's denominators.
void printRouting(const Workload& w) {
  const auto& table = fapTable();
  const auto freeChannels =
      static_cast<double>(std::count_if(table.begin(), table.end(), [](const FapInfo& f) {
        return f.affected && freeRegion(f.number) != FreeRegion::kNone;
      }));
  const double all = affectedFaps();
  double fused = 0, envelope = 0, sustain = 0;
  for (const Job& j : w.jobs) {
    const Effort& e = j.effort;
    const double frames = w.clips[j.clip].frames;
    if (e.neutral()) continue;
    const double freeOnes = e.flow < 0 ? freeChannels : 0;
    fused += frames * (e.time < 0 ? freeOnes : all);
    envelope += frames * (e.time > 0 ? all : freeOnes);
    if (e.time < 0) sustain += frames * all;
  }
  std::printf(
      "routes %s (at 25 fps): fused %.1f M samples (%.1f M with an envelope), sustain %.1f M "
      "samples a group\n",
      w.name.c_str(), fused * 1e-6, envelope * 1e-6, sustain * 1e-6);
}

// The profile of a profiled Vulkan backend's runs, per stage, in ms per run and as a share of
// the wall time `seconds` (summed over `runs`).
void printProfile(const vk::StageProfile& p, const std::string& name, double seconds, double runs) {
  const double wallMs = 1e3 * seconds / runs;
  std::printf("profile %s: %.0f ms a run, %llu chunks a run\n", name.c_str(), wallMs,
              static_cast<unsigned long long>(static_cast<double>(p.chunks) / runs));
  auto row = [&](const char* stage, double ns) {
    const double ms = ns * 1e-6 / runs;
    std::printf("  %-26s %10.1f ms %6.1f %%\n", stage, ms, 100 * ms / wallMs);
  };
  for (int s = 0; s < vk::kPassKinds; ++s)
    row(vk::passName(s), p.gpuNs[static_cast<std::size_t>(s)]);
  row("upload/pack (host)", p.packNs);
  row("download/unpack (host)", p.unpackNs);
  row("in vkQueueSubmit (host)", p.submitNs);
  row("fence waits (host)", p.waitNs);
  row("rest (planning, sink)", seconds * 1e9 - p.packNs - p.unpackNs - p.submitNs - p.waitNs);
  // The device's time the host spent on its own work: pack/unpack hidden behind the passes
  // (negative: the submission overhead, as with one chunk in flight).
  row("host work hidden (GPU-blocked)", p.gpuTotalNs() - p.submitNs - p.waitNs);
}

void registerModifier(Backend& backend, const Workload& w, const Model& model, bool quick) {
  const std::string key = backend.name() + "/" + w.name;
  const std::string name = "modifier/" + key + "/Jobs[" + std::to_string(w.jobs.size()) +
                           "]/Frames[" + std::to_string(w.meanFrames) + "]";
  auto* b = benchmark::RegisterBenchmark(
      name.c_str(), [&backend, &w, &model, key](benchmark::State& state) {
        auto* profiled = dynamic_cast<vk::VulkanBackend*>(&backend);
        if (profiled) profiled->resetProfile();
        double seconds = 0;
        for (auto _ : state) {
          const double s = timedRun(backend, w, model);
          state.SetIterationTime(s);
          seconds += s;
        }
        const double iterations = static_cast<double>(state.iterations());
        if (profiled && profiled->profile().chunks > 0)
          printProfile(profiled->profile(), key, seconds, iterations);
        const double samplesPerSecond = w.samples * iterations / seconds;
        rates()[key] = samplesPerSecond;
        state.SetBytesProcessed(static_cast<std::int64_t>(8 * w.samples * iterations));
        state.counters["samples_per_second"] = samplesPerSecond;
        const auto cpu = rates().find("cpu/" + w.name);
        if (cpu != rates().end() && key != cpu->first)
          state.counters["vs_cpu"] = samplesPerSecond / cpu->second;
        state.counters["of_copy"] = 8 * samplesPerSecond / rates().at("copy");
        state.counters["of_copy_buffer"] = 8 * samplesPerSecond / rates().at("copy_buffer");
      });
  b->UseManualTime()->Unit(benchmark::kMillisecond);
  if (quick) b->Iterations(1);
}

// The ceilings the workloads are compared with (bench/ceiling.h): the best shader copy and
// vkCmdCopyBuffer on the same device, GPU timestamps, best of 5 (1 with `quick`).
void measureCeilings(const vk::Context& context, bool quick) {
  const std::size_t bytes =
      std::min<std::size_t>(std::size_t{quick ? 1u : 128u} << 20, copyBytesLimit(context));
  const std::vector<Ceiling> copies = measureCopies(context, bytes, quick ? 1 : 5);
  const Ceiling best = bestShaderCopy(copies);
  rates()["copy"] = best.rate;
  rates()["copy_buffer"] = copyBufferRate(copies).rate;
  std::printf(
      "ceiling over %zu bytes: best shader copy %.2f GB/s (%s), vkCmdCopyBuffer %.2f GB/s\n", bytes,
      best.rate * 1e-9, best.name.c_str(), rates()["copy_buffer"] * 1e-9);
}

// The arithmetic peaks beside the profile (the roofline's other axis), in G operations/s.
void printArithmeticPeaks(const vk::Context& context, bool quick) {
  std::printf("arithmetic peaks, G operations/s:");
  for (const Ceiling& c :
       measureArithmetic(context, quick ? 4096 : 1u << 20, quick ? 16 : 64, quick ? 1 : 5))
    std::printf(" %s %.2f", c.name.c_str(), c.rate * 1e-9);
  std::printf("\n");
}

// The Vulkan backend as `facemote --backend vulkan` makes it (the same options, with profiling
// when asked), or null with the reason printed.
std::unique_ptr<vk::VulkanBackend> makeVulkan(const vk::VulkanOptions& options) {
  try {
    auto backend = std::make_unique<vk::VulkanBackend>(options);
    const std::string inFlight = options.chunksInFlight == 0
                                     ? "auto (host/chunk_buffers.h)"
                                     : std::to_string(options.chunksInFlight);
    std::printf("vulkan backend: layout %s, chunks in flight %s\n",
                vk::layoutName(backend->layout()), inFlight.c_str());
    return backend;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "modifier/vulkan: not available, its arm is skipped: %s\n", e.what());
    return nullptr;
  }
}

}  // namespace
}  // namespace facemote::bench

int main(int argc, char** argv) {
  using namespace facemote;
  using namespace facemote::bench;
  try {
    const bool quick = takeFlag(argc, argv, "--quick");
    const bool profile = takeFlag(argc, argv, "--profile");
    std::optional<std::uint32_t> workgroup;
    if (auto wg = takeValue(argc, argv, "--workgroup")) workgroup = std::stoul(*wg);
    int w2Frames = quick ? 2000 : 100000;
    if (auto frames = takeValue(argc, argv, "--w2-frames")) w2Frames = std::stoi(*frames);
    double w2Fps = 25.0;
    if (auto fps = takeValue(argc, argv, "--w2-fps")) w2Fps = std::stod(*fps);
    vk::VulkanOptions options;
    options.profile = profile;
    if (workgroup) options.workgroupSize = *workgroup;
    if (auto inFlight = takeValue(argc, argv, "--in-flight")) {
      options.chunksInFlight = static_cast<std::uint32_t>(std::stoul(*inFlight));
    }
    if (auto device = takeValue(argc, argv, "--device")) {
      options.context.deviceIndex = std::stoul(*device);
    }
    if (auto layout = takeValue(argc, argv, "--layout")) {
      const std::optional<vk::DataLayout> named = vk::layoutFromName(*layout);
      if (!named)
        throw std::invalid_argument("--layout " + *layout + ": auto, channel or interleaved");
      options.layout = *named;
    }
    benchmark::Initialize(&argc, argv);
    const vk::Context context(options.context);
    std::printf("device [%u] %s, driver %s %s%s\n", context.info().index,
                context.info().name.c_str(), context.info().driverName.c_str(),
                context.info().driverInfo.c_str(), quick ? " (--quick: tiny sizes)" : "");
    const Model model{defaultTables(), std::nullopt};
    const std::vector<Workload> workloads{
        makeWorkload("W1", realClips(), quick ? 8 : 1000),
        makeWorkload("W2", longClips(quick ? 2 : 16, w2Frames, w2Fps), quick ? 2 : 16)};
    CpuBackend cpu;
    std::unique_ptr<vk::VulkanBackend> vulkan = makeVulkan(options);
    for (const Workload& w : workloads) {
      if (profile) printRouting(w);
      if (vulkan && !checkOnce(*vulkan, w, model)) {
        std::fprintf(stderr,
                     "modifier/vulkan/%s: outputs differ from the CPU reference; not timing\n",
                     w.name.c_str());
        return 1;
      }
    }
    measureCeilings(context, quick);
    if (profile) printArithmeticPeaks(context, quick);
    for (const Workload& w : workloads) {
      registerModifier(cpu, w, model, quick);
      if (vulkan) registerModifier(*vulkan, w, model, quick);
    }
    std::printf("%s (before the benchmarks)\n", loadAverage().c_str());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    std::printf("%s (after)\n", loadAverage().c_str());
    return vulkan ? 0 : kSkipped;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facemote_bench_modifier: %s\n", e.what());
    return 1;
  }
}
