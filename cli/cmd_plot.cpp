// `facemote plot IN.fap [MORE.fap ...] --fap open_jaw,raise_l_cornerlip -o FILE.svg|.png
//  [--label NAME ...] [--envelope | --curves]`.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/output_guard.h"
#include "core_cpu/text_format.h"
#include "plot/plot.h"

namespace facemote::cli {
namespace {

struct PlotArgs {
  std::vector<std::string> files;
  std::string faps;
  std::string output;
  std::string title = "FAP value vs time";
  std::vector<std::string> labels;  // one per file, or none (the file names)
  bool envelope = false;
  bool curves = false;
};

// Curves for a few files, the envelope above kMaxAutoCurves, unless told.
PlotStyle styleFor(const PlotArgs& args) {
  if (args.envelope) return PlotStyle::kEnvelope;
  if (args.curves) return PlotStyle::kCurves;
  return args.files.size() > kMaxAutoCurves ? PlotStyle::kEnvelope : PlotStyle::kCurves;
}

std::string labelOf(const PlotArgs& args, std::size_t i) {
  if (!args.labels.empty()) return args.labels[i];
  return std::filesystem::path(args.files[i]).filename().string();
}

void runPlot(const PlotArgs& args) {
  const std::vector<int> faps = parseFapList(args.faps);
  if (!args.labels.empty() && args.labels.size() != args.files.size()) {
    throw InputError("--label: given " + countText(args.labels.size(), "time") + " for " +
                     countText(args.files.size(), "file") + "; give one per file or none");
  }
  checkOutputFile(args.output, args.files);
  std::vector<Clip> clips;
  clips.reserve(args.files.size());
  for (const std::string& path : args.files) clips.push_back(readFap(path));
  std::vector<PlotSeries> series;
  for (size_t i = 0; i < clips.size(); ++i) {
    series.push_back({labelOf(args, i), &clips[i]});
  }
  plotChannels(series, faps, args.output, args.title, styleFor(args));
}

}  // namespace

void addPlotCommand(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plot", "Plot FAP channels over time, one panel per FAP, one curve per file (SVG or PNG)");
  cmd->add_option("files", args->files, "FAP files")->required();
  cmd->add_option("--fap", args->faps,
                  "Comma-separated FAP names or numbers (see `facemote info FILE`)")
      ->required();
  cmd->add_option("-o,--output", args->output, "Output file, .svg or .png")->required();
  cmd->add_option("--title", args->title, "Plot title")->capture_default_str();
  cmd->add_option("--label", args->labels, "Legend name of each file, in order (repeatable)")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  CLI::Option* envelope =
      cmd->add_flag("--envelope", args->envelope,
                    "Draw the min-max band and mean of all files (default above " +
                        std::to_string(kMaxAutoCurves) + " files)");
  cmd->add_flag("--curves", args->curves, "Draw one curve per file, however many")
      ->excludes(envelope);
  cmd->callback([args] { runPlot(*args); });
}

}  // namespace facemote::cli
