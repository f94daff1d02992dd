#include "cli/output_format.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>
#include <utility>

#include "cli/npy_sink.h"
#include "cli/progress.h"
#include "cli/provenance.h"
#include "core_cpu/dataset_dir.h"
#include "core_cpu/error.h"

namespace facemote::cli {

void addClipAndOutputOptions(CLI::App& cmd, std::vector<std::string>& clips, std::string& output) {
  cmd.add_option("clips", clips,
                 "FAP files, or directories of .fap files (at any depth with --recursive)")
      ->required();
  cmd.add_option("-o,--output", output,
                 "Output directory (new, or one this run started: --resume, --shard)")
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
      "Outputs: fap (default: FAP files + manifest.jsonl) or npy (a NumPy dataset, "
      "docs/datasets.md)");
}

void checkFormatOutputs(OutputFormat format, const std::string& dir,
                        std::span<const std::string> inputs,
                        std::span<const std::string> clipDirs) {
  if (format == OutputFormat::kNpy) {
    checkNpyOutputs(dir, inputs);
  } else {
    checkFapOutputs(dir, inputs, clipDirs);
  }
}

SinkFactory formatSink(OutputFormat format, const std::string& dir, const JobPlan& plan,
                       OutputNamer name, const std::string& backend,
                       nlohmann::ordered_json description) {
  if (format == OutputFormat::kNpy) {
    return [&plan, dir, description = std::move(description)] {
      return std::make_unique<NpyDatasetSink>(dir, plan, description);
    };
  }
  return [&plan, dir, name = std::move(name), backend, description = std::move(description)] {
    return std::make_unique<FapManifestSink>(dir, plan, name, backend, description);
  };
}

namespace {

// The FAP format's run: DIR checked, prepared (run.json, resume, shard) and run; complete when
// unsharded.
void runFap(const JobPlan& plan, Backend& backend, const Model& model, const std::string& dir,
            const OutputNamer& name, nlohmann::ordered_json description, RunHooks hooks,
            const RunRequest& request) {
  const DatasetOptions& options = request.dataset;
  const Shard shard = shardOf(options);
  const RunIdentity identity = runIdentity(plan, hooks.command, "fap", description["design"],
                                           description["model"], backend.name());
  if (checkDirectoryState(dir, options, shard, identity, request.what)) {
    std::fprintf(stderr, "%s: the run in %s is complete; nothing to do\n", hooks.command.c_str(),
                 dir.c_str());
    return;
  }
  validateJobs(plan.clips, plan.jobs, model);  // before DIR is made
  const std::string backendName = backend.name();
  const JobCatalog catalog{plan.jobs.size(), shardJobs(shard, plan), name,
                           [&](std::size_t job, const std::string& hash) {
                             return fapManifestLine(plan, name, backendName, job, hash);
                           }};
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
  if (shard.count > 1) {
    hooks.command +=
        ": shard " + std::to_string(shard.index) + " of " + std::to_string(shard.count);
  }
  ProgressLine progress(parseProgressMode(options.progress), hooks.command, prepared.toRun.size());
  hooks.progress = [&](std::size_t done, std::size_t, double samples) {
    progress.update(done, samples);
  };
  hooks.ended = [&] { progress.finish(); };
  hooks.select = std::move(prepared.toRun);
  const std::string manifest = prepared.manifest;
  runJobs(
      plan, backend, model,
      [&] {
        return std::make_unique<FapManifestSink>(
            dir, plan, name, backendName, description, manifest, true,
            options.threads != 0 ? options.threads : defaultOutputThreads());
      },
      hooks);
  if (shard.count == 1) markComplete(*root, plan.jobs.size());
}

}  // namespace

void runToFormat(const JobPlan& plan, Backend& backend, const Model& model,
                 const ModelOptions& modelOptions, OutputFormat format, const std::string& dir,
                 OutputNamer name, const std::string& command, nlohmann::ordered_json design,
                 const RunRequest& request) {
  nlohmann::ordered_json description = provenance(backend, modelOptions);
  description["command"] = command;
  description["design"] = std::move(design);
  RunHooks hooks;
  hooks.command = command;
  hooks.outputDir = dir;
  if (format == OutputFormat::kFap) {
    runFap(plan, backend, model, dir, name, std::move(description), std::move(hooks), request);
    return;
  }
  if (request.dataset.resume || request.dataset.shard) {
    throw InputError("--format npy writes a dataset whole: --resume and --shard need --format fap");
  }
  ProgressLine progress(parseProgressMode(request.dataset.progress), command, plan.jobs.size());
  hooks.progress = [&](std::size_t done, std::size_t, double samples) {
    progress.update(done, samples);
  };
  hooks.ended = [&] { progress.finish(); };
  reportPreparation(command, dir, request.skipped, PreparedRun{}, false);
  runJobs(plan, backend, model,
          formatSink(format, dir, plan, std::move(name), backend.name(), std::move(description)),
          hooks);
}

}  // namespace facemote::cli
