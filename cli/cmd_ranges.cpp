// `facemote ranges CLIPS... -o ranges.json`: each FAP's movement range over a corpus of clips
// (files, or directories of .fap files, not recursive, as sweep takes them), for `--ranges`.
#include <algorithm>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/output_guard.h"
#include "core_cpu/ranges.h"
#include "core_cpu/sweep_plan.h"
#include "core_cpu/text_format.h"

namespace facemote::cli {
namespace {

struct RangesArgs {
  std::vector<std::string> inputs;
  std::string output;
};

void runRanges(const RangesArgs& args) {
  const std::vector<std::string> files = expandClipArguments(args.inputs);
  checkOutputFile(args.output, files);
  std::vector<Clip> clips;
  for (const std::string& file : files) clips.push_back(readFap(file));
  const Ranges ranges = deriveRanges(clips);
  writeOutput(args.output, formatRanges(ranges));
  const auto faps = std::count_if(ranges.range.begin(), ranges.range.end(),
                                  [](const auto& r) { return r.has_value(); });
  // The summary stays out of the way of the ranges when they go to standard output.
  std::FILE* summary = args.output == kStandardOutput ? stderr : stdout;
  std::fprintf(summary, "%s: ranges of %s from %s\n", args.output.c_str(),
               countText(static_cast<std::size_t>(faps), "FAP").c_str(),
               countText(clips.size(), "clip").c_str());
}

}  // namespace

void addRangesCommand(CLI::App& app) {
  auto args = std::make_shared<RangesArgs>();
  CLI::App* cmd = app.add_subcommand(
      "ranges", "Derive each FAP's movement range (min, max of masked-in values) from clips");
  cmd->add_option("clips", args->inputs, "FAP files, or directories of .fap files (not recursive)")
      ->required();
  cmd->add_option("-o,--output", args->output,
                  "Ranges file to write (JSON, atomically), or - for standard output")
      ->required();
  cmd->callback([args] { runRanges(*args); });
}

}  // namespace facemote::cli
