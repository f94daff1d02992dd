// `facemote apply IN.fap -o OUT.fap [--space S --weight W --time T --flow F | --preset NAME]
//  [--tables DIR] [--ranges FILE] [--caricature K] [--backend auto|cpu|vulkan] [--device N]
//  [--validate] [--layout auto|channel|interleaved]`: one clip, one parameter set.
#include <filesystem>
#include <memory>
#include <optional>

#include "cli/backend_choice.h"
#include "cli/commands.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"

namespace facemote::cli {
namespace {

struct ApplyArgs {
  std::string input;
  std::string output;
  std::optional<float> space, weight, time, flow;
  std::string preset;
  ModelOptions model;
  BackendOptions backend;
};

Effort effortFrom(const ApplyArgs& args) {
  Effort e = args.preset.empty() ? Effort{} : presetByName(args.preset);
  e.space = args.space.value_or(e.space);
  e.weight = args.weight.value_or(e.weight);
  e.time = args.time.value_or(e.time);
  e.flow = args.flow.value_or(e.flow);
  validate(e, "parameters");
  return e;
}

// Refuses to overwrite the input, whichever name (link, relative path) reaches it.
void refuseOverwritingInput(const std::string& input, const std::string& output) {
  std::error_code ec;
  if (std::filesystem::equivalent(input, output, ec) && !ec) {
    throw InputError(output, 0, "is the input file; refusing to overwrite it");
  }
}

void runApply(const ApplyArgs& args) {
  const Effort effort = effortFrom(args);
  std::unique_ptr<Backend> backend = makeBackend(args.backend);
  refuseOverwritingInput(args.input, args.output);
  const Model model = modelFromOptions(args.model);
  const std::vector<Clip> clips{readFap(args.input)};
  const std::vector<Job> jobs{{0, effort}};
  backend->run(clips, jobs, model, [&](size_t, const Clip& out) { writeFap(out, args.output); });
}

}  // namespace

void addApplyCommand(CLI::App& app) {
  auto args = std::make_shared<ApplyArgs>();
  CLI::App* cmd = app.add_subcommand("apply", "Apply the Effort modifiers to one FAP clip");
  cmd->add_option("input", args->input, "Input FAP file")->required();
  cmd->add_option("-o,--output", args->output, "Output FAP file (written atomically)")->required();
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
  cmd->callback([args] { runApply(*args); });
}

}  // namespace facemote::cli
