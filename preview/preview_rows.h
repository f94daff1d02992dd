#pragma once
// What `facemote preview` draws: rows, each a clip with its label, sampled at times.
#include <string>
#include <vector>

#include "core_cpu/clip.h"
#include "core_cpu/effort.h"

namespace facemote::preview {

struct PreviewRow {
  std::string label;                // the file name, or --label
  std::vector<std::string> detail;  // lines under the label: a sweep job's Effort values
  Clip clip;
};

// The most rows one preview draws.
inline constexpr std::size_t kMaxRows = 32;

// Throws InputError unless there are 1 to kMaxRows rows, each with at least one frame.
void checkRows(const std::vector<PreviewRow>& rows);

// The frame a player shows at `seconds`: the one that started last, the last frame after the
// clip ends, frame 0 before it starts.
int frameAt(const Clip& clip, double seconds);
// The start of the latest last frame among the rows, in seconds.
double lastFrameTime(const std::vector<PreviewRow>& rows);

// "1.2 s": seconds with at most three decimals, as time codes show them.
std::string secondsText(double seconds);

// "space -1  weight 0" and "time -1  flow 0": an Effort as two short lines.
std::vector<std::string> effortLines(const Effort& effort);

// FAPs the preview does not draw (1, 2 and the tongue, 43-47) that some row masks in, in order.
std::vector<int> undrawnFaps(const std::vector<PreviewRow>& rows);
// The one stderr line that lists them: "not drawn: FAP 1 viseme, ... (why)".
std::string undrawnMessage(const std::vector<int>& faps);

// Times for a contact sheet's columns. Each throws InputError naming the option: at most
// kMaxColumns, each within [0, last].
inline constexpr int kMaxColumns = 64;
std::vector<double> everyTimes(double every, double last);
std::vector<double> listedTimes(const std::string& list, double last);
// Six times from 0 to `last`, evenly spaced (one when the clips have one frame).
std::vector<double> defaultTimes(double last);

}  // namespace facemote::preview
