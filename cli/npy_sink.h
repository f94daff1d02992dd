#pragma once
// The NumPy format of `sweep` and `augment` (`--format npy`, docs/datasets.md, "NumPy datasets"):
// one directory of .npy arrays that numpy.load reads with no facemote code, and dataset.json.
// Laid out from the plan before the run; each job's rows are written in place as it finishes (in
// any order); everything lands under its own name only when every job is written, dataset.json
// last, so a directory with a dataset.json holds a whole dataset.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "cli/job_runner.h"
#include "core_cpu/npy_file.h"

namespace facemote::cli {

// The version of the layout and of dataset.json's keys; a change that breaks a reader bumps it.
inline constexpr int kDatasetSchemaVersion = 1;

// Refuses, before anything is written, a DIR that holds a dataset (dataset.json) or any of
// `inputs`, or where one of the dataset's files is something other than a regular file (a link,
// a directory). Throws InputError.
void checkNpyOutputs(const std::string& dir, std::span<const std::string> inputs);

class NpyDatasetSink final : public OutputSink {
 public:
  // Creates DIR and every array at its full size under a temporary name, and writes what is
  // known before the run (the inputs, masks, parameters, offsets). `description` is merged into
  // dataset.json (provenance, design). `plan` must outlive the sink. Throws IoError, InputError
  // or std::runtime_error (a full disk, an I/O failure).
  NpyDatasetSink(const std::string& dir, const JobPlan& plan, nlohmann::ordered_json description);
  ~NpyDatasetSink() override;

  void write(std::size_t job, const Clip& out) override;
  // Renames every array into place, then writes dataset.json.
  void complete() override;
  // Nothing: a dataset lands whole or not at all; the temporaries are removed.
  void keepFinished() override {}
  std::size_t finished() const override { return finished_; }
  double samples() const override { return samples_; }
  std::string keptWhere() const override;

 private:
  NpyFileWriter& array(const std::string& name);
  void writeJobArrays();
  void writeClipArrays();
  nlohmann::ordered_json layoutJson() const;

  const JobPlan& plan_;
  std::string dir_;
  nlohmann::ordered_json description_;
  std::vector<std::uint64_t> jobRows_;  // job j's rows in outputs.npy: [jobRows_[j], [j + 1])
  std::vector<NpyFileWriter> arrays_;   // outputs.npy and job_hashes.npy first
  std::size_t written_ = 0;             // jobs written to the temporaries
  std::size_t finished_ = 0;            // jobs landed
  double samples_ = 0;
};

}  // namespace facemote::cli
