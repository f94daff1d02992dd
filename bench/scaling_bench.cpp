// How the cost grows with the work, on both backends: jobs from 10 to 10^6 (100 frames each) and
// frames from 100 to 10^6 (10 jobs), one synthesized clip a point, the same mix of sets, each point
// the best of 3 runs (1 above 10^6 job-frames) of one Backend::run on a warm backend; and the
// Vulkan backend's fixed costs apart: the instance and device (a vk::Context), the backend on it
// (its pipelines), and a first run's extra time over a warm one (first allocation).
// scripts/plot_scaling.py fits time = fixed + samples x per-sample to the runs and draws
// docs/img/scaling.png.
//
//   facemote_bench_scaling [--csv PATH] [--max-job-frames N] [--cpu-max-job-frames N]
//                          [--device N] [--validate] [--quick]
//
// The CSV (default scaling.csv): kind,backend,sweep,jobs,frames,samples,seconds; kind is `run` or
// `fixed` (sweep then names the cost: context, backend, first_run). Points above
// --max-job-frames (10^8) are skipped, on the CPU above --cpu-max-job-frames (10^7: its cost is
// linear, and 10^8 would take minutes). Every point up to 10^5 job-frames is checked: each Vulkan
// output within 1 count of the CPU reference's. --validate: validation layers on, any message
// fails the run; --quick (bench.scaling_smoke): jobs 10, 100 and frames 100, 1,000, one run each.
// It reports, never asserts a time. Exit 0; 1 on a mismatch, a validation message or an error.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench_common.h"
#include "bench/ceiling.h"
#include "core_cpu/batch.h"
#include "core_cpu/synth.h"
#include "core_cpu/tables.h"
#include "host/vk/context.h"
#include "host/vk/validation_log.h"
#include "host/vulkan_backend.h"

