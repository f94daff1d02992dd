#pragma once
// What every command that writes a dataset directory (sweep, augment) shares around its job
// runner: --resume, --shard/--shards, --progress, --recursive and --skip-bad, the clips read as
// they say, and the directory prepared for this invocation's part of the run (docs/sweep.md,
// "Resume", "Shards", "Progress", "Corpora").
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/job_runner.h"
#include "cli/progress.h"
#include "core_cpu/clip.h"
#include "core_cpu/directory.h"
#include "core_cpu/fap_dialect.h"
#include "core_cpu/mask_widening.h"
#include "core_cpu/resume.h"
#include "core_cpu/run_identity.h"
#include "core_cpu/shard.h"

namespace facemote::cli {

struct DatasetOptions {
  bool resume = false;
  std::optional<std::string> shard;   // "K/N" or "auto"
  std::optional<std::size_t> shards;  // N, for --shard auto under Kubernetes
  std::string progress = "auto";
  bool recursive = false;
  bool skipBad = false;
  WriteDialect dialect = WriteDialect::kStandard;  // --dialect: how FAP outputs are written
  std::optional<double> fps;                       // --fps: the clips resampled as they are read
  // --threads: the clips are read, the CPU backend's jobs run, and FAP outputs are formatted and
  // written, on this many; 0: all cores (runThreads)
  unsigned threads = 0;
};

// --threads as a count: every core for 0.
unsigned runThreads(const DatasetOptions& options);

// Adds the five options and --dialect, --fps, --threads to `cmd`, filling `options` (which must
// outlive the parse).
void addDatasetOptions(CLI::App& cmd, DatasetOptions& options);

// The clips of a run: the arguments expanded (recursively with --recursive), each with its
// directory name in DIR, read and checked; with --skip-bad, a clip that fails to read or check
// is left out and its reason kept.
struct ClipInputs {
  std::vector<std::string> paths;  // as given or found
  std::vector<std::string> dirs;   // relative to DIR, named before any clip is left out
  std::vector<Clip> clips;
  std::vector<std::string> skipped;  // "FILE:LINE: reason", one per clip left out
};

// Expands the arguments and names the clips' directories (nothing is read yet). `output` is
// not entered by --recursive.
ClipInputs expandClips(std::span<const std::string> arguments, const std::string& output,
                       const DatasetOptions& options);
// Reads every clip (resampled to --fps, checked against --dialect) and runs `check` on it; a
// failure is InputError (exit 2) unless --skip-bad leaves that clip out. Throws InputError when no
// clip is left.
void readClips(ClipInputs& inputs, const DatasetOptions& options,
               const std::function<void(const Clip&, const std::string& path)>& check);
// Moves the clips into `plan` (paths, clipNames, clips); returns the skipped clips' reasons.
std::vector<std::string> takeClips(JobPlan& plan, ClipInputs& inputs);

// How one invocation runs its part of a run: the dataset options (--resume, --shard,
// --progress, --dialect, --fps), --masks, the clips --skip-bad left out, and the run's name in
// refusals ("a sweep").
struct RunRequest {
  const DatasetOptions& dataset;
  std::span<const std::string> skipped;
  std::string what;
  MaskPolicy masks = MaskPolicy::kWiden;
};

// The options besides the model that change what a run writes, for run.json: --dialect (the
// default writes what mpeg4 writes), --fps (null without) and --masks.
nlohmann::ordered_json outputOptions(const RunRequest& request);

// What decides a run's outputs, for run.json: the command, the output format, the jobs (their
// count and a hash of the whole list), the clips' paths, directories and contents, the design
// as the command records it, the model's facts (provenance's "model"), the backend's name and
// `options` (outputOptions). The clips' contents are hashed on `threads` threads.
RunIdentity runIdentity(const JobPlan& plan, const std::string& command, const std::string& format,
                        const nlohmann::ordered_json& design, const nlohmann::ordered_json& model,
                        const std::string& backend, const nlohmann::ordered_json& options,
                        unsigned threads);

// This shard's jobs: a contiguous range balanced by samples (frames x affected FAPs), each run
// of consecutive jobs on one clip a group.
JobRange shardJobs(const Shard& shard, const JobPlan& plan);

// The shard the options name ({0, 1} without --shard). Throws InputError.
Shard shardOf(const DatasetOptions& options);

// Refuses, before anything is written, a directory whose state does not fit the options: a
// manifest of this shard without --resume, a run of another split, a different run (run.json),
// a finished run without --resume. A directory that does not exist yet fits. `what` names the
// run in the refusal ("already holds a sweep"). Returns true when the run is complete and
// --resume was given: there is nothing to do.
bool checkDirectoryState(const std::string& dir, const DatasetOptions& options, const Shard& shard,
                         const RunIdentity& identity, const std::string& what);

// This invocation's part of the run, in a directory just created or checked.
struct PreparedRun {
  std::string manifest;            // the name this shard appends to
  ResumeState resumed;             // what was kept from before
  std::vector<std::size_t> toRun;  // the job indices that run now, ascending
};

// Records run.json, resumes (--resume: for an unsharded run, the temporaries of the run's own
// files go too), and writes DIR/skipped.txt when clips were left out.
PreparedRun prepareRun(const Directory& root, const DatasetOptions& options, const Shard& shard,
                       const RunIdentity& identity, const JobCatalog& catalog,
                       std::span<const std::string> skipped);

// Names the shard in the command's lines ("sweep: shard 1 of 4"), when the run is sharded.
void labelShard(RunHooks& hooks, const Shard& shard);
// Draws `progress` (which must outlive the run) from the run's hooks.
void attachProgress(RunHooks& hooks, ProgressLine& progress);

// Says on stderr what --skip-bad left out (and that `dir`/skipped.txt lists it, unless `dir` is
// "") and what --resume kept, when there is anything.
void reportPreparation(const std::string& label, const std::string& dir,
                       std::span<const std::string> skipped, const PreparedRun& run, bool resumed);

}  // namespace facemote::cli
