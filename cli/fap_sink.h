#pragma once
// The FAP output format of `sweep` and `augment`: one FAP file per job in DIR/<clip>/, and
// DIR/manifest.jsonl listing each output that is complete on disk (docs/sweep.md).
#include <array>
#include <cstddef>
#include <exception>
#include <functional>
#include <future>
#include <mutex>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "cli/job_runner.h"
#include "cli/ordered_pool.h"
#include "cli/output_options.h"
#include "core_cpu/append_file.h"
#include "core_cpu/atomic_batch.h"
#include "core_cpu/directory.h"

namespace facemote::cli {

// Refuses, before anything is written, a DIR that holds any of `inputs`, has a link where a
// clip's directory goes, or where provenance.json is not a regular file. Throws InputError.
// Whether DIR may hold a run already (one run per directory, but --resume and other shards) is
// checkDirectoryState's (cli/dataset_run.h).
void checkFapOutputs(const std::string& dir, std::span<const std::string> inputs,
                     std::span<const std::string> clipDirs);

// DIR (with its parents) and each of `subdirs` in it, made without following links below DIR.
// Throws IoError for a full disk (exit 1, said so), InputError for any other failure.
Directory createOutputDirectories(const std::string& dir, std::span<const std::string> subdirs);

// A job's output file, relative to DIR ("beg/s+0.00_w+0.00_t+0.00_f+0.00.fap").
using OutputNamer = std::function<std::string(std::size_t job)>;

// The manifest line of job `job` of `plan` whose output `name` gives and hashes to `hash`, as
// the sink writes it (and a resume expects it).
std::string fapManifestLine(const JobPlan& plan, const OutputNamer& name,
                            const std::string& backend, std::size_t job, const std::string& hash);

// Writes each output to a temporary as it comes, and every kBatch outputs makes them durable
// together, puts them in place and lists them in the manifest (AtomicBatch: one flush a batch
// instead of two a file; the demo's sweep 1.6x faster). The manifest lists exactly the outputs
// in place: its lines for a batch go in with one write, into space reserved as each output was
// written, and if that write fails anyway the batch's outputs are removed (docs/sweep.md,
// "Faults").
//
// With `threads` > 1, that many workers format, hash and write the temporaries (most of a
// run's time) while the backend's thread lands them in the order they were handed over: the
// manifest, the batches and every failure are those of a one-thread run. A full batch then
// lands (its syncfs, links, directory syncs and manifest lines) on a thread of its own while
// the next one fills, one batch at a time: the run no longer stops computing while the disk
// syncs. A landing's failure comes out of the sink at the next batch, before any later
// failure, and discards what came after it, as if the batch had failed in place. At most 4 x
// threads outputs (and about kFramesInFlight frames) wait for a worker or for landing, so memory
// stays bounded (4, not 2: the pool wakes a worker for 4 waiting outputs). `threads` = 1 does it
// all on the backend's thread.
//
// The sink keeps of each output only its values (an output differs from its input in nothing
// else: modifyClip), copied into a buffer it reuses, and formats them against the input
// (FapFormatter::formatOutput). With `widened` the outputs come as computed on
// maskEveryAffectedFrame(input) (WidenedMasksBackend::runComputed) and each file holds the
// widened masks' text, made on the worker without a widened clip.
class FapManifestSink final : public OutputSink {
 public:
  // Creates DIR, a directory per plan.clipNames, the manifest `manifest` (appended to if it
  // exists and `append`: a resumed run's), and DIR/provenance.json holding `description` (what
  // made the outputs); each manifest line names `backend`. Throws IoError or InputError. `plan`
  // must outlive the sink.
  FapManifestSink(const std::string& dir, const JobPlan& plan, OutputNamer name,
                  std::string backend, const nlohmann::ordered_json& description,
                  const std::string& manifest = "manifest.jsonl", bool append = false,
                  unsigned threads = 1, bool widened = false);

  void write(std::size_t job, const Clip& out) override;
  void complete() override;
  void keepFinished() override;
  std::size_t finished() const override { return finished_; }
  double samples() const override { return samples_; }
  std::string keptWhere() const override;

 private:
  struct Waiting {
    std::string line;  // its manifest line
    std::size_t job;
  };
  // One output as a worker leaves it: complete in its temporary, with its manifest line, and
  // the buffer its values came in, for the next output.
  struct Written {
    AtomicBatch::Temporary file;
    Waiting entry;
    std::vector<float> values;
  };
  // What a batch's landing listed (its outputs, or those before its failure) and its failure.
  struct Landed {
    std::size_t listed = 0;
    double samples = 0;
    std::exception_ptr failure;
  };
  Written writeTemporary(std::size_t job, std::vector<float> values);
  // Adds a written output to the batch (its manifest line's space reserved), landing the batch
  // when it is full.
  void land(Written written);
  // Lands every output the workers hold, in order, waiting for each. On a failure the outputs
  // after it are dropped (their temporaries removed) and the failure is rethrown.
  void landOutstanding();
  void dropOutstanding() noexcept;
  // Starts landing the outputs added since the last flush (landBatch), once the batch before
  // has landed (awaitLanding).
  void flush();
  // Durable, in place, listed. If the commit fails, those it put in place are listed and the
  // others removed. Runs on the landing thread; touches only `batch` and the manifest.
  Landed landBatch(AtomicBatch& batch, std::span<const Waiting> entries);
  double list(AtomicBatch& batch, std::span<const Waiting> entries);
  // Waits for the batch landing now, counts what it listed; if it failed, discards the batch
  // filling since and rethrows.
  void awaitLanding();
  AtomicBatch& filling() { return batches_[filling_]; }

  static constexpr std::size_t kBatch = 256;
  static constexpr double kFramesInFlight = 1e6;  // ~0.5 GB of clips and text
  const JobPlan& plan_;
  FapFormatter formatter_;  // plan_.dialect
  bool widened_;
  OutputNamer name_;
  std::string backend_;
  Directory root_;
  std::string manifestName_;
  AppendFile manifest_;
  std::mutex manifestMutex_;  // reserve() on the backend's thread, append() on the landing one
  // One batch fills while the other lands; the workers write every temporary through the first.
  std::array<AtomicBatch, 2> batches_;
  std::size_t filling_ = 0;
  bool landInBackground_;         // threads > 1
  std::vector<Waiting> waiting_;  // in the batch, not yet landed
  std::size_t finished_ = 0;
  double samples_ = 0;
  std::size_t capacity_;                   // outputs submitted and not landed, at most
  double framesInFlight_ = 0;              // their frames
  std::vector<std::vector<float>> spare_;  // values buffers landed, at most capacity_
  std::future<Landed> landing_;   // the batch landing now, if any: waited for before the rest goes
  OrderedPool<Written> workers_;  // last: stopped before the temporaries' directories close
};

// Threads for --threads 0 (the default): every core.
unsigned defaultOutputThreads();

}  // namespace facemote::cli
