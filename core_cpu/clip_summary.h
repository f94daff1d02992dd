#pragma once
// What `facemote info` reports about a clip: timing, the dialect it was written in, and the range
// of every animated FAP.
#include <string>
#include <vector>

#include "core_cpu/clip.h"

namespace facemote {

// One FAP that is masked in on at least one frame; min/max over the masked-in frames only (the
// values the file holds, not the held ones).
struct FapSummary {
  int fap = 0;
  float min = 0.0f;
  float max = 0.0f;
  int maskedFrames = 0;
};

struct ClipSummary {
  std::string source;  // the path or name shown as the heading
  int frames = 0;
  double fps = 0.0;
  double seconds = 0.0;  // frames / fps
  Dialect dialect;
  int visemeFrames = 0;              // frames with FAP 1 masked in
  int expressionFrames = 0;          // frames with FAP 2 masked in
  std::vector<FapSummary> animated;  // FAPs 3..68 masked in on >= 1 frame, by number
};

// Summarises `clip`, read from `source`.
ClipSummary summarizeClip(const Clip& clip, const std::string& source);
// The human-readable report: a heading, timing, dialect, FAP 1/2 counts and a table of the
// animated FAPs (number, name, unit, min, max, masked frames).
std::string formatSummary(const ClipSummary& summary);

}  // namespace facemote
