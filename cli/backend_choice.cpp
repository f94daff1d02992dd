#include "cli/backend_choice.h"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <CLI/CLI.hpp>
#include <utility>

#include "core_cpu/error.h"
#include "host/vk/context.h"
#include "host/vk/instance.h"
#include "host/vk/vk_check.h"
#include "host/vulkan_backend.h"

namespace facemote::cli {
namespace {

using Factory = std::function<std::unique_ptr<Backend>(const BackendOptions&)>;

// The Vulkan backend behind `--validate`: fails the run as soon as the layer has said anything.
class ValidatedBackend final : public Backend {
 public:
  explicit ValidatedBackend(std::unique_ptr<vk::VulkanBackend> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  const vk::VulkanBackend& inner() const { return *inner_; }
  void run(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
           const JobSink& sink) override {
    checked(&vk::VulkanBackend::run, clips, jobs, model, sink);
  }
  void runUnheld(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
                 const JobSink& sink) override {
    checked(&vk::VulkanBackend::runUnheld, clips, jobs, model, sink);
  }

 private:
  using Run = void (vk::VulkanBackend::*)(std::span<const Clip>, std::span<const Job>, const Model&,
                                          const JobSink&);
  // `run` of the inner backend, checking the layer's log before each output and after the last.
  void checked(Run run, std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
               const JobSink& sink) {
    ((*inner_).*run)(clips, jobs, model, [&](std::size_t job, const Clip& out) {
      check();
      sink(job, out);
    });
    check();
  }
  void check() const {
    const std::vector<std::string> messages = inner_->context().validationLog()->messages();
    if (messages.empty()) return;
    std::string text =
        "the validation layer reported " + std::to_string(messages.size()) + " message(s):";
    for (const std::string& m : messages) text += "\n  " + m;
    throw std::runtime_error(text);
  }

  std::unique_ptr<vk::VulkanBackend> inner_;
};

// Testing hook (docs/vulkan.md, "Faults"): FACEMOTE_INJECT_FAULT makes the device fail on
// demand, so tests/cli/faults.sh can check what a user sees. Unset, it injects nothing.
vk::FaultInjection faultsFromEnvironment() {
  const char* text = std::getenv("FACEMOTE_INJECT_FAULT");
  return text == nullptr ? vk::FaultInjection{} : vk::parseFaultInjection(text);
}

// chooseAutoBackend, unless FACEMOTE_AUTO_MIN_SAMPLES=N sets where Vulkan starts instead (another
// device's measured crossover; tests reach the Vulkan paths of auto with 0).
AutoChoice autoChoice(const RunSize& size, unsigned cpuThreads) {
  const std::uint64_t samples = size.samples;
  const char* text = std::getenv("FACEMOTE_AUTO_MIN_SAMPLES");
  if (text == nullptr) return chooseAutoBackend(size, cpuThreads);
  const std::string value = text;
  std::uint64_t from = 0;
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), from);
  if (value.empty() || error != std::errc() || end != value.data() + value.size()) {
    throw InputError("FACEMOTE_AUTO_MIN_SAMPLES='" + value + "'; expected a number of samples");
  }
  return {samples >= from ? "vulkan" : "cpu", std::to_string(samples) + " samples; vulkan from " +
                                                  value + " (FACEMOTE_AUTO_MIN_SAMPLES)"};
}

// One line through options.notice, or on stderr.
void say(const BackendOptions& options, const std::string& line) {
  if (options.notice) {
    options.notice(line);
  } else {
    std::fprintf(stderr, "facemote: %s\n", line.c_str());
  }
}

std::string millisecondsSince(std::chrono::steady_clock::time_point start) {
  const std::chrono::duration<double, std::milli> ms = std::chrono::steady_clock::now() - start;
  return std::to_string(static_cast<long long>(std::lround(ms.count()))) + " ms";
}

std::unique_ptr<Backend> makeVulkan(const BackendOptions& options) {
  vk::VulkanOptions v;
  v.context.validation = options.validate;
  v.context.deviceIndex = options.device;
  v.layout = options.layout;
  v.faults = faultsFromEnvironment();
  if (options.heavyHostWork) {  // two sets, each holding what the default's one set holds
    v.chunksInFlight = 2;
    v.maxChunkBytes *= 2;
    v.maxPartsPerChunk *= 2;
  }
  if (options.pipelineCache) v.pipelineCacheDirectory = pipelineCacheDirectory();
  if (options.verbose) {
    v.notice = [options](const std::string& line) { say(options, "vulkan: " + line); };
    if (options.pipelineCache && v.pipelineCacheDirectory.empty()) {
      say(options, "vulkan: pipeline cache: neither XDG_CACHE_HOME nor HOME is set; none kept");
    }
  }
  const auto start = std::chrono::steady_clock::now();
  auto backend = std::make_unique<vk::VulkanBackend>(v);
  if (options.verbose) {
    say(options, "vulkan: instance, device and pipeline cache made in " + millisecondsSince(start));
  }
  if (options.validate) return std::make_unique<ValidatedBackend>(std::move(backend));
  return backend;
}

// The CPU reference below the crossover; else Vulkan when a device can be made, else the CPU
// reference, with one notice saying why.
std::unique_ptr<Backend> makeAuto(const BackendOptions& options) {
  if (options.device) return makeVulkan(options);  // a named device is not optional
  if (options.size) {
    const AutoChoice choice = autoChoice(*options.size, options.cpuThreads);
    if (options.verbose) say(options, "backend auto: " + choice.name + ": " + choice.reason);
    if (choice.name == "cpu") return std::make_unique<CpuBackend>(options.cpuThreads);
  }
  try {
    return makeVulkan(options);
  } catch (const vk::DeviceError& e) {
    say(options, std::string("Vulkan is unavailable (") + e.what() + "); using the CPU reference");
    return std::make_unique<CpuBackend>(options.cpuThreads);
  }
}

const std::vector<std::pair<std::string, Factory>>& factories() {
  static const std::vector<std::pair<std::string, Factory>> kFactories{
      {"auto", makeAuto},
      {"cpu",
       [](const BackendOptions& options) {
         return std::make_unique<CpuBackend>(options.cpuThreads);
       }},
      {"vulkan", makeVulkan},
  };
  return kFactories;
}

}  // namespace

