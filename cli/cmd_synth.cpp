// `facemote synth -o DIR [--count N --seed S --frames F]`: writes the generator's default clips.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <system_error>
#include <vector>

#include "cli/commands.h"
#include "cli/output_options.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/output_guard.h"
#include "core_cpu/synth.h"

namespace facemote::cli {
namespace {

struct SynthArgs {
  std::string dir;
  int count = 8;
  uint64_t seed = 1;
  int frames = 250;
  WriteDialect dialect = WriteDialect::kStandard;
};

// DIR/synth_000.fap, DIR/synth_001.fap, ...
std::vector<std::string> outputPaths(const SynthArgs& args) {
  std::vector<std::string> paths;
  for (int i = 0; i < args.count; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "synth_%03d.fap", i);
    paths.push_back((std::filesystem::path(args.dir) / name).string());
  }
  return paths;
}

void runSynth(const SynthArgs& args) {
  const std::vector<std::string> paths = outputPaths(args);
  std::error_code ec;
  if (std::filesystem::is_directory(args.dir, ec)) {
    for (const std::string& path : paths) checkOutputFile(path, {});
  }
  std::filesystem::create_directories(args.dir, ec);
  if (ec) throw InputError(args.dir, 0, "cannot create directory: " + ec.message());
  const std::vector<Clip> clips = synthesizeCorpus(args.count, args.seed, args.frames);
  FapFormatter formatter(args.dialect);
  for (size_t i = 0; i < clips.size(); ++i) {
    writeFileAtomic(paths[i], formatter.format(clips[i], paths[i]));
    std::printf("%s  %s\n", paths[i].c_str(), clips[i].name.c_str());
  }
}

}  // namespace

void addSynthCommand(CLI::App& app) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand(
      "synth", "Write deterministic synthetic FAP clips (25 fps) to DIR/synth_000.fap ...");
  cmd->add_option("-o,--output", args->dir, "Output directory (created if missing)")->required();
  cmd->add_option("--count", args->count, "Number of clips")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Corpus seed; the same seed writes the same files")
      ->capture_default_str();
  cmd->add_option("--frames", args->frames, "Frames per clip")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  addDialectOption(*cmd, args->dialect);
  cmd->callback([args] { runSynth(*args); });
}

}  // namespace facemote::cli
