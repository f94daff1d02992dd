// `facemote conform CLIPS... [--space LIST ... | --preset NAME ... | --count N --seed S]
//  [--device N] [--validate] [--tables DIR] [--ranges FILE] [--caricature K] [--json FILE]`:
// the Vulkan backend against the CPU reference on the user's own device and clips, through the
// public Backend interface; per FAP the worst error against its tolerance (docs/conformance.md)
// and how the written integers differ. Exit 1 on a violation.
#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/backend_choice.h"
#include "cli/commands.h"
#include "cli/parameter_options.h"
#include "core_cpu/conformance.h"
#include "core_cpu/design.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/output_guard.h"
#include "core_cpu/sweep_plan.h"
#include "core_cpu/text_format.h"

namespace facemote::cli {
namespace {

// Parameter sets when none are named: a Sobol' design over the whole cube.
constexpr std::size_t kDefaultCount = 64;

struct ConformArgs {
  std::vector<std::string> clips;
  std::array<std::optional<std::string>, 4> lists;
  std::vector<std::string> presets;
  std::optional<std::string> count, seed;
  std::string json;
  ModelOptions model;
  BackendOptions backend;
};

std::vector<Effort> conformSets(const ConformArgs& args) {
  const bool listed =
      args.presets.size() > 0 || std::any_of(args.lists.begin(), args.lists.end(),
                                             [](const auto& l) { return l.has_value(); });
  if (listed) return parameterSets(args.lists, args.presets);
  Design design;
  design.count = args.count ? parseDesignCount(*args.count, "--count") : kDefaultCount;
  design.seed = args.seed ? parseDesignSeed(*args.seed, "--seed") : 0;
  return drawDesign(design);
}

std::string fapLine(const FapConformance& c) {
  const double share = c.written ? 100.0 * c.differByOne / c.written : 0;
  std::string line = std::to_string(c.fap) + " " + std::string(fapInfo(c.fap).name) + ": worst " +
                     numberText(c.worstError, 3) + " of tolerance " +
                     numberText(c.worstTolerance, 3) + " (" + numberText(c.worstRatio, 3) +
                     "x, job " + std::to_string(c.worstJob) + " frame " +
                     std::to_string(c.worstFrame) + "); written values one count apart " +
                     numberText(share, 3) + "%";
  if (c.differMore > 0) line += ", " + countText(c.differMore, "value") + " further apart";
  return line + (c.violated() ? "  VIOLATION" : "");
}

std::string jsonReport(const ConformanceReport& report, const BackendFacts& device,
                       std::size_t jobs) {
  nlohmann::json faps = nlohmann::json::array();
  for (const FapConformance& c : report.faps()) {
    faps.push_back({{"fap", c.fap},
                    {"name", fapInfo(c.fap).name},
                    {"worst_error", c.worstError},
                    {"tolerance", c.worstTolerance},
                    {"worst_ratio", c.worstRatio},
                    {"job", c.worstJob},
                    {"frame", c.worstFrame},
                    {"samples", c.samples},
                    {"written", c.written},
                    {"differ_by_one", c.differByOne},
                    {"differ_more", c.differMore},
                    {"violated", c.violated()}});
  }
  const nlohmann::json doc{{"version", 2},
                           {"backend", device.name},
                           {"device", device.device},
                           {"driver", device.driver},
                           {"jobs", jobs},
                           {"violated", report.violated()},
                           {"faps", faps}};
  return doc.dump(2) + "\n";
}

void runConform(ConformArgs args) {
  if (!args.json.empty()) {
    std::vector<std::string> inputs = modelFiles(args.model);
    inputs.insert(inputs.end(), args.clips.begin(), args.clips.end());
    checkOutputFile(args.json, inputs);
  }
  const std::vector<Effort> sets = conformSets(args);
  const std::vector<std::string> paths = expandClipArguments(args.clips);
  if (paths.size() * sets.size() > kMaxSweepJobs)
    throw InputError("conform: more than " + countText(kMaxSweepJobs, "job"));
  const Model model = modelFromOptions(args.model);
  std::vector<Clip> clips;
  for (const std::string& path : paths) {
    clips.push_back(readFap(path));
    validateClip(clips.back(), model, path);
  }
  std::vector<Job> jobs;
  for (std::uint32_t c = 0; c < clips.size(); ++c)
    for (const Effort& e : sets) jobs.push_back({c, e});
  if (args.backend.name == "auto") args.backend.name = "vulkan";  // the device is what is checked
  args.backend.masks = MaskPolicy::kKeep;  // the backends themselves, not the CPU post-step
  const std::unique_ptr<Backend> device = makeBackend(args.backend);
  BackendOptions cpu;
  cpu.name = "cpu";
  cpu.masks = MaskPolicy::kKeep;
  const std::unique_ptr<Backend> reference = makeBackend(cpu);
  ConformanceReport report;
  device->run(clips, jobs, model, [&](std::size_t j, const Clip& out) {
    reference->run(clips, std::span(jobs).subspan(j, 1), model, [&](std::size_t, const Clip& ref) {
      report.add(j, clips[jobs[j].clip], jobs[j].effort, model, ref, out);
    });
  });
  const BackendFacts facts = describeBackend(*device);
  for (const FapConformance& c : report.faps()) std::printf("%s\n", fapLine(c).c_str());
  std::printf("conform: %s (%s x %s) on %s (%s): %s\n", countText(jobs.size(), "job").c_str(),
              countText(clips.size(), "clip").c_str(), countText(sets.size(), "set").c_str(),
              facts.name.c_str(), facts.device.c_str(),
              report.violated() ? "VIOLATIONS (see above)" : "every FAP within tolerance");
  std::fflush(stdout);
  if (!args.json.empty()) writeOutput(args.json, jsonReport(report, facts, jobs.size()));
  if (report.violated())
    throw std::runtime_error("conform: the device disagrees with the reference");
}

}  // namespace

void addConformCommand(CLI::App& app) {
  auto args = std::make_shared<ConformArgs>();
  CLI::App* cmd = app.add_subcommand(
      "conform",
      "Check the Vulkan backend against the CPU reference on your clips (exit 1 on a "
      "violation)");
  cmd->add_option("clips", args->clips, "FAP files, or directories of .fap files (not recursive)")
      ->required();
  addParameterListOptions(*cmd, args->lists, args->presets);
  cmd->add_option("--count", args->count,
                  "Parameter sets drawn by a Sobol' design when no list or preset is given "
                  "(default " +
                      std::to_string(kDefaultCount) + ")");
  cmd->add_option("--seed", args->seed, "Seed of the design (default 0)");
  cmd->add_option("--json", args->json, "Also write the report as JSON to FILE");
  addModelOptions(*cmd, args->model);
  addBackendOptions(*cmd, args->backend);
  cmd->callback([args] { runConform(*args); });
}

}  // namespace facemote::cli
