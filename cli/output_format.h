#pragma once
// What `sweep` and `augment` share besides the job runner: the clip and output arguments,
// `--format fap|npy` (which output sink a run writes through, the checks of DIR for it), and
// the provenance both formats record of the run (docs/datasets.md).
#include <array>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "cli/backend_choice.h"

#include "cli/dataset_run.h"
#include "cli/fap_sink.h"
#include "cli/job_runner.h"

namespace CLI {
class App;
}

namespace facemote::cli {

enum class OutputFormat { kFap, kNpy };

// Adds the positional CLIPS... and `-o DIR` (both required) to `cmd`.
void addClipAndOutputOptions(CLI::App& cmd, std::vector<std::string>& clips, std::string& output);

// Adds `--format fap|npy` (default fap) to `cmd`, filling `format`.
void addFormatOption(CLI::App& cmd, OutputFormat& format);

// The checks of DIR before anything is written (checkFapOutputs or checkNpyOutputs). Throws
// InputError.
void checkFormatOutputs(OutputFormat format, const std::string& dir,
                        std::span<const std::string> inputs, std::span<const std::string> clipDirs);

// The sink of `format` for `plan` in `dir`: FAP files named by `name`, a manifest whose lines
// say `backend`, and provenance.json; or a NumPy dataset. `description` (provenance(), the
// command and its design) goes into provenance.json or dataset.json. `plan` must outlive it.
SinkFactory formatSink(OutputFormat format, const std::string& dir, const JobPlan& plan,
                       OutputNamer name, const std::string& backend,
                       nlohmann::ordered_json description);

// How one invocation runs its part of a run: the dataset options (--resume, --shard,
// --progress), the clips --skip-bad left out, and the run's name in refusals ("a sweep").
struct RunRequest {
  const DatasetOptions& dataset;
  std::span<const std::string> skipped;
  std::string what;
};

// Runs `plan` through runJobs into `dir` in `format`, recording provenance(backend, model
// options), `command` ("sweep") and its `design` in provenance.json or dataset.json. For the
// FAP format, DIR's state is checked against the request first (checkDirectoryState), run.json
// recorded, a resume's finished jobs kept and this shard's others selected; an unsharded run
// ends by marking DIR complete. The NumPy format is written whole: no --resume or --shard.
void runToFormat(const JobPlan& plan, Backend& backend, const Model& model,
                 const ModelOptions& modelOptions, OutputFormat format, const std::string& dir,
                 OutputNamer name, const std::string& command, nlohmann::ordered_json design,
                 const RunRequest& request);

}  // namespace facemote::cli
