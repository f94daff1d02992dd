#include "preview/video.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "core_cpu/error.h"
#include "core_cpu/text_format.h"
#include "plot/cairo_output.h"

namespace facemote::preview {
namespace {

constexpr int kMaxWidth = 8192;
constexpr double kMaxFrames = 1'000'000;
constexpr double kMinFps = 1;  // what browsers and ffmpeg's muxers take without complaint
constexpr double kMaxFps = 1000;
using Clock = std::chrono::steady_clock;

void drawLabels(cairo_t* cr, const VideoLayout& layout, const std::vector<PreviewRow>& rows) {
  for (int i = 0; i < layout.inputs; ++i) {
    const double centre = i * layout.cell + layout.cell / 2.0, width = layout.cell - 8.0;
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    setFont(cr, 13, true);
    drawText(cr, fitText(cr, rows[i].label, width), centre, 12, 0.5, 0.5);
    setFont(cr, 11, false);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    for (std::size_t line = 0; line < rows[i].detail.size() && line < 2; ++line) {
      drawText(cr, fitText(cr, rows[i].detail[line], width), centre, 29 + 14.0 * line, 0.5, 0.5);
    }
  }
}

}  // namespace

CellTransform VideoLayout::cellAt(const FaceModel& face, int input) const {
  return fitCell(face, input * cell, kLabelBand, cell);
}

VideoLayout videoLayout(int inputs, int cell) {
  if (cell % 2 != 0)
    throw InputError("--size: a video needs an even cell size, found " + std::to_string(cell));
  const long long width = static_cast<long long>(inputs) * cell;
  if (inputs < 1 || width > kMaxWidth) {
    throw InputError("preview: " + countText(static_cast<std::size_t>(inputs), "input") + " of " +
                     std::to_string(cell) + " px make a video " + std::to_string(width) +
                     " px wide; at most 8192: use a smaller --size or fewer inputs");
  }
  return {cell, inputs, static_cast<int>(width),
          VideoLayout::kLabelBand + cell + VideoLayout::kTimeBand};
}

VideoTiming videoTiming(const std::vector<PreviewRow>& rows) {
  checkRows(rows);
  VideoTiming t{rows.front().clip.fps, 1};
  if (!(t.fps >= kMinFps && t.fps <= kMaxFps)) {
    throw InputError(rows.front().label, 0,
                     "has " + std::to_string(t.fps) +
                         " fps; a video takes its rate from the first input, 1 to 1000 fps");
  }
  double frames = 1;
  for (const PreviewRow& r : rows) {
    frames = std::max(frames, std::ceil(r.clip.frames / r.clip.fps * t.fps - 1e-9));
  }
  if (frames > kMaxFrames) {
    throw InputError("preview: the video would have " + std::to_string(frames) +
                     " frames at the first input's " + std::to_string(t.fps) +
                     " fps; at most 1000000");
  }
  t.frames = static_cast<int>(frames);
  return t;
}

void drawVideoFrame(cairo_t* cr, const VideoLayout& layout, const FaceModel& face,
                    const std::vector<PreviewRow>& rows, const VideoTiming& timing, int frame) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  drawLabels(cr, layout, rows);
  const double t = frame / timing.fps;
  for (int i = 0; i < layout.inputs; ++i) {
    const Clip& clip = rows[i].clip;
    drawFace(cr, face, poseFace(face, fapValuesAt(clip, frameAt(clip, t))), layout.cellAt(face, i));
  }
  setFont(cr, 12, false);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  // Frames count from 0, as in FAP files.
  const std::string code = secondsText(t) + "   frame " + std::to_string(frame) + " of 0.." +
                           std::to_string(timing.frames - 1);
  drawText(cr, code, layout.width / 2.0, layout.height - VideoLayout::kTimeBand / 2.0, 0.5, 0.5);
}

bool videoFormatFor(const std::string& path, VideoFormat& format) {
  const std::string ext = lowerExtension(path);
  if (ext == ".mp4") format = VideoFormat::kMp4;
  if (ext == ".webm") format = VideoFormat::kWebm;
  return ext == ".mp4" || ext == ".webm";
}

VideoStats writeVideo(const std::string& path, const FaceModel& face,
                      const std::vector<PreviewRow>& rows, int cell) {
  const auto start = Clock::now();
  VideoFormat format;
  if (!videoFormatFor(path, format)) throw InputError(path, 0, "expected a .mp4 or .webm file");
  const VideoLayout layout = videoLayout(static_cast<int>(rows.size()), cell);
  const VideoTiming timing = videoTiming(rows);
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, layout.width, layout.height),
                     cairo_surface_destroy);
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS ||
      cairo_image_surface_get_stride(surface.get()) != layout.width * 4) {
    throw std::runtime_error(path + ": cairo cannot make a " + std::to_string(layout.width) + "x" +
                             std::to_string(layout.height) + " frame");
  }
  FfmpegEncoder encoder(path, format, layout.width, layout.height, timing.fps);
  VideoStats stats;
  for (int f = 0; f < timing.frames; ++f) {
    const auto drawStart = Clock::now();
    {
      CairoPtr cr(cairo_create(surface.get()), cairo_destroy);
      drawVideoFrame(cr.get(), layout, face, rows, timing, f);
    }
    cairo_surface_flush(surface.get());
    stats.drawing += std::chrono::duration<double>(Clock::now() - drawStart).count();
    encoder.writeFrame(cairo_image_surface_get_data(surface.get()));
  }
  encoder.finish();
  stats.frames = timing.frames;
  stats.encoder = encoder.times();
  stats.total = std::chrono::duration<double>(Clock::now() - start).count();
  return stats;
}

}  // namespace facemote::preview
