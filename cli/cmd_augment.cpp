// `facemote augment CLIPS... -o DIR --count N [--seed S] [--design sobol|lhs|uniform]
//  [--per-clip] [--space LO:HI|V] [--weight ..] [--time ..] [--flow ..]` and the model and
// backend options of `sweep`: every clip under N drawn Effort parameter sets, in one batch run
// through the job runner that `sweep` uses (docs/datasets.md).
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli/backend_choice.h"
#include "cli/commands.h"
#include "cli/dataset_run.h"
#include "cli/job_runner.h"
#include "cli/output_format.h"
#include "cli/parameter_options.h"
#include "cli/sweep_manifest.h"
#include "core_cpu/augment_plan.h"
#include "core_cpu/design.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/phase_trace.h"
#include "core_cpu/sweep_plan.h"

namespace facemote::cli {
namespace {

struct AugmentArgs {
  std::vector<std::string> clips;
  std::string output;
  std::string count;
  std::string seed = "0";
  std::string design = "sobol";
  bool perClip = false;
  std::array<std::optional<std::string>, 4> ranges;  // Effort order
  OutputFormat format = OutputFormat::kFap;
  ModelOptions model;
  BackendOptions backend;
  DatasetOptions dataset;
};

// The design the options name; throws InputError naming the option.
Design designFromArgs(const AugmentArgs& args) {
  Design design;
  design.kind = parseDesignKind(args.design, "--design");
  design.count = parseDesignCount(args.count, "--count");
  design.seed = parseDesignSeed(args.seed, "--seed");
  for (std::size_t p = 0; p < 4; ++p) {
    if (args.ranges[p]) design.ranges[p] = parseParameterRange(*args.ranges[p], kSweepOptions[p]);
  }
  return design;
}

// Everything an augmentation runs, decided and checked before anything is written.
struct AugmentPlan {
  Design design;
  JobPlan jobs;                      // clip-major: job = clip * design.count + set
  std::vector<std::string> skipped;  // --skip-bad's reasons
};

AugmentPlan makePlan(const AugmentArgs& args, const Model& model) {
  AugmentPlan plan;
  plan.design = designFromArgs(args);
  JobPlan& jobs = plan.jobs;
  ClipInputs clips = expandClips(args.clips, args.output, args.dataset);
  std::vector<std::string> inputs = clips.paths;
  for (std::string& file : modelFiles(args.model)) inputs.push_back(std::move(file));
  checkFormatOutputs(args.format, args.output, inputs, clips.dirs);
  // The job count is checked before any clip is read.
  jobs.jobs = augmentJobs(plan.design, clips.dirs, args.perClip);
  readClips(clips, args.dataset,
            [&](const Clip& clip, const std::string& path) { validateClip(clip, model, path); });
  plan.skipped = takeClips(jobs, clips);
  jobs.dialect = args.dataset.dialect;
  // Draws depend on each clip's name, not its index: the clips --skip-bad kept get theirs.
  if (!plan.skipped.empty()) jobs.jobs = augmentJobs(plan.design, jobs.clipNames, args.perClip);
  return plan;
}

// The design as dataset.json and provenance.json record it.
nlohmann::ordered_json designJson(const Design& design, bool perClip) {
  nlohmann::ordered_json ranges = nlohmann::ordered_json::object();
  for (std::size_t p = 0; p < 4; ++p) {
    ranges[std::string(kSweepOptions[p].substr(2))] = {shortestDecimal(design.ranges[p].lo),
                                                       shortestDecimal(design.ranges[p].hi)};
  }
  return {{"kind", designName(design.kind)},
          {"count", design.count},
          {"seed", design.seed},
          {"per_clip", perClip},
          {"ranges", ranges}};
}

void runAugment(const AugmentArgs& args) {
  const Model model = modelFromOptions(args.model);
  const AugmentPlan plan = makePlan(args, model);
  tracePhase("augment: clips read, jobs planned");
  // The whole plan decides auto's choice, though a resumed or sharded run makes only part of it.
  BackendOptions backendOptions = args.backend;
  backendOptions.cpuThreads = runThreads(args.dataset);
  backendOptions.heavyHostWork = args.format == OutputFormat::kNpy;
  std::unique_ptr<Backend> backend =
      makeBackendFor(backendOptions, plan.jobs.clips, plan.jobs.jobs);
  const std::size_t count = plan.design.count;
  const auto outputName = [&plan, count](std::size_t job) {
    return plan.jobs.clipNames[plan.jobs.jobs[job].clip] + "/" +
           augmentSetName(job % count, count) + ".fap";
  };
  runToFormat(plan.jobs, *backend, model, args.model, args.format, args.output, outputName,
              "augment", designJson(plan.design, args.perClip),
              {args.dataset, plan.skipped, "an augmentation", args.backend.masks});
}

}  // namespace

void addAugmentCommand(CLI::App& app) {
  auto args = std::make_shared<AugmentArgs>();
  CLI::App* cmd = app.add_subcommand(
      "augment", "Every clip under N drawn parameter sets, in one batch (a training corpus)");
  addClipAndOutputOptions(*cmd, args->clips, args->output);
  cmd->add_option("--count", args->count, "Parameter sets per design: 1 to 16777216")->required();
  cmd->add_option("--seed", args->seed, "Seed, 0 to 2^64-1 (default 0)");
  cmd->add_option("--design", args->design, "sobol (default), lhs or uniform");
  cmd->add_flag("--per-clip", args->perClip,
                "Each clip its own N sets, drawn from the seed and the clip's name");
  for (std::size_t p = 0; p < 4; ++p) {
    cmd->add_option(
        std::string(kSweepOptions[p]), args->ranges[p],
        std::string("Range LO:HI, or one value V; ") + kEffortHelp[p] + "; default -1:1");
  }
  addFormatOption(*cmd, args->format);
  addModelOptions(*cmd, args->model);
  addBackendOptions(*cmd, args->backend);
  addDatasetOptions(*cmd, args->dataset);
  cmd->callback([args] { runAugment(*args); });
}

}  // namespace facemote::cli
