#pragma once
// The NumPy format of `sweep` and `augment` (`--format npy`, docs/datasets.md, "NumPy datasets"):
// one directory of .npy arrays that numpy.load reads with no facemote code, and dataset.json.
// Laid out from the plan in DIR/.dataset-staging (core_cpu/npy_staging.h) by whichever process
// needs them first, shards and resumed runs alike; each job's rows are written in place as it
// finishes (in any order) and listed, with their hash, in this shard's journal once synced. The
// dataset lands in DIR when every job is listed (finishDataset), dataset.json last.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "cli/job_runner.h"
#include "core_cpu/append_file.h"
#include "core_cpu/directory.h"
#include "core_cpu/npy_shared.h"

namespace facemote::cli {

// The version of the layout and of dataset.json's keys; a change that breaks a reader bumps it.
inline constexpr int kDatasetSchemaVersion = 1;

// Refuses, before anything is written, a DIR that holds any of `inputs`, or where one of the
// dataset's files is something other than a regular file (a link, a directory), or its staging
// directory something other than a directory. Throws InputError. Whether DIR may hold a dataset
// or a staged run already is runNpy's (cli/npy_run.h).
void checkNpyOutputs(const std::string& dir, std::span<const std::string> inputs);

// dataset.json as the finished dataset holds it: the schema, `description` (provenance, design),
// the clips, the columns and every array's dtype and shape. The same bytes from every shard.
std::string npyDatasetJson(const JobPlan& plan, const nlohmann::ordered_json& description);

// Every array of the dataset in the staging directory, opened, or created (and filled with what
// the plan knows: inputs, masks, parameters, offsets) when absent.
class NpyStaging {
 public:
  // Throws InputError (another layout there, a link), IoError (a full disk, an I/O failure).
  NpyStaging(const Directory& staging, const JobPlan& plan);

  // Writes job `job`'s affected values (`values`, its rows of outputs.npy) in place.
  void writeJob(std::size_t job, std::span<const float> values);
  // Whether job `job`'s rows of outputs.npy hash to `hash`.
  bool holds(std::size_t job, const std::string& hash) const;
  // Makes the rows written so far durable.
  void sync() const { arrays_.front().sync(); }

 private:
  std::vector<std::uint64_t> jobRows_;  // job j's rows in outputs.npy: [jobRows_[j], [j + 1])
  std::vector<SharedNpyFile> arrays_;   // outputs.npy first
};

class NpyDatasetSink final : public OutputSink {
 public:
  // Appends to the journal `journal` in `staging` (created, or opened when it exists and
  // `append`: a resumed run's). `expected`: the jobs this invocation runs. `arrays` and `plan`
  // must outlive the sink.
  NpyDatasetSink(NpyStaging& arrays, const Directory& staging, const JobPlan& plan,
                 const std::string& journal, bool append, std::size_t expected);

  void write(std::size_t job, const Clip& out) override;
  // Lists what is written; throws std::logic_error (an internal error) unless every expected
  // job was.
  void complete() override;
  // Lists what is written: a later --resume keeps it.
  void keepFinished() override { flush(); }
  std::size_t finished() const override { return finished_; }
  double samples() const override { return samples_; }
  std::string keptWhere() const override;

 private:
  struct Waiting {
    std::string line;
    std::size_t job;
  };
  // Syncs the rows written since the last flush, then lists them in one append.
  void flush();

  static constexpr std::size_t kBatch = 256;
  NpyStaging& arrays_;
  const JobPlan& plan_;
  AppendFile journal_;
  std::size_t expected_;
  std::vector<Waiting> waiting_;  // written, not yet synced and listed
  std::size_t finished_ = 0;      // jobs listed
  double samples_ = 0;
};

}  // namespace facemote::cli
