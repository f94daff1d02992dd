// `facemote apply IN.fap -o OUT.fap [--space S --weight W --time T --flow F | --preset NAME]
//  [--tables DIR] [--ranges FILE] [--caricature K] [--backend auto|cpu|vulkan] [--device N]
//  [--validate] [--layout auto|channel|interleaved]`: one clip, one parameter set.
#include <memory>
#include <optional>

#include "cli/backend_choice.h"
#include "cli/commands.h"
#include "cli/output_options.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/output_guard.h"

namespace facemote::cli {
namespace {

struct ApplyArgs {
  std::string input;
  std::string output;
  // As given: parsed by parseEffortValue, as sweep parses its lists, so both say the same.
  std::optional<std::string> space, weight, time, flow;
  std::string preset;
  ModelOptions model;
  BackendOptions backend;
  WriteDialect dialect = WriteDialect::kStandard;
  std::optional<double> fps;  // --fps: resample first
};

// `text` parsed as the value of `option`, or `preset`'s value when the option is not given.
float valueOr(const std::optional<std::string>& text, const char* option, float preset) {
  return text ? static_cast<float>(parseEffortValue(*text, option)) : preset;
}

Effort effortFrom(const ApplyArgs& args) {
  Effort e = args.preset.empty() ? Effort{} : presetByName(args.preset);
  e.space = valueOr(args.space, "--space", e.space);
  e.weight = valueOr(args.weight, "--weight", e.weight);
  e.time = valueOr(args.time, "--time", e.time);
  e.flow = valueOr(args.flow, "--flow", e.flow);
  validate(e, "parameters");
  return e;
}

void runApply(const ApplyArgs& args) {
  const Effort effort = effortFrom(args);
  std::vector<std::string> inputs = modelFiles(args.model);
  inputs.push_back(args.input);
  checkOutputFile(args.output, inputs);
  const Model model = modelFromOptions(args.model);
  const std::vector<Clip> clips{readClipAt(args.input, args.fps)};
  validateClip(clips[0], model, args.input);  // validateJobs would name it "clip 0"
  checkDialect(clips[0], args.dialect, args.input);
  const std::vector<Job> jobs{{0, effort}};
  std::unique_ptr<Backend> backend = makeBackendFor(args.backend, clips, jobs);
  FapFormatter formatter(args.dialect);
  backend->run(clips, jobs, model, [&](size_t, const Clip& out) {
    writeOutput(args.output, formatter.format(out, args.input));
  });
}

}  // namespace

void addApplyCommand(CLI::App& app) {
  auto args = std::make_shared<ApplyArgs>();
  CLI::App* cmd = app.add_subcommand("apply", "Apply the Effort modifiers to one FAP clip");
  cmd->add_option("input", args->input, "Input FAP file")->required();
  cmd->add_option("-o,--output", args->output,
                  "Output FAP file (written atomically), or - for standard output")
      ->required();
  CLI::Option* preset =
      cmd->add_option("--preset", args->preset,
                      "neutral, indirect-sustained, direct-strong or free (paper, Table 2)");
  for (auto [flag, value, help] : {std::tuple{"--space", &args->space, "-1 Indirect .. +1 Direct"},
                                   std::tuple{"--weight", &args->weight, "-1 Light .. +1 Strong"},
                                   std::tuple{"--time", &args->time, "-1 Sustained .. +1 Quick"},
                                   std::tuple{"--flow", &args->flow, "-1 Free .. +1 Bound"}}) {
    cmd->add_option(flag, *value, help)->excludes(preset);
  }
  addModelOptions(*cmd, args->model);
  addBackendOptions(*cmd, args->backend);
  addDialectOption(*cmd, args->dialect);
  addFpsOption(*cmd, args->fps);
  cmd->callback([args] { runApply(*args); });
}

}  // namespace facemote::cli
