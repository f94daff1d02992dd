// The NumPy rows' speed: OutputRows::make (gather the affected values, round them as a FAP file
// does, widen the masks against the input) over W2-shaped jobs, beside a copy of the same output
// values in the same run.
//
//   rows/copy             the floor: each output's values copied whole (memcpy)
//   rows/make/widen       --masks widen (the default): the rows widened against the input
//   rows/make/keep        --masks keep: gathered and rounded only
//   rows/portable/widen   the same two through the portable passes (OutputRows::Path::
//   rows/portable/keep    kPortable); make takes the AVX-512 pass where the CPU has it
//
// Jobs: 4 clips of 100,000 frames read back from formatFap(synthesizeClip) (seeds 100..103, as W2
// reads them), 4 parameter sets each, the outputs computed once by the CPU reference before
// timing. The inputs (108 MB) and outputs (435 MB) are larger than this machine's caches, as in
// a run. vs_copy is make's rate over copy's. It reports, never asserts. Options: every
// --benchmark_* flag.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "core_cpu/dataset_layout.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/mask_widening.h"
#include "core_cpu/modifier.h"
#include "core_cpu/synth.h"
#include "core_cpu/tables.h"

namespace facemote::bench {
namespace {

constexpr int kClips = 4;
constexpr int kSetsPerClip = 4;
constexpr int kFrames = 100000;

struct Jobs {
  std::vector<Clip> inputs;
  std::vector<Clip> outputs;  // job j is of clip j / kSetsPerClip
  std::size_t samples = 0;    // affected values of every output
};

const Jobs& jobs() {
  static const Jobs all = [] {
    Jobs j;
    const Model model{defaultTables(), std::nullopt};
    const Effort sets[kSetsPerClip] = {
        {-1, 0, -1, 0}, {1, 1, 1, 0}, {0.5, -0.5, 0, 1}, {0, 0, 1, -1}};
    for (int c = 0; c < kClips; ++c) {
      const SynthOptions options{
          .seed = 100u + static_cast<unsigned>(c), .frames = kFrames, .symmetric = c % 2 == 0};
      j.inputs.push_back(parseFap(formatFap(synthesizeClip(options)), "synth"));
      const Clip everyFrame = maskEveryAffectedFrame(j.inputs.back());
      for (const Effort& e : sets) j.outputs.push_back(modifyClip(everyFrame, e, model));
    }
    j.samples = j.outputs.size() * kFrames * affectedFaps().size();
    return j;
  }();
  return all;
}

double& copyRate() {
  static double rate = 0;
  return rate;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void make(benchmark::State& state, bool widened, OutputRows::Path path) {
  const Jobs& j = jobs();
  const OutputRows rows(j.inputs, widened, 1, path);
  std::vector<float> made;
  float sum = 0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    for (std::size_t job = 0; job < j.outputs.size(); ++job) {
      rows.make(static_cast<std::uint32_t>(job / kSetsPerClip), j.outputs[job], made);
      sum += made.back();
    }
  }
  const double rate = static_cast<double>(j.samples * state.iterations()) / secondsSince(start);
  benchmark::DoNotOptimize(sum);
  state.counters["samples_per_s"] = rate;
  if (copyRate() > 0) state.counters["vs_copy"] = rate / copyRate();
}

void copy(benchmark::State& state) {
  const Jobs& j = jobs();
  std::vector<float> copied(j.outputs.front().values.size());
  float sum = 0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    for (const Clip& out : j.outputs) {
      std::memcpy(copied.data(), out.values.data(), out.values.size() * sizeof(float));
      sum += copied.back();
    }
  }
  copyRate() = static_cast<double>(j.samples * state.iterations()) / secondsSince(start);
  benchmark::DoNotOptimize(sum);
  state.counters["samples_per_s"] = copyRate();
}

}  // namespace
}  // namespace facemote::bench

int main(int argc, char** argv) {
  using namespace facemote::bench;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  // copy first, so that make's vs_copy has its baseline from the same run.
  benchmark::RegisterBenchmark("rows/copy", copy)->Unit(benchmark::kMillisecond);
  using facemote::OutputRows;
  for (const auto& [name, path] : {std::pair{"make", OutputRows::Path::kFastest},
                                   std::pair{"portable", OutputRows::Path::kPortable}}) {
    for (const bool widened : {true, false}) {
      const std::string full = std::string("rows/") + name + (widened ? "/widen" : "/keep");
      benchmark::RegisterBenchmark(full.c_str(), make, widened, path)
          ->Unit(benchmark::kMillisecond);
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
