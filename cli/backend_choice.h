#pragma once
// What the shared CLI options choose: the backend (`--backend NAME --device N --validate
// --layout L`; adding one is a line in backend_choice.cpp) and the model (`--tables DIR
// --ranges FILE --caricature K`), for every command that runs jobs (`apply`, `sweep`).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cli/auto_choice.h"
#include "core_cpu/batch.h"
#include "core_cpu/mask_widening.h"
#include "host/vulkan_options.h"

namespace CLI {
class App;
}

namespace facemote::cli {

// How to make a backend: `--backend`, `--device`, `--validate`, `--layout`, `--verbose`,
// `--no-pipeline-cache`.
struct BackendOptions {
  // "auto" (the CPU reference below the crossover for `size`, chooseAutoBackend; else vulkan
  // when a device can be made, else cpu, saying so once through `notice`), "cpu" or "vulkan".
  std::string name = "auto";
  // The samples and jobs the run will make (runSize); unknown: auto takes vulkan when it can.
  std::optional<RunSize> size;
  bool verbose = false;       // `--verbose`: auto's choice, the device's setup, the pipelines
  bool pipelineCache = true;  // off with `--no-pipeline-cache` or FACEMOTE_PIPELINE_CACHE=0
  std::optional<std::uint32_t> device;             // `--device N` (vulkan)
  bool validate = false;                           // validation layer; any message fails
  vk::DataLayout layout = vk::DataLayout::kAuto;   // `--layout` (vulkan)
  std::function<void(const std::string&)> notice;  // default: a line on stderr
  // `--masks`: widen each output's masks (WidenedMasksBackend, docs/algorithm.md) or keep them.
  MaskPolicy masks = MaskPolicy::kWiden;
  // The CPU reference's threads (CpuBackend): sweep's and augment's --threads; 1 elsewhere.
  unsigned cpuThreads = 1;
  // Whether the run's own host work (the NumPy writer's rows, hashes and writes) is large beside
  // the device's: then Vulkan keeps two chunks in flight, each set with the budget one set has by
  // default, so that the writer fills what lavapipe's threads leave idle (docs/performance.md,
  // "Two chunks in flight for NumPy runs").
  bool heavyHostWork = false;
};

// The directory the CLI keeps the pipeline cache in: $XDG_CACHE_HOME/facemote (an absolute
// XDG_CACHE_HOME), else $HOME/.cache/facemote; empty when FACEMOTE_PIPELINE_CACHE=0 or neither
// is set. Throws InputError when FACEMOTE_PIPELINE_CACHE is neither 0 nor 1.
std::filesystem::path pipelineCacheDirectory();

// Names makeBackend accepts, in the order `--help` lists them.
std::vector<std::string> backendNames();
// The backend `options` name, wrapped in WidenedMasksBackend unless `masks` is kKeep; throws
// InputError for an unknown name or a bad `--device`, and vk::DeviceError when "vulkan" was asked
// for and no device can be made. With `validate`, a run throws (before handing over any further
// output) once the layer has reported anything.
std::unique_ptr<Backend> makeBackend(const BackendOptions& options);
// makeBackend for a run of `jobs` over `clips`: `options` with size = runSize(clips, jobs).
std::unique_ptr<Backend> makeBackendFor(BackendOptions options, std::span<const Clip> clips,
                                        std::span<const Job> jobs);
// What a run's provenance says of its backend.
struct BackendFacts {
  std::string name;    // "cpu", "vulkan"
  std::string device;  // "llvmpipe (LLVM 15.0.6, 256 bits)", "the scalar CPU reference"
  std::string driver;  // "llvmpipe Mesa 22.3.6 (LLVM 15.0.6), Vulkan 1.3.230"; "" on the CPU
};
// The facts of a backend makeBackend made.
BackendFacts describeBackend(const Backend& backend);
// What the model options name: `--tables DIR`, `--ranges FILE`, `--caricature K`.
struct ModelOptions {
  std::string tablesDir;             // the defaults if empty
  std::string rangesFile;            // no ranges if empty
  std::optional<double> caricature;  // 1 if absent
};
// Adds --tables, --ranges and --caricature to `cmd`, filling `options` (which must outlive the
// parse); every command that runs jobs uses the same flags.
void addModelOptions(CLI::App& cmd, ModelOptions& options);
// The files the model options read (the tables and the ranges), for the commands' refusal to
// write over their inputs.
std::vector<std::string> modelFiles(const ModelOptions& options);
// The model `options` name. Throws InputError for bad files, a caricature below 1, or a
// caricature without ranges.
Model modelFromOptions(const ModelOptions& options);
// Adds --backend, --device, --validate, --layout, --masks, --verbose and --no-pipeline-cache to
// `cmd`, filling `options` (which
// must outlive the parse); every command that runs jobs uses the same flags.
void addBackendOptions(CLI::App& cmd, BackendOptions& options);
// Parses `--layout` ("auto", "channel", "interleaved"); throws InputError otherwise.
vk::DataLayout parseLayout(const std::string& name);

}  // namespace facemote::cli