namespace facemote::bench {
namespace {

struct Options {
  std::string csv = "scaling.csv";
  double maxJobFrames = 1e8;
  double cpuMaxJobFrames = 1e7;
  bool quick = false;
  vk::VulkanOptions vulkan;
};

// A point of a sweep: `jobs` parameter sets over one clip of `frames` frames.
struct Point {
  const char* sweep;
  int jobs;
  int frames;
};

std::vector<Point> points(bool quick) {
  std::vector<Point> out;
  for (int jobs :
       quick ? std::vector<int>{10, 100} : std::vector<int>{10, 100, 1000, 10000, 100000, 1000000})
    out.push_back({"jobs", jobs, 100});
  for (int frames : quick ? std::vector<int>{1000} : std::vector<int>{1000, 10000, 100000, 1000000})
    out.push_back({"frames", 10, frames});
  return out;
}

double seconds(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double bestOf(int repeats, const std::function<void()>& work) {
  double best = INFINITY;
  for (int r = 0; r < repeats; ++r) best = std::min(best, seconds(work));
  return best;
}

// The CSV, written as rows arrive and echoed to stdout.
class Table {
 public:
  explicit Table(const std::string& path) : out_(path) {
    if (!out_) throw std::runtime_error(path + ": cannot write");
    row("kind", "backend", "sweep", "jobs", "frames", "samples", "seconds");
  }
  void add(const char* kind, const std::string& backend, const char* sweep, double jobs,
           double frames, double samples, double s) {
    char line[256];
    std::snprintf(line, sizeof line, "%s,%s,%s,%.0f,%.0f,%.0f,%.6g", kind, backend.c_str(), sweep,
                  jobs, frames, samples, s);
    out_ << line << '\n';
    std::printf("%s\n", line);
    std::fflush(stdout);
  }

 private:
  void row(const char* a, const char* b, const char* c, const char* d, const char* e, const char* f,
           const char* g) {
    out_ << a << ',' << b << ',' << c << ',' << d << ',' << e << ',' << f << ',' << g << '\n';
  }
  std::ofstream out_;
};

struct Work {
  std::vector<Clip> clips;
  std::vector<Job> jobs;
};

// Every point runs the same mix: the ten seeded mixed sets that follow the presets in
// parameterSets, cycled (jobs are multiples of 10), so that only the amount of work changes.
Work makeWork(const Point& p) {
  constexpr std::size_t kMix = 10, kSpecial = 6;  // the presets, full Sustained, full Quick
  const std::vector<Effort> all = parameterSets(kSpecial + kMix, 2002);
  const std::vector<Effort> mix(all.begin() + kSpecial, all.end());
  Work w;
  w.clips.push_back(synthesizeClip({static_cast<std::uint64_t>(p.frames), p.frames, 25.0, true}));
  for (int j = 0; j < p.jobs; ++j) w.jobs.push_back({0, mix[static_cast<std::size_t>(j) % kMix]});
  return w;
}

void runOnce(Backend& backend, const Work& w, const Model& model) {
  float touched = 0;
  backend.run(w.clips, w.jobs, model, [&](std::size_t, const Clip& out) {
    touched += out.values.front() + out.values.back();
  });
  asm volatile("" : : "r"(touched));
}

// Every Vulkan output of `w` within 1 count of the CPU reference's; throws otherwise.
void check(Backend& vulkan, const Work& w, const Model& model) {
  std::vector<Clip> reference(w.jobs.size());
  CpuBackend cpu;
  cpu.run(w.clips, w.jobs, model, [&](std::size_t j, const Clip& out) { reference[j] = out; });
  double worst = 0;
  vulkan.run(w.clips, w.jobs, model, [&](std::size_t j, const Clip& out) {
    worst = std::max(worst, worstCountError(reference[j], out, j));
  });
  if (worst > 1)
    throw std::runtime_error("Vulkan outputs differ from the CPU reference by " +
                             std::to_string(worst) + " counts");
}

// Throws when validation recorded anything in `log` (null: validation off).
void requireClean(const std::shared_ptr<vk::ValidationLog>& log, const char* what) {
  if (!log || log->count() == 0) return;
  for (const std::string& m : log->messages()) std::fprintf(stderr, "validation: %s\n", m.c_str());
  throw std::runtime_error(std::string("validation messages during ") + what);
}

// The one-time costs of the Vulkan backend, best of 3 each: a Context (instance and device), a
// backend on it (pipelines, its engine), and a fresh backend's first run over a warm one's.
void fixedCosts(Table& table, const Options& o, const Model& model) {
  table.add("fixed", "vulkan", "context", 0, 0, 0, bestOf(3, [&] {
              std::shared_ptr<vk::ValidationLog> log;
              {
                const vk::Context context(o.vulkan.context);
                log = context.validationLog();
              }
              requireClean(log, "the context's creation");
            }));
  const vk::Context context(o.vulkan.context);
  table.add("fixed", "vulkan", "backend", 0, 0, 0,
            bestOf(3, [&] { const vk::VulkanBackend backend(context, o.vulkan); }));
  const Work small = makeWork({"jobs", 10, 100});
  double extra = INFINITY;
  for (int r = 0; r < 3; ++r) {
    vk::VulkanBackend backend(context, o.vulkan);
    const double first = seconds([&] { runOnce(backend, small, model); });
    extra = std::min(extra, first - bestOf(3, [&] { runOnce(backend, small, model); }));
  }
  table.add("fixed", "vulkan", "first_run", 10, 100, 10.0 * 100 * affectedFaps(), extra);
  requireClean(context.validationLog(), "the fixed costs");
}

// Every point on both backends (the CPU's up to its cap), checked where small.
void sweep(Table& table, const Options& o, const Model& model) {
  const vk::Context context(o.vulkan.context);
  vk::VulkanBackend vulkan(context, o.vulkan);
  CpuBackend cpu;
  for (const Point& p : points(o.quick)) {
    const double jobFrames = static_cast<double>(p.jobs) * p.frames;
    if (jobFrames > o.maxJobFrames) continue;
    const Work w = makeWork(p);
    if (jobFrames <= 1e5) check(vulkan, w, model);
    const int repeats = o.quick || jobFrames > 1e6 ? 1 : 3;
    const double samples = jobFrames * affectedFaps();
    for (Backend* backend : {static_cast<Backend*>(&cpu), static_cast<Backend*>(&vulkan)}) {
      if (backend == &cpu && jobFrames > o.cpuMaxJobFrames) continue;
      const double s = bestOf(repeats, [&] { runOnce(*backend, w, model); });
      table.add("run", backend->name(), p.sweep, p.jobs, p.frames, samples, s);
    }
  }
  requireClean(context.validationLog(), "the sweep");
}

Options parseOptions(int& argc, char** argv) {
  Options o;
  o.quick = takeFlag(argc, argv, "--quick");
  o.vulkan.context.validation = takeFlag(argc, argv, "--validate");
  if (auto v = takeValue(argc, argv, "--csv")) o.csv = *v;
  if (auto v = takeValue(argc, argv, "--max-job-frames")) o.maxJobFrames = std::stod(*v);
  if (auto v = takeValue(argc, argv, "--cpu-max-job-frames")) o.cpuMaxJobFrames = std::stod(*v);
  if (auto v = takeValue(argc, argv, "--device"))
    o.vulkan.context.deviceIndex = static_cast<std::uint32_t>(std::stoul(*v));
  if (argc > 1) throw std::invalid_argument(std::string("unknown argument ") + argv[1]);
  return o;
}

}  // namespace
}  // namespace facemote::bench

int main(int argc, char** argv) {
  using namespace facemote::bench;
  try {
    const Options o = parseOptions(argc, argv);
    const facemote::Model model{facemote::defaultTables(), std::nullopt};
    std::printf("# %s (before)\n", loadAverage().c_str());
    Table table(o.csv);
    fixedCosts(table, o, model);
    sweep(table, o, model);
    std::printf("# %s (after); wrote %s\n", loadAverage().c_str(), o.csv.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facemote_bench_scaling: %s\n", e.what());
    return 1;
  }
  return 0;
}
