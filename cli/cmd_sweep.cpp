// `facemote sweep CLIPS... -o DIR [--space LIST] [--weight LIST] [--time LIST] [--flow LIST]
//  [--preset NAME ...] [--tables DIR] [--ranges FILE] [--caricature K]
//  [--backend auto|cpu|vulkan] [--device N] [--validate] [--layout auto|channel|interleaved]
//  [--format fap|npy] [--resume] [--shard K/N|auto] [--shards N] [--progress auto|always|never]
//  [--recursive] [--skip-bad]`: every clip under every parameter set, in one batch run through
// the job runner: one file per job plus a manifest, or a NumPy dataset. docs/sweep.md describes
// the names, the manifest, what happens on a failure, resuming, shards and corpora.
#include <array>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "cli/backend_choice.h"
#include "cli/commands.h"
#include "cli/dataset_run.h"
#include "cli/job_runner.h"
#include "cli/output_format.h"
#include "cli/parameter_options.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/phase_trace.h"
#include "core_cpu/sweep_plan.h"

namespace facemote::cli {
namespace {

struct SweepArgs {
  std::vector<std::string> clips;
  std::string output;
  std::array<std::optional<std::string>, 4> lists;  // Effort order
  std::vector<std::string> presets;
  OutputFormat format = OutputFormat::kFap;
  ModelOptions model;
  BackendOptions backend;
  DatasetOptions dataset;
};

// Everything a sweep runs, decided and validated before anything is written: the job plan
// (clip-major: job = clip * sets.size() + set) and how its outputs are named.
struct SweepPlan {
  JobPlan jobs;
  std::vector<Effort> sets;
  std::optional<ParameterNamer> namer;
  std::vector<std::string> skipped;  // --skip-bad's reasons
};

SweepPlan makePlan(const SweepArgs& args, const Model& model) {
  SweepPlan plan;
  plan.sets = parameterSets(args.lists, args.presets);
  plan.namer.emplace(plan.sets);
  JobPlan& jobs = plan.jobs;
  ClipInputs clips = expandClips(args.clips, args.output, args.dataset);
  if (clips.paths.size() * plan.sets.size() > kMaxSweepJobs) {
    throw InputError("the sweep has more than " + std::to_string(kMaxSweepJobs) + " jobs");
  }
  std::vector<std::string> inputs = clips.paths;
  for (std::string& file : modelFiles(args.model)) inputs.push_back(std::move(file));
  checkFormatOutputs(args.format, args.output, inputs, clips.dirs);
  readClips(clips, args.dataset,
            [&](const Clip& clip, const std::string& path) { validateClip(clip, model, path); });
  plan.skipped = takeClips(jobs, clips);
  jobs.dialect = args.dataset.dialect;
  jobs.jobs.reserve(jobs.paths.size() * plan.sets.size());
  for (uint32_t c = 0; c < jobs.paths.size(); ++c)
    for (const Effort& e : plan.sets) jobs.jobs.push_back({c, e});
  return plan;
}

// The sweep's options as dataset.json and provenance.json record them.
nlohmann::ordered_json sweepDesign(const SweepArgs& args) {
  nlohmann::ordered_json lists = nlohmann::ordered_json::object();
  for (std::size_t p = 0; p < 4; ++p) {
    lists[std::string(kSweepOptions[p].substr(2))] =
        args.lists[p] ? nlohmann::ordered_json(*args.lists[p]) : nullptr;
  }
  return {{"kind", "grid"}, {"lists", lists}, {"presets", args.presets}};
}

void runSweep(const SweepArgs& args) {
  const Model model = modelFromOptions(args.model);
  const SweepPlan plan = makePlan(args, model);
  tracePhase("sweep: clips read, jobs planned");
  // The whole plan decides auto's choice, though a resumed or sharded run makes only part of it.
  BackendOptions backendOptions = args.backend;
  backendOptions.cpuThreads = runThreads(args.dataset);
  backendOptions.heavyHostWork = args.format == OutputFormat::kNpy;
  std::unique_ptr<Backend> backend =
      makeBackendFor(backendOptions, plan.jobs.clips, plan.jobs.jobs);
  const auto outputName = [&plan](std::size_t job) {
    const Job& spec = plan.jobs.jobs[job];
    return plan.jobs.clipNames[spec.clip] + "/" + plan.namer->name(spec.effort) + ".fap";
  };
  runToFormat(plan.jobs, *backend, model, args.model, args.format, args.output, outputName, "sweep",
              sweepDesign(args), {args.dataset, plan.skipped, "a sweep", args.backend.masks});
}

}  // namespace

void addSweepCommand(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Every clip under every parameter set, in one batch: one FAP file per job and a manifest, "
      "or one NumPy dataset (--format npy)");
  addClipAndOutputOptions(*cmd, args->clips, args->output);
  addParameterListOptions(*cmd, args->lists, args->presets);
  addFormatOption(*cmd, args->format);
  addModelOptions(*cmd, args->model);
  addBackendOptions(*cmd, args->backend);
  addDatasetOptions(*cmd, args->dataset);
  cmd->callback([args] { runSweep(*args); });
}

}  // namespace facemote::cli
