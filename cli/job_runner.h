#pragma once
// The job runner that `sweep` and `augment` share: a plan (clips and jobs, decided and checked
// before anything is written) runs on a backend, each output goes to an output sink, and the run
// ends with one summary line or one stop report.
//
//   JobPlan plan = ...;                       // the command's own planning (names, sets, checks)
//   runJobs(plan, *backend, model, [&] { return std::make_unique<FapManifestSink>(...); },
//           hooks);  // RunHooks: the command's name, DIR, a job selection, progress
//
// Steps, in order: validate the clips (named by path) and the jobs; make the sink (it creates the
// outputs' directories; a full disk there is said so); run the selected jobs in one Backend::run,
// handing each output to the sink; check that the backend delivered every selected job exactly
// once (otherwise an internal error, exit 1, and the sink is never completed); complete the
// sink; print "COMMAND: N jobs, S samples, T s, R
// samples/s, backend B" on stderr. On a failure during the run, the sink keeps what it can of the
// finished jobs, and the error says "COMMAND stopped[, the disk holding DIR is full]: F of N
// jobs finished, <sink's keptWhere()>: reason".
//
// Hooks for resume, shards and progress (RunHooks): `select` names the jobs of the plan to run
// (the others are skipped as if absent); the sink always sees plan indices, never indices into
// the selection. `progress` is called on the backend's thread after each output the sink took.
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core_cpu/batch.h"
#include "core_cpu/clip.h"
#include "core_cpu/fap_dialect.h"
#include "core_cpu/modifier.h"

namespace facemote::cli {

// Everything a run computes: the clips (read once), the path and output name of each, and the
// jobs (clip index and parameters), in the order their indices name them.
struct JobPlan {
  std::vector<std::string> paths;      // one per clip: the input path, for messages and manifests
  std::vector<std::string> clipNames;  // one per clip: its output name (a directory name in DIR)
  std::vector<Clip> clips;
  std::vector<Job> jobs;
  WriteDialect dialect = WriteDialect::kStandard;  // how FAP outputs are written (--dialect)
};

// Samples a job makes: frames of its clip x the FAPs the modifier affects (51 of 68). The unit
// of the summary's rate and of balancing shards.
double jobSamples(const JobPlan& plan, std::size_t job);

// Where outputs go (FAP files and a manifest; a NumPy dataset). write() is called once per
// selected job, in any order, one call at a time, from the backend's thread or one of the
// threads it computes or unpacks outputs on (JobSink, core_cpu/batch.h); `out` is valid only
// during the call.
class OutputSink {
 public:
  virtual ~OutputSink() = default;
  // Takes job `job`'s output (a plan index). Throws on an I/O failure.
  virtual void write(std::size_t job, const Clip& out) = 0;
  // After every selected job was written: lands the outputs (durable, in place). Throws on an
  // I/O failure.
  virtual void complete() = 0;
  // After a failure: keeps what can be kept of the finished jobs (the FAP sink lands them; a
  // NumPy dataset, only ever put in place whole, keeps nothing). Throws on an I/O failure.
  virtual void keepFinished() = 0;
  // Jobs landed so far, and their samples.
  virtual std::size_t finished() const = 0;
  virtual double samples() const = 0;
  // Where the finished jobs are, for the stop report: "listed in out/manifest.jsonl".
  virtual std::string keptWhere() const = 0;
};

// Makes the sink once the plan is validated; may create directories and files.
using SinkFactory = std::function<std::unique_ptr<OutputSink>()>;

// Progress after each output: jobs handed to the sink, of the selection's total, and their samples.
using ProgressCallback = std::function<void(std::size_t done, std::size_t total, double samples)>;

struct RunHooks {
  std::string command;    // "sweep", "augment": names the summary line and the stop report
  std::string outputDir;  // DIR, for the stop report
  // The plan's jobs to run (indices, increasing); all of them when absent.
  std::optional<std::vector<std::size_t>> select;
  ProgressCallback progress;  // none when empty
  // Called once when the run ends, before the summary line or the stop report (a progress line
  // erases itself there).
  std::function<void()> ended;
};

// Validates the plan, makes the sink, runs the selected jobs, reports. Throws InputError for an
// invalid clip or job (nothing written), std::runtime_error with the stop report otherwise.
void runJobs(const JobPlan& plan, Backend& backend, const Model& model, const SinkFactory& makeSink,
             const RunHooks& hooks);

}  // namespace facemote::cli
