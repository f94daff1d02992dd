// `facemote sweep CLIPS... -o DIR [--space LIST] [--weight LIST] [--time LIST] [--flow LIST]
//  [--preset NAME ...] [--tables DIR] [--ranges FILE] [--caricature K]
//  [--backend auto|cpu|vulkan] [--device N] [--validate] [--layout auto|channel|interleaved]
//  [--resume] [--shard K/N|auto] [--shards N] [--progress auto|always|never] [--recursive]
//  [--skip-bad]`: every clip under every parameter set, in one batch run, one file per job plus
// a manifest. docs/sweep.md describes the names, the manifest, what happens on a failure, and
// resuming, sharding and corpora (cli/dataset_run.h).
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "append_file.h"
#include "atomic_batch.h"
#include "backend_choice.h"
#include "cli/dataset_run.h"
#include "cli/progress.h"
#include "commands.h"
#include "core_cpu/dataset_dir.h"
#include "directory.h"
#include "error.h"
#include "fap_io.h"
#include "output_guard.h"
#include "sweep_manifest.h"
#include "sweep_plan.h"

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
  DatasetOptions dataset;
};

// Everything a sweep runs, decided and validated before anything is written.
struct SweepPlan {
  std::vector<std::string> paths;     // one per clip
  std::vector<std::string> clipDirs;  // one per clip, relative to DIR
  std::vector<Clip> clips;
  std::vector<std::string> skipped;  // --skip-bad's reasons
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

// DIR holds no inputs (so no output can replace an input) and no links where the clip
// directories go; whether it may hold a run already is checkDirectoryState's.
void checkOutputs(const SweepArgs& args, const ClipInputs& inputs) {
  std::vector<std::string> files = inputs.paths;
  for (std::string& file : modelFiles(args.model)) files.push_back(std::move(file));
  checkOutputDirectory(args.output, files, inputs.dirs);
}

SweepPlan makePlan(const SweepArgs& args, const Model& model) {
  SweepPlan plan;
  plan.sets = parameterSets(args);
  plan.namer.emplace(plan.sets);
  ClipInputs inputs = expandClips(args.clips, args.output, args.dataset);
  if (inputs.paths.size() * plan.sets.size() > kMaxSweepJobs) {
    throw InputError("the sweep has more than " + std::to_string(kMaxSweepJobs) + " jobs");
  }
  checkOutputs(args, inputs);
  readClips(inputs, args.dataset,
            [&](const Clip& clip, const std::string& path) { validateClip(clip, model, path); });
  plan.paths = std::move(inputs.paths);
  plan.clipDirs = std::move(inputs.dirs);
  plan.clips = std::move(inputs.clips);
  plan.skipped = std::move(inputs.skipped);
  plan.jobs.reserve(plan.paths.size() * plan.sets.size());
  for (uint32_t c = 0; c < plan.paths.size(); ++c)
    for (const Effort& e : plan.sets) plan.jobs.push_back({c, e});
  return plan;
}

// DIR (with its parents) and a directory per clip in it, made without following links below
// DIR. A full disk is an IoError (exit 1, said so); any other failure is the user's (exit 2).
Directory createDirectories(const std::string& dir, const SweepPlan& plan) {
  try {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw IoError(dir, "cannot create the directory", ec.value());
    Directory root = Directory::open(dir);
    for (const std::string& sub : plan.clipDirs) root.sub(sub, true);
    return root;
  } catch (const IoError& e) {
    if (e.diskFull()) throw;
    throw InputError(std::string("cannot create the output directories: ") + e.what());
  }
}

int affectedFapCount() {
  const auto& table = fapTable();
  return static_cast<int>(
      std::count_if(table.begin(), table.end(), [](const FapInfo& f) { return f.affected; }));
}

// Job `job`'s output, relative to DIR, and its manifest line when its output hashes to `hash`.
std::string outputOf(const SweepPlan& plan, std::size_t job) {
  const Effort& effort = plan.sets[job % plan.sets.size()];
  return plan.clipDirs[job / plan.sets.size()] + "/" + plan.namer->name(effort) + ".fap";
}
std::string lineOf(const SweepPlan& plan, std::size_t job, const std::string& hash) {
  const std::size_t c = job / plan.sets.size();
  return manifestLine({job, plan.paths[c], plan.sets[job % plan.sets.size()], outputOf(plan, job),
                       hash, plan.clips[c].frames});
}

// The sink: writes each output to a temporary as it comes, and every kBatch outputs makes them
// durable together, puts them in place and lists them in the manifest (AtomicBatch: one flush a
// batch instead of two a file; the demo's sweep 1.6x faster). flush() lands the rest. The
// manifest lists exactly the outputs in place: its lines for a batch go in with one write, into
// space reserved as each output was written, and if that write fails anyway the batch's outputs
// are removed (docs/sweep.md, "Faults").
class OutputWriter {
 public:
  // Writes into `root` (its clip directories made), appending to `manifest`; `progress` is told
  // of each batch that lands. All must outlive the writer.
  OutputWriter(const Directory& root, const SweepPlan& plan, AppendFile& manifest,
               ProgressLine& progress)
      : plan_(plan), root_(root), manifest_(manifest), batch_(root_), progress_(progress) {}

