// `facemote sweep CLIPS... -o DIR [--space LIST] [--weight LIST] [--time LIST] [--flow LIST]
//  [--preset NAME ...] [--tables DIR] [--ranges FILE] [--caricature K]
//  [--backend auto|cpu|vulkan] [--device N] [--validate] [--layout auto|channel|interleaved]`:
// every clip under every parameter set, in one batch run, one file per job plus a manifest.
// docs/sweep.md describes the names, the manifest and what happens on a failure.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cli/backend_choice.h"
#include "cli/commands.h"
#include "cli/sweep_manifest.h"
#include "core_cpu/atomic_batch.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/sweep_plan.h"

namespace facemote::cli {
namespace {

namespace fs = std::filesystem;

struct SweepArgs {
  std::vector<std::string> clips;
  std::string output;
  std::array<std::optional<std::string>, 4> lists;  // Effort order
  std::vector<std::string> presets;
  ModelOptions model;
  BackendOptions backend;
};

// Everything a sweep runs, decided and validated before anything is written.
struct SweepPlan {
  std::vector<std::string> paths;     // one per clip
  std::vector<std::string> clipDirs;  // one per clip, relative to DIR
  std::vector<Clip> clips;
  std::vector<Effort> sets;
  std::optional<ParameterNamer> namer;
  std::vector<Job> jobs;  // clip-major: job = clip * sets.size() + set
};

// The product of the lists given, then each preset; presets alone sweep just the presets.
std::vector<Effort> parameterSets(const SweepArgs& args) {
  SweepAxes axes;
  bool anyList = false;
  for (std::size_t p = 0; p < 4; ++p) {
    axes[p] =
        args.lists[p] ? parseValueList(*args.lists[p], kSweepOptions[p]) : std::vector<float>{0.0f};
    anyList = anyList || args.lists[p].has_value();
  }
  std::vector<Effort> sets;
  if (anyList || args.presets.empty()) sets = cartesianProduct(axes);
  for (const std::string& name : args.presets)
    appendDistinct(sets, presetByName(name), "--preset " + name);
  return sets;
}

bool isInside(const fs::path& file, const fs::path& dir) {
  const auto [d, f] = std::mismatch(dir.begin(), dir.end(), file.begin(), file.end());
  return d == dir.end();
}

// DIR is new, or a directory without a manifest (one sweep per directory) and without inputs
// in it (so no output can replace an input).
void checkOutputDirectory(const std::string& dir, const std::vector<std::string>& inputs) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, 0, "exists and is not a directory");
  if (fs::exists(fs::path(dir) / "manifest.jsonl", ec)) {
    throw InputError(dir, 0,
                     "already holds a sweep (manifest.jsonl); give a new or manifest-free "
                     "directory");
  }
  const fs::path root = fs::canonical(dir, ec);
  for (const std::string& input : inputs) {
    std::error_code inputEc;
    const fs::path file = fs::weakly_canonical(input, inputEc);
    if (!ec && !inputEc && isInside(file, root)) {
      throw InputError(input, 0, "is inside the output directory; refusing to sweep into it");
    }
  }
}

SweepPlan makePlan(const SweepArgs& args) {
  SweepPlan plan;
  plan.sets = parameterSets(args);
  plan.namer.emplace(plan.sets);
  plan.paths = expandClipArguments(args.clips);
  if (plan.paths.size() * plan.sets.size() > kMaxSweepJobs) {
    throw InputError("the sweep has more than " + std::to_string(kMaxSweepJobs) + " jobs");
  }
  plan.clipDirs = clipDirectoryNames(plan.paths);
  checkOutputDirectory(args.output, plan.paths);
  for (const std::string& path : plan.paths) plan.clips.push_back(readFap(path));
  plan.jobs.reserve(plan.paths.size() * plan.sets.size());
  for (uint32_t c = 0; c < plan.paths.size(); ++c)
    for (const Effort& e : plan.sets) plan.jobs.push_back({c, e});
  return plan;
}

void createDirectories(const std::string& dir, const SweepPlan& plan) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  for (const std::string& sub : plan.clipDirs) {
    if (!ec) fs::create_directories(fs::path(dir) / sub, ec);
  }
  if (ec) throw InputError(dir, 0, "cannot create the output directories: " + ec.message());
}

int affectedFapCount() {
  const auto& table = fapTable();
  return static_cast<int>(
      std::count_if(table.begin(), table.end(), [](const FapInfo& f) { return f.affected; }));
}

