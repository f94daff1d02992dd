#pragma once
// A NumPy dataset's run (`--format npy`): DIR's state checked against the request, the staging
// directory prepared (run.json, the dataset.json to be, the arrays, this shard's journal, a
// resume's finished jobs kept), this invocation's jobs run, and an unsharded run finished
// (docs/datasets.md, "Resume and shards").
#include <nlohmann/json.hpp>
#include <string>

#include "cli/dataset_run.h"
#include "cli/job_runner.h"
#include "core_cpu/run_identity.h"

namespace facemote::cli {

// Runs this shard's jobs of `plan` (those a --resume did not keep) into DIR/.dataset-staging;
// an unsharded run then checks and puts the dataset in place (finishDataset), dataset.json last.
// A complete dataset with --resume is checked to be this command's and left as it is. Throws
// InputError (nothing written) for a DIR whose state does not fit the request.
void runNpy(const JobPlan& plan, Backend& backend, const Model& model, const std::string& dir,
            const nlohmann::ordered_json& description, RunHooks hooks, const RunRequest& request,
            const RunIdentity& identity);

}  // namespace facemote::cli