  // Job `job` of the plan (not of the jobs this invocation runs).
  void write(std::size_t job, const Clip& out) {
    const std::string text = formatFap(out);
    std::string line = lineOf(plan_, job, contentHash(text));
    manifest_.reserve(line.size());  // the line will fit, however full the disk gets
    batch_.add(outputOf(plan_, job), text);
    waiting_.push_back({std::move(line), out.frames});
    if (waiting_.size() >= kBatch) flush();
  }
  // Lands the outputs written since the last flush: durable, in place, listed. If the commit
  // fails, those it put in place are listed and the others removed.
  void flush() {
    const std::vector<Waiting> landing = std::exchange(waiting_, {});
    try {
      batch_.commit();
    } catch (const std::exception& e) {
      try {
        list(std::span(landing).first(batch_.landed()));
      } catch (const IoError& listing) {
        throw listing.after(e);
      }
      throw;
    }
    list(landing);
  }
  std::size_t finished() const { return finished_; }
  double samples() const { return samples_; }

 private:
  struct Waiting {
    std::string line;  // its manifest line
    int frames;
  };

  // Appends the lines of the outputs the batch just put in place, in one write; if that fails,
  // the manifest is as before and those outputs are removed.
  void list(std::span<const Waiting> entries) {
    std::string lines;
    for (const Waiting& entry : entries) lines += entry.line;
    try {
      manifest_.append(lines);
    } catch (const IoError&) {
      batch_.removeLanded();
      throw;
    }
    for (const Waiting& entry : entries) samples_ += static_cast<double>(entry.frames) * kAffected;
    finished_ += entries.size();
    progress_.update(finished_, samples_);
  }

