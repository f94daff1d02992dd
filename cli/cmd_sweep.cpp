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
#include "cli/output_options.h"
#include "cli/parameter_options.h"
#include "cli/sweep_manifest.h"
#include "core_cpu/append_file.h"
#include "core_cpu/atomic_batch.h"
#include "core_cpu/directory.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/output_guard.h"
#include "core_cpu/sweep_plan.h"
#include "core_cpu/text_format.h"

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
  WriteDialect dialect = WriteDialect::kStandard;
  std::optional<double> fps;  // --fps: resample first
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

// DIR is new, or a directory without a manifest (one sweep per directory), without inputs in it
// (so no output can replace an input) and without links where the clip directories go.
void checkOutputs(const SweepArgs& args, const SweepPlan& plan) {
  std::vector<std::string> inputs = plan.paths;
  for (std::string& file : modelFiles(args.model)) inputs.push_back(std::move(file));
  checkOutputDirectory(args.output, inputs, plan.clipDirs);
  std::error_code ec;
  if (fs::exists(fs::symlink_status(fs::path(args.output) / "manifest.jsonl", ec))) {
    throw InputError(args.output, 0,
                     "already holds a sweep (manifest.jsonl); give a new or manifest-free "
                     "directory");
  }
}

SweepPlan makePlan(const SweepArgs& args) {
  SweepPlan plan;
  plan.sets = parameterSets(args.lists, args.presets);
  plan.namer.emplace(plan.sets);
  plan.paths = expandClipArguments(args.clips);
  if (plan.paths.size() * plan.sets.size() > kMaxSweepJobs) {
    throw InputError("the sweep has more than " + std::to_string(kMaxSweepJobs) + " jobs");
  }
  plan.clipDirs = clipDirectoryNames(plan.paths);
  checkOutputs(args, plan);
  for (const std::string& path : plan.paths) {
    plan.clips.push_back(readClipAt(path, args.fps));
    checkDialect(plan.clips.back(), args.dialect, path);
  }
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

// The sink: writes each output to a temporary as it comes, and every kBatch outputs makes them
// durable together, puts them in place and lists them in the manifest (AtomicBatch: one flush a
// batch instead of two a file; the demo's sweep 1.6x faster). flush() lands the rest. The
// manifest lists exactly the outputs in place: its lines for a batch go in with one write, into
// space reserved as each output was written, and if that write fails anyway the batch's outputs
// are removed (docs/sweep.md, "Faults").
class OutputWriter {
 public:
  // Creates DIR, its clip directories and the manifest; throws IoError or InputError.
  OutputWriter(const std::string& dir, const SweepPlan& plan, WriteDialect dialect)
      : plan_(plan),
        formatter_(dialect),
        root_(createDirectories(dir, plan)),
        manifest_(AppendFile::create(root_, "manifest.jsonl")),
        batch_(root_) {}

  void write(std::size_t job, const Clip& out) {
    const std::size_t c = job / plan_.sets.size();
    const Effort& effort = plan_.sets[job % plan_.sets.size()];
    const std::string relative = plan_.clipDirs[c] + "/" + plan_.namer->name(effort) + ".fap";
    const std::string text = formatter_.format(out, plan_.paths[c]);
    std::string line =
        manifestLine({job, plan_.paths[c], effort, relative, contentHash(text), out.frames});
    manifest_.reserve(line.size());  // the line will fit, however full the disk gets
    batch_.add(relative, text);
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
  }

  static constexpr std::size_t kBatch = 256;
  const int kAffected = affectedFapCount();
  const SweepPlan& plan_;
  FapFormatter formatter_;
  Directory root_;
  AppendFile manifest_;
  AtomicBatch batch_;
  std::vector<Waiting> waiting_;  // written to temporaries, not yet landed
  std::size_t finished_ = 0;
  double samples_ = 0;
};

// The error of a sweep that stopped: whether the disk is full, how many jobs are listed where,
// and what stopped it.
[[noreturn]] void reportStop(const std::string& reason, bool diskFull, const SweepArgs& args,
                             std::size_t finished, std::size_t jobs) {
  throw std::runtime_error(
      "sweep stopped" + (diskFull ? ", the disk holding " + args.output + " is full" : "") + ": " +
      std::to_string(finished) + " of " + countText(jobs, "job") + " finished, listed in " +
      (fs::path(args.output) / "manifest.jsonl").string() + ": " + reason);
}

void runSweep(const SweepArgs& args) {
  std::unique_ptr<Backend> backend = makeBackend(args.backend);
  const Model model = modelFromOptions(args.model);
  const SweepPlan plan = makePlan(args);
  // validateJobs checks the clips too, but names them by index.
  for (std::size_t c = 0; c < plan.clips.size(); ++c)
    validateClip(plan.clips[c], model, plan.paths[c]);
  validateJobs(plan.clips, plan.jobs, model);
  std::optional<OutputWriter> writer;
  try {
    writer.emplace(args.output, plan, args.dialect);
  } catch (const IoError& e) {
    if (!e.diskFull()) throw;
    throw std::runtime_error("the disk holding " + args.output + " is full: " + e.what());
  }
  const auto start = std::chrono::steady_clock::now();
  try {
    backend->run(plan.clips, plan.jobs, model,
                 [&](std::size_t job, const Clip& out) { writer->write(job, out); });
    writer->flush();
  } catch (const std::exception& e) {
    // The outputs already written land (and are counted) before the failure is reported.
    std::string reason = e.what();
    bool diskFull = isDiskFull(e);
    try {
      writer->flush();
    } catch (const std::exception& landing) {
      reason += "; then " + std::string(landing.what());
      diskFull = diskFull || isDiskFull(landing);
    }
    reportStop(reason, diskFull, args, writer->finished(), plan.jobs.size());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "sweep: %s, %.0f samples, %.3f s, %.3g samples/s, backend %s\n",
               countText(plan.jobs.size(), "job").c_str(), writer->samples(), seconds,
               seconds > 0 ? writer->samples() / seconds : 0.0, backend->name().c_str());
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
  addParameterListOptions(*cmd, args->lists, args->presets);
  addModelOptions(*cmd, args->model);
  addBackendOptions(*cmd, args->backend);
  addDialectOption(*cmd, args->dialect);
  addFpsOption(*cmd, args->fps);
  cmd->callback([args] { runSweep(*args); });
}

}  // namespace facemote::cli
