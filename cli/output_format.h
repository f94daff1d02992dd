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

// Runs `plan` through runJobs into `dir` in `format`, recording provenance(backend, model
// options), `command` ("sweep") and its `design` in provenance.json or dataset.json. DIR's state
// is checked against the request first (checkDirectoryState; for the NumPy format, of its
// staging directory: runNpy), run.json recorded, a resume's finished jobs kept and this shard's
// others selected; an unsharded run ends by marking DIR complete (FAP) or by finishing the
// dataset (NumPy: finishDataset).
void runToFormat(const JobPlan& plan, Backend& backend, const Model& model,
                 const ModelOptions& modelOptions, OutputFormat format, const std::string& dir,
                 OutputNamer name, const std::string& command, nlohmann::ordered_json design,
                 const RunRequest& request);

}  // namespace facemote::cli
