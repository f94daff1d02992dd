#pragma once
// The inputs side by side, in sync, as a video a browser plays: one cell per input, labels above,
// a time code below, at the first input's frame rate.
#include <cairo.h>

#include <string>
#include <vector>

#include "preview/face_draw.h"
#include "preview/face_model.h"
#include "preview/ffmpeg_encoder.h"
#include "preview/preview_rows.h"

namespace facemote::preview {

// Pixel geometry of a frame; width and height are even, as yuv420p needs.
struct VideoLayout {
  static constexpr int kLabelBand = 56;  // the label and two lines of Effort values
  static constexpr int kTimeBand = 24;
  int cell = 0, inputs = 0, width = 0, height = 0;
  CellTransform cellAt(const FaceModel& face, int input) const;
};

// Throws InputError for an odd cell size or a frame wider than 8192 pixels.
VideoLayout videoLayout(int inputs, int cell);

struct VideoTiming {
  double fps = 0;  // the first input's
  int frames = 0;  // until the longest input ends
};

// Throws InputError for rows checkRows refuses, a first input outside 1..1000 fps, or more than
// 1,000,000 frames (inputs at very different frame rates).
VideoTiming videoTiming(const std::vector<PreviewRow>& rows);

// Draws frame `frame`: each input at the frame it shows at time frame / fps.
void drawVideoFrame(cairo_t* cr, const VideoLayout& layout, const FaceModel& face,
                    const std::vector<PreviewRow>& rows, const VideoTiming& timing, int frame);

// Where writing a video spent its time.
struct VideoStats {
  int frames = 0;
  double drawing = 0;  // cairo, in this process
  EncoderTimes encoder;
  double total = 0;
};

// Writes the video to `path` (.mp4: H.264; .webm: VP9) atomically. Throws InputError for
// another extension, std::runtime_error when ffmpeg is missing or fails.
VideoStats writeVideo(const std::string& path, const FaceModel& face,
                      const std::vector<PreviewRow>& rows, int cell);

// The format for a video path's extension, if it is one (.mp4, .webm).
bool videoFormatFor(const std::string& path, VideoFormat& format);

}  // namespace facemote::preview