std::filesystem::path pipelineCacheDirectory() {
  const char* enabled = std::getenv("FACEMOTE_PIPELINE_CACHE");
  const std::string flag = enabled == nullptr ? "1" : enabled;
  if (flag != "0" && flag != "1") {
    throw InputError("FACEMOTE_PIPELINE_CACHE='" + flag + "'; expected 0 (off) or 1 (on)");
  }
  if (flag == "0") return {};
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  if (xdg != nullptr && std::filesystem::path(xdg).is_absolute()) {
    return std::filesystem::path(xdg) / "facemote";
  }
  const char* home = std::getenv("HOME");
  if (home == nullptr || *home == '\0') return {};
  return std::filesystem::path(home) / ".cache" / "facemote";
}

std::vector<std::string> backendNames() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : factories()) names.push_back(name);
  return names;
}

std::unique_ptr<Backend> makeBackend(const BackendOptions& options) {
  std::string known;
  for (const auto& [candidate, factory] : factories()) {
    if (candidate != options.name) {
      known += (known.empty() ? "" : ", ") + candidate;
      continue;
    }
    std::unique_ptr<Backend> backend = factory(options);
    if (options.masks == MaskPolicy::kKeep) return backend;
    return std::make_unique<WidenedMasksBackend>(std::move(backend));
  }
  throw InputError("unknown backend '" + options.name + "'; expected one of: " + known);
}

