#include "cli/npy_run.h"

#include <cstdio>
#include <filesystem>
#include <optional>

#include "cli/fap_sink.h"
#include "cli/npy_sink.h"
#include "cli/progress.h"
#include "core_cpu/dataset_dir.h"
#include "core_cpu/dataset_finish.h"
#include "core_cpu/error.h"
#include "core_cpu/mask_widening.h"
#include "core_cpu/npy_staging.h"
#include "core_cpu/phase_trace.h"

namespace facemote::cli {
namespace {

namespace fs = std::filesystem;

// "" when the two dataset.json texts are the same, else what differs, key by key.
std::string datasetDifference(const std::string& there, const std::string& now) {
  if (there == now) return "";
  try {
    const std::string difference =
        identityDifference(RunIdentity::parse(there), RunIdentity::parse(now));
    return difference.empty() ? "its bytes" : difference;
  } catch (const nlohmann::json::exception&) {
    return "it is not valid JSON";
  }
}

// Whether DIR holds the complete dataset this command makes (with --resume; then the staging a
// killed finish left is removed). Refuses a complete dataset without --resume, or another one.
bool datasetComplete(const std::string& dir, const std::string& dataset, bool resume) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  const Directory root = Directory::open(dir);
  const std::optional<std::string> there = readFileAt(root, kDatasetFile, kMaxDatasetFile);
  if (!there) return false;
  if (!resume) {
    throw InputError(dir, 0,
                     "already holds a dataset (dataset.json); give a new or dataset-free "
                     "directory, or add --resume to check it is this command's");
  }
  if (const std::string difference = datasetDifference(*there, dataset); !difference.empty()) {
    throw InputError(root.pathOf(kDatasetFile), 0,
                     "holds another dataset than this command makes: " + difference +
                         "; give a new directory, or the command that made it");
  }
  removeStaging(root);
  return true;
}

// Writes the staged dataset.json when there is none (shards starting together write the same
// bytes), else refuses one that is not `dataset` (another build or device: its provenance would
// be wrong).
void recordStagedDataset(const Directory& staging, const std::string& dataset) {
  if (!readFileAt(staging, kDatasetFile, kMaxDatasetFile)) {
    writeFileAt(staging, kDatasetFile, dataset);
  }
  const std::optional<std::string> there = readFileAt(staging, kDatasetFile, kMaxDatasetFile);
  const std::string difference = there ? datasetDifference(*there, dataset) : "missing";
  if (!difference.empty()) {
    throw InputError(staging.pathOf(kDatasetFile), 0,
                     "records another provenance than this command's: " + difference +
                         "; run every shard with the same build and device");
  }
}

// The staging directory, made and checked; run.json and the staged dataset.json recorded.
Directory prepareStaging(const std::string& dir, const RunIdentity& identity,
                         const std::string& dataset) {
  const std::vector<std::string> staging{std::string(kStagingDir)};
  std::optional<Directory> root;
  try {
    root.emplace(createOutputDirectories(dir, staging));
  } catch (const IoError& e) {
    if (!e.diskFull()) throw;
    throw std::runtime_error("the disk holding " + dir + " is full: " + e.what());
  }
  Directory stagingDir = root->sub(kStagingDir, false);
  recordRunIdentity(stagingDir, identity);
  recordStagedDataset(stagingDir, dataset);
  return stagingDir;
}

}  // namespace

void runNpy(const JobPlan& plan, Backend& backend, const Model& model, const std::string& dir,
            const nlohmann::ordered_json& description, RunHooks hooks, const RunRequest& request,
            const RunIdentity& identity) {
  const DatasetOptions& options = request.dataset;
  const Shard shard = shardOf(options);
  const std::string dataset = npyDatasetJson(plan, description);
  if (datasetComplete(dir, dataset, options.resume)) {
    std::fprintf(stderr, "%s: the dataset in %s is complete; nothing to do\n",
                 hooks.command.c_str(), dir.c_str());
    return;
  }
  checkDirectoryState((fs::path(dir) / kStagingDir).string(), options, shard, identity,
                      request.what);
  validateJobs(plan.clips, plan.jobs, model);  // before DIR is made
  const Directory staging = prepareStaging(dir, identity, dataset);
  NpyStaging arrays(staging, plan);
  tracePhase("npy: jobs' arrays laid out");
  JobHashTally vouched;  // what the journal may list: the jobs resume checked and those written
  const JobCatalog catalog{
      plan.jobs.size(), shardJobs(shard, plan),
      [](std::size_t) { return std::string(kOutputsArray); },
      [](std::size_t job, const std::string& hash) { return npyJournalLine(job, hash); },
      [&](std::size_t job, const std::string& hash) {
        const bool holds = arrays.holds(job, hash);  // read back from outputs.npy
        if (holds) vouched.add(job, hash);
        return holds;
      }};
  PreparedRun prepared = prepareRun(staging, options, shard, identity, catalog, {});
  reportPreparation(hooks.command, "", request.skipped, prepared, options.resume);  // no file
  labelShard(hooks, shard);
  ProgressLine progress(parseProgressMode(options.progress), hooks.command, prepared.toRun.size());
  attachProgress(hooks, progress);
  const std::size_t toRun = prepared.toRun.size();
  if (toRun < plan.jobs.size()) hooks.select = std::move(prepared.toRun);  // else all, in order
  auto* widened = dynamic_cast<WidenedMasksBackend*>(&backend);
  std::optional<ComputedOutputs> computed;
  if (widened != nullptr) computed.emplace(*widened);
  const OutputRows rows(plan.clips, widened != nullptr, runThreads(options));
  tracePhase("npy: input rows made (OutputRows)");
  runJobs(
      plan, computed ? *computed : backend, model,
      [&] {
        return std::make_unique<NpyDatasetSink>(arrays, staging, plan, rows, prepared.manifest,
                                                true, toRun, vouched);
      },
      hooks);
  if (shard.count == 1) finishDataset(dir, &vouched);
}

}  // namespace facemote::cli
