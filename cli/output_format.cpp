#include "cli/output_format.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <utility>

#include "cli/npy_run.h"
#include "cli/npy_sink.h"
#include "cli/progress.h"
#include "cli/provenance.h"
#include "core_cpu/dataset_dir.h"
#include "core_cpu/error.h"
#include "core_cpu/mask_widening.h"
#include "core_cpu/npy_staging.h"
#include "core_cpu/phase_trace.h"

namespace facemote::cli {

namespace fs = std::filesystem;

void addClipAndOutputOptions(CLI::App& cmd, std::vector<std::string>& clips, std::string& output) {
  cmd.add_option("clips", clips,
                 "FAP files, or directories of .fap files (at any depth with --recursive)")
      ->required();
  cmd.add_option("-o,--output", output,
                 "Output directory: new, or one holding no run (other files in it are left "
                 "alone); one this run started only with --resume, or as another --shard of it")
      ->required();
}

void addFormatOption(CLI::App& cmd, OutputFormat& format) {
  cmd.add_option_function<std::string>(
      "--format",
      [&format](const std::string& name) {
        if (name == "fap") {
          format = OutputFormat::kFap;
        } else if (name == "npy") {
          format = OutputFormat::kNpy;
        } else {
          throw InputError("--format: expected fap or npy, got '" + name + "'");
        }
      },
      "Outputs: fap (the default: one FAP file per job, manifest.jsonl, provenance.json) or npy "
      "(one NumPy dataset: .npy arrays and dataset.json, docs/datasets.md)");
}

void checkFormatOutputs(OutputFormat format, const std::string& dir,
                        std::span<const std::string> inputs,
                        std::span<const std::string> clipDirs) {
  // One run per directory: neither format continues the other's.
  const std::array<std::string, 2> others =
      format == OutputFormat::kNpy
          ? std::array<std::string, 2>{std::string(kRunFile), std::string(kManifestFile)}
          : std::array<std::string, 2>{std::string(kDatasetFile), std::string(kStagingDir)};
  for (const std::string& name : others) {
    std::error_code ec;
    if (fs::exists(fs::symlink_status(fs::path(dir) / name, ec))) {
      throw InputError(
          dir, 0,
          std::string("holds ") +
              (format == OutputFormat::kNpy ? "a run of FAP files" : "a NumPy dataset") + " (" +
              name + "); give a new directory");
    }
  }
  if (format == OutputFormat::kNpy) {
    checkNpyOutputs(dir, inputs);
  } else {
    checkFapOutputs(dir, inputs, clipDirs);
  }
}

namespace {

// The FAP format's run: DIR checked, prepared (run.json, resume, shard) and run; complete when
// unsharded.
void runFap(const JobPlan& plan, Backend& backend, const Model& model, const std::string& dir,
            const OutputNamer& name, nlohmann::ordered_json description, RunHooks hooks,
            const RunRequest& request, const RunIdentity& identity) {
  const DatasetOptions& options = request.dataset;
  const Shard shard = shardOf(options);
  if (checkDirectoryState(dir, options, shard, identity, request.what)) {
    std::fprintf(stderr, "%s: the run in %s is complete; nothing to do\n", hooks.command.c_str(),
                 dir.c_str());
    return;
  }
  validateJobs(plan.clips, plan.jobs, model);  // before DIR is made
  const std::string backendName = backend.name();
  const JobCatalog catalog{plan.jobs.size(),
                           shardJobs(shard, plan),
                           name,
                           [&](std::size_t job, const std::string& hash) {
                             return fapManifestLine(plan, name, backendName, job, hash);
                           },
                           {}};  // each output a file of its own
  PreparedRun prepared;
  std::optional<Directory> root;
  try {
    root.emplace(createOutputDirectories(dir, plan.clipNames));
    prepared = prepareRun(*root, options, shard, identity, catalog, request.skipped);
  } catch (const IoError& e) {
    if (!e.diskFull()) throw;
    throw std::runtime_error("the disk holding " + dir + " is full: " + e.what());
  }
  reportPreparation(hooks.command, dir, request.skipped, prepared, options.resume);
  labelShard(hooks, shard);
  ProgressLine progress(parseProgressMode(options.progress), hooks.command, prepared.toRun.size());
  attachProgress(hooks, progress);
  hooks.select = std::move(prepared.toRun);
  const std::string manifest = prepared.manifest;
  auto* widened = dynamic_cast<WidenedMasksBackend*>(&backend);
  std::optional<ComputedOutputs> computed;  // the sink widens the masks as it formats
  if (widened != nullptr) computed.emplace(*widened);
  runJobs(
      plan, computed ? *computed : backend, model,
      [&] {
        return std::make_unique<FapManifestSink>(dir, plan, name, backendName, description,
                                                 manifest, true, runThreads(options),
                                                 widened != nullptr);
      },
      hooks);
  if (shard.count == 1) markComplete(*root, plan.jobs.size());
}

}  // namespace

void runToFormat(const JobPlan& plan, Backend& backend, const Model& model,
                 const ModelOptions& modelOptions, OutputFormat format, const std::string& dir,
                 OutputNamer name, const std::string& command, nlohmann::ordered_json design,
                 const RunRequest& request) {
  tracePhase("backend made");
  nlohmann::ordered_json description = provenance(backend, modelOptions);
  description["command"] = command;
  description["design"] = std::move(design);
  RunHooks hooks;
  hooks.command = command;
  hooks.outputDir = dir;
  const RunIdentity identity = runIdentity(
      plan, command, format == OutputFormat::kFap ? "fap" : "npy", description["design"],
      description["model"], backend.name(), outputOptions(request), runThreads(request.dataset));
  tracePhase("run identity hashed");
  if (format == OutputFormat::kFap) {
    runFap(plan, backend, model, dir, name, std::move(description), std::move(hooks), request,
           identity);
  } else {
    runNpy(plan, backend, model, dir, description, std::move(hooks), request, identity);
  }
}

}  // namespace facemote::cli
