// `facemote ranges CLIPS... -o ranges.json`: each FAP's movement range over a corpus of clips
// (files, or directories searched for .fap files), for `facemote apply --ranges`.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.h"
#include "error.h"
#include "fap_io.h"
#include "ranges.h"

namespace facemote::cli {
namespace {

namespace fs = std::filesystem;

struct RangesArgs {
  std::vector<std::string> inputs;
  std::string output;
};

// The files named, and the .fap files under the directories named (sorted, for a stable order).
std::vector<std::string> clipFiles(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& input : inputs) {
    if (!fs::is_directory(input)) {
      files.push_back(input);
      continue;
    }
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(input)) {
      if (e.is_regular_file() && e.path().extension() == ".fap") found.push_back(e.path().string());
    }
    if (found.empty()) throw InputError(input, 0, "no .fap files in this directory");
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

void runRanges(const RangesArgs& args) {
  std::vector<Clip> clips;
  for (const std::string& file : clipFiles(args.inputs)) clips.push_back(readFap(file));
  const Ranges ranges = deriveRanges(clips);
  saveRanges(ranges, args.output);
  const auto faps = std::count_if(ranges.range.begin(), ranges.range.end(),
                                  [](const auto& r) { return r.has_value(); });
  std::printf("%s: ranges of %ld FAPs from %zu clips\n", args.output.c_str(),
              static_cast<long>(faps), clips.size());
}

}  // namespace

void addRangesCommand(CLI::App& app) {
  auto args = std::make_shared<RangesArgs>();
  CLI::App* cmd = app.add_subcommand(
      "ranges", "Derive each FAP's movement range (min, max of masked-in values) from clips");
  cmd->add_option("clips", args->inputs, "FAP files or directories of .fap files")->required();
  cmd->add_option("-o,--output", args->output, "Ranges file to write (JSON, atomically)")
      ->required();
  cmd->callback([args] { runRanges(*args); });
}

}  // namespace facemote::cli
