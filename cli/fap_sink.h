#pragma once
// The FAP output format of `sweep` and `augment`: one FAP file per job in DIR/<clip>/, and
// DIR/manifest.jsonl listing each output that is complete on disk (docs/sweep.md).
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "cli/job_runner.h"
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
class FapManifestSink final : public OutputSink {
 public:
  // Creates DIR, a directory per plan.clipNames, the manifest `manifest` (appended to if it
  // exists and `append`: a resumed run's), and DIR/provenance.json holding `description` (what
  // made the outputs); each manifest line names `backend`. Throws IoError or InputError. `plan`
  // must outlive the sink.
  FapManifestSink(const std::string& dir, const JobPlan& plan, OutputNamer name,
                  std::string backend, const nlohmann::ordered_json& description,
                  const std::string& manifest = "manifest.jsonl", bool append = false);

  void write(std::size_t job, const Clip& out) override;
  void complete() override { flush(); }
  void keepFinished() override { flush(); }
  std::size_t finished() const override { return finished_; }
  double samples() const override { return samples_; }
  std::string keptWhere() const override;

 private:
  struct Waiting {
    std::string line;  // its manifest line
    std::size_t job;
  };
  // Lands the outputs written since the last flush: durable, in place, listed. If the commit
  // fails, those it put in place are listed and the others removed.
  void flush();
  void list(std::span<const Waiting> entries);

  static constexpr std::size_t kBatch = 256;
  const JobPlan& plan_;
  FapFormatter formatter_;  // plan_.dialect
  OutputNamer name_;
  std::string backend_;
  Directory root_;
  std::string manifestName_;
  AppendFile manifest_;
  AtomicBatch batch_;
  std::vector<Waiting> waiting_;  // written to temporaries, not yet landed
  std::size_t finished_ = 0;
  double samples_ = 0;
};

}  // namespace facemote::cli