std::unique_ptr<Backend> makeBackendFor(BackendOptions options, std::span<const Clip> clips,
                                        std::span<const Job> jobs) {
  options.size = runSize(clips, jobs);
  return makeBackend(options);
}

BackendFacts describeBackend(const Backend& backend) {
  const Backend* inner = &backend;  // under the wrappers makeBackend may add
  if (const auto* widened = dynamic_cast<const WidenedMasksBackend*>(inner))
    inner = &widened->inner();
  const auto* vulkan = dynamic_cast<const vk::VulkanBackend*>(inner);
  if (const auto* validated = dynamic_cast<const ValidatedBackend*>(inner))
    vulkan = &validated->inner();
  if (vulkan == nullptr) return {backend.name(), "the scalar CPU reference", ""};
  const vk::DeviceInfo& info = vulkan->context().info();
  return {
      backend.name(), info.name,
      info.driverName + " " + info.driverInfo + ", Vulkan " + vk::versionString(info.apiVersion)};
}

void addBackendOptions(CLI::App& cmd, BackendOptions& options) {
  cmd.add_option("--backend", options.name,
                 "Backend: " + CLI::detail::join(backendNames()) +
                     " (auto: cpu for small runs, by the measured cost of each; else vulkan when "
                     "a device can be made, else cpu)")
      ->capture_default_str();
  cmd.add_option("--device", options.device, "Vulkan device index (facemote devices)");
  cmd.add_flag("--validate", options.validate,
               "Vulkan validation layer on; any message fails the command");
  cmd.add_option_function<std::string>(
      "--layout", [&options](const std::string& name) { options.layout = parseLayout(name); },
      "Vulkan data layout: auto (default), channel or interleaved");
  cmd.add_option_function<std::string>(
      "--masks",
      [&options](const std::string& text) { options.masks = parseMaskPolicy(text, "--masks"); },
      "widen (default: mask in every frame the output changes, so every player shows the same) "
      "or keep (the input's masks)");
  cmd.add_flag("--verbose", options.verbose,
               "Say what --backend auto picked and why, and where the Vulkan setup's time went");
  cmd.add_flag("--no-pipeline-cache{false}", options.pipelineCache,
               "Neither read nor write the Vulkan pipeline cache ($XDG_CACHE_HOME/facemote; also "
               "FACEMOTE_PIPELINE_CACHE=0)");
}

vk::DataLayout parseLayout(const std::string& name) {
  if (const std::optional<vk::DataLayout> layout = vk::layoutFromName(name)) return *layout;
  throw InputError("unknown layout '" + name + "'; expected one of: auto, channel, interleaved");
}

void addModelOptions(CLI::App& cmd, ModelOptions& options) {
  cmd.add_option("--tables", options.tablesDir,
                 "Directory with primary.json, secondary.json, constants.json (docs/tables.md)");
  cmd.add_option("--ranges", options.rangesFile,
                 "Movement ranges of the face model (facemote ranges)");
  cmd.add_option("--caricature", options.caricature, "Let movements exceed the ranges by K >= 1");
}

std::vector<std::string> modelFiles(const ModelOptions& options) {
  std::vector<std::string> files;
  if (!options.tablesDir.empty()) {
    for (const std::string& file : tableFiles(options.tablesDir)) files.push_back(file);
  }
  if (!options.rangesFile.empty()) files.push_back(options.rangesFile);
  return files;
}

Model modelFromOptions(const ModelOptions& options) {
  const auto& [tablesDir, rangesFile, caricature] = options;
  Model model{tablesDir.empty() ? defaultTables() : loadTables(tablesDir), std::nullopt};
  if (caricature && rangesFile.empty()) {
    throw InputError("--caricature needs --ranges (it scales the model's movement ranges)");
  }
  if (!rangesFile.empty()) {
    model.ranges = loadRanges(rangesFile);
    model.ranges->caricature = caricature.value_or(1.0);
    validateCaricature(model.ranges->caricature);
  }
  return model;
}

}  // namespace facemote::cli