  static constexpr std::size_t kBatch = 256;
  const int kAffected = affectedFapCount();
  const SweepPlan& plan_;
  const Directory& root_;
  AppendFile& manifest_;
  AtomicBatch batch_;
  ProgressLine& progress_;
  std::vector<Waiting> waiting_;  // written to temporaries, not yet landed
  std::size_t finished_ = 0;
  double samples_ = 0;
};

// The error of a sweep that stopped: whether the disk is full, how many jobs are listed where,
// and what stopped it.
[[noreturn]] void reportStop(const std::string& reason, bool diskFull, const SweepArgs& args,
                             std::size_t finished, std::size_t jobs, const std::string& manifest) {
  throw std::runtime_error(
      "sweep stopped" + (diskFull ? ", the disk holding " + args.output + " is full" : "") + ": " +
      std::to_string(finished) + " of " + std::to_string(jobs) + " jobs finished, listed in " +
      (fs::path(args.output) / manifest).string() + ": " + reason);
}

// What decides the sweep's outputs, for run.json: a resume or another shard must be this run.
RunIdentity sweepIdentity(const SweepArgs& args, const SweepPlan& plan, const Backend& backend) {
  std::vector<std::string> contents;
  for (const Clip& clip : plan.clips) contents.push_back(contentHash(formatFap(clip)));
  std::vector<std::string> modelContents;
  for (const std::string& file : modelFiles(args.model)) {
    std::ifstream in(file, std::ios::binary);
    modelContents.push_back(file + " " +
                            contentHash(std::string(std::istreambuf_iterator<char>(in), {})));
  }
  const std::string setBytes(reinterpret_cast<const char*>(plan.sets.data()),
                             plan.sets.size() * sizeof(Effort));
  return RunIdentity{{"command", "sweep"},
                     {"jobs", plan.jobs.size()},
                     {"clips", plan.paths},
                     {"clip_dirs", plan.clipDirs},
                     {"clip_contents", contents},
                     {"sets", std::to_string(plan.sets.size()) + " sets " + contentHash(setBytes)},
                     {"model_files", modelContents},
                     {"caricature", args.model.caricature.value_or(1.0)},
                     {"backend", backend.name()}};
}

// This shard's range, balanced by samples (frames x affected FAPs) over clips of any length.
JobRange shardJobs(const Shard& shard, const SweepPlan& plan) {
  std::vector<JobGroup> groups;
  for (const Clip& clip : plan.clips) {
    groups.push_back({plan.sets.size(), static_cast<std::uint64_t>(clip.frames) * 51});
  }
  return shardRange(shard, groups);
}

// Makes DIR and its clip directories, records the run and resumes it: what runs now.
PreparedRun prepareDirectory(const SweepArgs& args, const SweepPlan& plan, const Shard& shard,
                             const RunIdentity& identity, std::optional<Directory>& root) {
  const JobCatalog catalog{
      plan.jobs.size(), shardJobs(shard, plan),
      [&](std::size_t job) { return outputOf(plan, job); },
      [&](std::size_t job, const std::string& hash) { return lineOf(plan, job, hash); }};
  try {
    root.emplace(createDirectories(args.output, plan));
    return prepareRun(*root, args.dataset, shard, identity, catalog, plan.skipped);
  } catch (const IoError& e) {
    if (!e.diskFull()) throw;
    throw std::runtime_error("the disk holding " + args.output + " is full: " + e.what());
  }
}

// Runs the jobs `prepared` selects; a failure lands what finished and reports the stop.
void runSelected(const SweepArgs& args, const SweepPlan& plan, Backend& backend, const Model& model,
                 PreparedRun& prepared, const Directory& root, const std::string& label) {
  std::vector<Job> jobs;
  jobs.reserve(prepared.toRun.size());
  for (std::size_t job : prepared.toRun) jobs.push_back(plan.jobs[job]);
  ProgressLine progress(parseProgressMode(args.dataset.progress), label, jobs.size());
  OutputWriter writer(root, plan, *prepared.appender, progress);
  const auto start = std::chrono::steady_clock::now();
  try {
    backend.run(plan.clips, jobs, model, [&](std::size_t selected, const Clip& out) {
      writer.write(prepared.toRun[selected], out);
    });
    writer.flush();
  } catch (const std::exception& e) {
    // The outputs already written land (and are counted) before the failure is reported.
    std::string reason = e.what();
    bool diskFull = isDiskFull(e);
    try {
      writer.flush();
    } catch (const std::exception& landing) {
      reason += "; then " + std::string(landing.what());
      diskFull = diskFull || isDiskFull(landing);
    }
    progress.finish();
    reportStop(reason, diskFull, args, writer.finished(), jobs.size(), prepared.manifest);
  }
  progress.finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "%s: %zu jobs, %.0f samples, %.3f s, %.3g samples/s, backend %s\n",
               label.c_str(), jobs.size(), writer.samples(), seconds,
               seconds > 0 ? writer.samples() / seconds : 0.0, backend.name().c_str());
}

void runSweep(const SweepArgs& args) {
  std::unique_ptr<Backend> backend = makeBackend(args.backend);
  const Model model = modelFromOptions(args.model);
  const Shard shard = shardOf(args.dataset);
  parseProgressMode(args.dataset.progress);  // refused before any work
  const SweepPlan plan = makePlan(args, model);
  const RunIdentity identity = sweepIdentity(args, plan, *backend);
  if (checkDirectoryState(args.output, args.dataset, shard, identity)) {
    std::fprintf(stderr, "sweep: the run in %s is complete; nothing to do\n", args.output.c_str());
    return;
  }
  validateJobs(plan.clips, plan.jobs, model);
  std::optional<Directory> root;
  PreparedRun prepared = prepareDirectory(args, plan, shard, identity, root);
  const std::string label = shard.count == 1 ? "sweep"
                                             : "sweep: shard " + std::to_string(shard.index) +
                                                   " of " + std::to_string(shard.count);
  reportPreparation("sweep", args.output, plan.skipped, prepared, args.dataset.resume);
  runSelected(args, plan, *backend, model, prepared, *root, label);
  if (shard.count == 1) markComplete(*root, plan.jobs.size());
}

}  // namespace

void addSweepCommand(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Every clip under every parameter set, in one batch; one file per job + manifest");
  cmd->add_option("clips", args->clips,
                  "FAP files, or directories of .fap files (at any depth with --recursive)")
      ->required();
  cmd->add_option("-o,--output", args->output,
                  "Output directory (new, or one this run started: --resume, --shard)")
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
  addDatasetOptions(*cmd, args->dataset);
  cmd->callback([args] { runSweep(*args); });
}

}  // namespace facemote::cli