// The sink: writes each output to a temporary as it comes, and every kBatch outputs makes them
// durable together, puts them in place and lists them in the manifest (AtomicBatch: one flush a
// batch instead of two a file; the demo's sweep 1.6x faster). flush() lands the rest.
class OutputWriter {
 public:
  OutputWriter(const std::string& dir, const SweepPlan& plan)
      : dir_(dir), plan_(plan), manifest_((fs::path(dir) / "manifest.jsonl").string()) {}

  void write(std::size_t job, const Clip& out) {
    const std::size_t c = job / plan_.sets.size();
    const Effort& effort = plan_.sets[job % plan_.sets.size()];
    const std::string relative = plan_.clipDirs[c] + "/" + plan_.namer->name(effort) + ".fap";
    const std::string text = formatFap(out);
    batch_.add((fs::path(dir_) / relative).string(), text);
    waiting_.push_back({job, plan_.paths[c], effort, relative, contentHash(text), out.frames});
    if (waiting_.size() >= kBatch) flush();
  }
  // Lands the outputs written since the last flush: durable, in place, listed. If the commit
  // fails, those it put in place are listed and the others removed.
  void flush() {
    const std::vector<ManifestEntry> landing = std::exchange(waiting_, {});
    try {
      batch_.commit();
    } catch (const std::exception&) {
      list(std::span(landing).first(batch_.landed()));
      throw;
    }
    list(landing);
  }
  std::size_t finished() const { return finished_; }
  double samples() const { return samples_; }

 private:
  void list(std::span<const ManifestEntry> entries) {
    for (const ManifestEntry& entry : entries) {
      manifest_.append(entry);
      ++finished_;
      samples_ += static_cast<double>(entry.frames) * kAffected;
    }
  }

  static constexpr std::size_t kBatch = 256;
  const int kAffected = affectedFapCount();
  std::string dir_;
  const SweepPlan& plan_;
  ManifestWriter manifest_;
  AtomicBatch batch_;
  std::vector<ManifestEntry> waiting_;  // written to temporaries, not yet landed
  std::size_t finished_ = 0;
  double samples_ = 0;
};

void runSweep(const SweepArgs& args) {
  std::unique_ptr<Backend> backend = makeBackend(args.backend);
  const Model model = modelFromOptions(args.model);
  const SweepPlan plan = makePlan(args);
  validateJobs(plan.clips, plan.jobs, model);
  createDirectories(args.output, plan);
  OutputWriter writer(args.output, plan);
  const auto start = std::chrono::steady_clock::now();
  try {
    backend->run(plan.clips, plan.jobs, model,
                 [&](std::size_t job, const Clip& out) { writer.write(job, out); });
    writer.flush();
  } catch (const std::exception& e) {
    // The outputs already written land (and are counted) before the failure is reported.
    try {
      writer.flush();
    } catch (const std::exception&) {
      // They stay unlisted and their temporaries are removed; the first error is the one told.
    }
    throw std::runtime_error("sweep stopped: " + std::to_string(writer.finished()) + " of " +
                             std::to_string(plan.jobs.size()) + " jobs finished, listed in " +
                             (fs::path(args.output) / "manifest.jsonl").string() + ": " + e.what());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "sweep: %zu jobs, %.0f samples, %.3f s, %.3g samples/s, backend %s\n",
               plan.jobs.size(), writer.samples(), seconds,
               seconds > 0 ? writer.samples() / seconds : 0.0, backend->name().c_str());
}

}  // namespace

void addSweepCommand(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Every clip under every parameter set, in one batch; one file per job + manifest");
  cmd->add_option("clips", args->clips, "FAP files, or directories of .fap files (not recursive)")
      ->required();
  cmd->add_option("-o,--output", args->output, "Output directory (new, or without a manifest)")
      ->required();
  const std::array<const char*, 4> help{"-1 Indirect .. +1 Direct", "-1 Light .. +1 Strong",
                                        "-1 Sustained .. +1 Quick", "-1 Free .. +1 Bound"};
  for (std::size_t p = 0; p < 4; ++p) {
    cmd->add_option(std::string(kSweepOptions[p]), args->lists[p],
                    std::string("Values a,b,c or start:stop:count; ") + help[p] + "; default 0");
  }
  cmd->add_option("--preset", args->presets,
                  "Add a preset parameter set (repeatable, or a,b): neutral, indirect-sustained, "
                  "direct-strong, free")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->delimiter(',');
  addModelOptions(*cmd, args->model);
  addBackendOptions(*cmd, args->backend);
  cmd->callback([args] { runSweep(*args); });
}

}  // namespace facemote::cli
