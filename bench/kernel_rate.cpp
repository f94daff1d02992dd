// The kernel-only rate of a run's jobs, the first ceiling of bench/e2e.sh: CLIPS... read once,
// N parameter sets, one Backend::run (runUnheld with --augment-seed) whose sink discards each
// output after touching it. No formatting, no files. Prints "kernel: J jobs, S samples, T s, R
// samples/s, backend B" (the CLI's summary).
//
//   facemote_bench_kernel_rate [--backend cpu|vulkan] [--threads N] --sets N
//                              [--augment-seed S] CLIPS...
//
// The sets: uniform in [-1, 1]^4 (seeded), or with --augment-seed exactly those of `facemote
// augment --count N --seed S` (the default Sobol design), run as augment runs them under its
// default `--masks widen` (Backend::runUnheld, as on maskEveryAffectedFrame of each clip): the
// same jobs as that command, since a job's cost depends on its values (which elements act, how
// many passes).
// --threads: the CPU backend's threads, every core by default, as `sweep` and `augment` run it.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core_cpu/augment_plan.h"
#include "core_cpu/batch.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/tables.h"
#include "host/vulkan_backend.h"

namespace {

using namespace facemote;

struct Arguments {
  std::string backend = "cpu";
  unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::size_t sets = 0;
  std::optional<std::uint64_t> augmentSeed;
  std::vector<std::string> clips;
};

Arguments parse(int argc, char** argv) {
  Arguments args;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--backend" || arg == "--sets" || arg == "--threads" || arg == "--augment-seed") &&
        i + 1 < argc) {
      const std::string value = argv[++i];
      if (arg == "--backend")
        args.backend = value;
      else if (arg == "--threads")
        args.threads = static_cast<unsigned>(std::clamp(std::stoul(value), 1ul, 1024ul));
      else if (arg == "--augment-seed")
        args.augmentSeed = parseDesignSeed(value, "--augment-seed");
      else
        args.sets = std::stoul(value);
    } else {
      args.clips.push_back(arg);
    }
  }
  if (args.sets == 0 || args.sets > 10'000'000 || args.clips.empty())
    throw std::invalid_argument("usage: --backend cpu|vulkan --sets N (1 to 10^7) CLIPS...");
  return args;
}

// `sets` seeded sets uniform in [-1, 1]^4, each over every clip (set-major).
std::vector<Job> uniformSetJobs(std::size_t sets, std::size_t clips) {
  std::mt19937_64 rng(2002);
  std::uniform_real_distribution<float> value(-1, 1);
  std::vector<Job> jobs;
  for (std::size_t s = 0; s < sets; ++s) {
    const Effort effort{value(rng), value(rng), value(rng), value(rng)};
    for (std::uint32_t c = 0; c < clips; ++c) jobs.push_back({c, effort});
  }
  return jobs;
}

// The jobs of `facemote augment --count sets --seed S` over `clips` clips (their names do not
// matter for a shared design).
std::vector<Job> augmentSetJobs(const Arguments& args, std::size_t clips) {
  Design design;
  design.count = args.sets;
  design.seed = *args.augmentSeed;
  const std::vector<std::string> names(clips);
  return augmentJobs(design, names, false);
}

std::unique_ptr<Backend> makeBackend(const std::string& name, unsigned threads) {
  if (name == "cpu") return std::make_unique<CpuBackend>(threads);
  if (name == "vulkan") return std::make_unique<vk::VulkanBackend>();
  throw std::invalid_argument("--backend " + name + ": cpu or vulkan");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments args = parse(argc, argv);
    std::vector<Clip> clips;
    for (const std::string& path : args.clips) {
      clips.push_back(readFap(path));
    }
    const std::vector<Job> jobs = args.augmentSeed ? augmentSetJobs(args, clips.size())
                                                   : uniformSetJobs(args.sets, clips.size());
    double samples = 0;
    const std::size_t affected = affectedFaps().size();
    for (const Job& job : jobs)
      samples += static_cast<double>(clips[job.clip].frames) * static_cast<double>(affected);
    const std::unique_ptr<Backend> backend = makeBackend(args.backend, args.threads);
    const Model model{defaultTables(), std::nullopt};
    float touched = 0;
    const auto start = std::chrono::steady_clock::now();
    const JobSink sink = [&](std::size_t, const Clip& out) {
      touched += out.values.front() + out.values.back();
    };
    if (args.augmentSeed) {
      backend->runUnheld(clips, jobs, model, sink);
    } else {
      backend->run(clips, jobs, model, sink);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("kernel: %zu jobs, %.0f samples, %.3f s, %.3g samples/s, backend %s%s\n",
                jobs.size(), samples, seconds, samples / seconds, backend->name().c_str(),
                touched == 12345.678f ? " " : "");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facemote_bench_kernel_rate: %s\n", e.what());
    return 1;
  }
}
