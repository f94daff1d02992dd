// `facemote plot IN.fap [MORE.fap ...] --fap open_jaw,raise_l_cornerlip -o FILE.svg|.png`.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/output_guard.h"
#include "plot/plot.h"

namespace facemote::cli {
namespace {

struct PlotArgs {
  std::vector<std::string> files;
  std::string faps;
  std::string output;
  std::string title = "FAP value vs time";
};

void runPlot(const PlotArgs& args) {
  const std::vector<int> faps = parseFapList(args.faps);
  checkOutputFile(args.output, args.files);
  std::vector<Clip> clips;
  clips.reserve(args.files.size());
  for (const std::string& path : args.files) clips.push_back(readFap(path));
  std::vector<PlotSeries> series;
  for (size_t i = 0; i < clips.size(); ++i) {
    series.push_back({std::filesystem::path(args.files[i]).filename().string(), &clips[i]});
  }
  plotChannels(series, faps, args.output, args.title);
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
  cmd->callback([args] { runPlot(*args); });
}

}  // namespace facemote::cli
