#include "cli/output_format.h"

#include <CLI/CLI.hpp>
#include <utility>

#include "cli/npy_sink.h"
#include "cli/provenance.h"
#include "core_cpu/error.h"

namespace facemote::cli {

void addClipAndOutputOptions(CLI::App& cmd, std::vector<std::string>& clips, std::string& output) {
  cmd.add_option("clips", clips, "FAP files, or directories of .fap files (not recursive)")
      ->required();
  cmd.add_option("-o,--output", output, "Output directory (new, or without a manifest)")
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
                        std::span<const std::string> inputs, std::span<const std::string> clipDirs,
                        const std::string& what) {
  if (format == OutputFormat::kNpy) {
    checkNpyOutputs(dir, inputs);
  } else {
    checkFapOutputs(dir, inputs, clipDirs, what);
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

void runToFormat(const JobPlan& plan, Backend& backend, const Model& model,
                 const ModelOptions& modelOptions, OutputFormat format, const std::string& dir,
                 OutputNamer name, const std::string& command, nlohmann::ordered_json design) {
  nlohmann::ordered_json description = provenance(backend, modelOptions);
  description["command"] = command;
  description["design"] = std::move(design);
  RunHooks hooks;
  hooks.command = command;
  hooks.outputDir = dir;
  runJobs(plan, backend, model,
          formatSink(format, dir, plan, std::move(name), backend.name(), std::move(description)),
          hooks);
}

}  // namespace facemote::cli
