// `facemote preview INPUTS... -o sheet.png|.svg|clip.mp4|.webm [--label TEXT ...] [--every S |
//  --at T1,T2] [--size PX] [--face FILE] [--jobs LIST | --where COND]`: FAP clips drawn as a
// face, side by side. docs/preview.md.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/output_guard.h"
#include "preview/contact_sheet.h"
#include "preview/sweep_rows.h"
#include "preview/video.h"

namespace facemote::cli {
namespace {

namespace fs = std::filesystem;
using namespace facemote::preview;

struct PreviewArgs {
  std::vector<std::string> inputs;
  std::string output;
  std::vector<std::string> labels;
  std::optional<double> every;
  std::optional<std::string> at;
  int size = 256;
  std::optional<std::string> face;
  std::optional<std::string> jobs;
  std::optional<std::string> where;
};

// The rows to draw: one sweep directory's jobs, or FAP files as given.
std::vector<RowSource> rowSources(const PreviewArgs& args) {
  std::error_code ec;
  if (args.inputs.size() == 1 && fs::is_directory(args.inputs[0], ec)) {
    return sweepRows(args.inputs[0], args.jobs, args.where);
  }
  if (args.jobs || args.where) {
    throw InputError("--jobs and --where pick jobs of a sweep directory: give one DIR alone");
  }
  std::vector<RowSource> rows;
  for (const std::string& path : args.inputs) {
    if (fs::is_directory(path, ec)) {
      throw InputError(path, 0, "is a directory: give one sweep directory alone, or FAP files");
    }
    rows.push_back({path, fs::path(path).filename().string(), {}});
  }
  if (rows.size() > kMaxRows) throw InputError("preview: at most 32 inputs");
  return rows;
}

std::vector<PreviewRow> readRows(const std::vector<RowSource>& sources,
                                 const std::vector<std::string>& labels) {
  if (!labels.empty() && labels.size() != sources.size()) {
    throw InputError("--label: given " + std::to_string(labels.size()) + " times for " +
                     std::to_string(sources.size()) + " rows; give one per row or none");
  }
  std::vector<PreviewRow> rows;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    PreviewRow row{labels.empty() ? sources[i].label : labels[i], {}, readFap(sources[i].path)};
    if (row.clip.frames < 1) throw InputError(sources[i].path, 0, "has no frames to draw");
    if (sources[i].effort) row.detail = effortLines(*sources[i].effort);
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<double> sheetTimes(const PreviewArgs& args, double last) {
  if (args.every && args.at) throw InputError("preview: give --every or --at, not both");
  if (args.every) return everyTimes(*args.every, last);
  if (args.at) return listedTimes(*args.at, last);
  return defaultTimes(last);
}

void runPreview(const PreviewArgs& args) {
  if (args.size < 32 || args.size > 1024) {
    throw InputError("--size: expected a cell size from 32 to 1024 pixels, found " +
                     std::to_string(args.size));
  }
  const std::vector<RowSource> sources = rowSources(args);
  std::vector<std::string> inputs;
  for (const RowSource& s : sources) inputs.push_back(s.path);
  std::error_code ec;
  if (fs::is_directory(args.inputs[0], ec)) {
    inputs.push_back((fs::path(args.inputs[0]) / "manifest.jsonl").string());
  }
  if (args.face) inputs.push_back(*args.face);
  if (args.output == kStandardOutput) throw InputError("preview: -o needs a file name, not -");
  checkOutputFile(args.output, inputs);
  const FaceModel face = args.face ? loadFaceModel(*args.face) : defaultFaceModel();
  const std::vector<PreviewRow> rows = readRows(sources, args.labels);
  const std::vector<int> undrawn = undrawnFaps(rows);
  VideoFormat format;
  if (videoFormatFor(args.output, format)) {
    if (args.every || args.at) {
      throw InputError(
          "--every and --at choose a contact sheet's columns; a video shows every frame");
    }
    if (!undrawn.empty()) std::fprintf(stderr, "preview: %s\n", undrawnMessage(undrawn).c_str());
    writeVideo(args.output, face, rows, args.size);
    return;
  }
  const std::vector<double> times = sheetTimes(args, lastFrameTime(rows));
  if (!undrawn.empty()) std::fprintf(stderr, "preview: %s\n", undrawnMessage(undrawn).c_str());
  writeSheet(args.output, face, rows, times, args.size);
}

}  // namespace

void addPreviewCommand(CLI::App& app) {
  auto args = std::make_shared<PreviewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "preview", "Draw FAP clips as a face: a contact sheet (PNG, SVG) or a video (MP4, WebM)");
  cmd->add_option("inputs", args->inputs, "FAP files, or one sweep directory")->required();
  cmd->add_option("-o,--output", args->output, "sheet.png, sheet.svg, clip.mp4 or clip.webm")
      ->required();
  cmd->add_option("--label", args->labels, "A row's label, once per row (default: file names)")
      ->allow_extra_args(false);
  cmd->add_option("--every", args->every, "Sheet columns every SECONDS from 0");
  cmd->add_option("--at", args->at, "Sheet columns at these times, T1,T2,... seconds");
  cmd->add_option("--size", args->size, "Cell size in pixels (32..1024; even for video)")
      ->capture_default_str();
  cmd->add_option("--face", args->face, "Face model JSON (default: the embedded face)");
  cmd->add_option("--jobs", args->jobs, "With a sweep DIR: these jobs, e.g. 0,5,9");
  cmd->add_option("--where", args->where, "With a sweep DIR: jobs where e.g. time=-1,flow=0");
  cmd->callback([args] { runPreview(*args); });
}

}  // namespace facemote::cli
