#include "core_cpu/clip_summary.h"

#include <algorithm>
#include <cstdio>

namespace facemote {
namespace {

int maskedFrameCount(const Clip& clip, int fap) {
  int count = 0;
  for (int f = 0; f < clip.frames; ++f) count += clip.masked(f, fap) ? 1 : 0;
  return count;
}

// Min and max over the masked-in frames; the caller knows there is at least one.
FapSummary summarizeFap(const Clip& clip, int fap) {
  FapSummary s;
  s.fap = fap;
  bool first = true;
  for (int f = 0; f < clip.frames; ++f) {
    if (!clip.masked(f, fap)) continue;
    const float v = clip.value(f, fap);
    s.min = first ? v : std::min(s.min, v);
    s.max = first ? v : std::max(s.max, v);
    first = false;
    ++s.maskedFrames;
  }
  return s;
}

// "%.7g": a float's significant digits, so 0.25 prints as 0.25 and 1024 as 1024.
std::string number(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string describeDialect(const Dialect& d) {
  return std::to_string(d.maskWidth) + "-entry masks, " +
         (d.decimals ? "decimal values" : "integer values") + ", " +
         (d.comments ? "comments" : "no comments") + ", " + (d.crlf ? "CRLF" : "LF") +
         " line endings, " + (d.trailingSpaces ? "trailing spaces" : "no trailing spaces");
}

std::string tableRow(const FapSummary& s) {
  const FapInfo& info = fapInfo(s.fap);
  char row[160];
  std::snprintf(row, sizeof row, "  %3d  %-22.*s %-6.*s %9s %9s %7d\n", s.fap,
                static_cast<int>(info.name.size()), info.name.data(),
                static_cast<int>(unitName(info.unit).size()), unitName(info.unit).data(),
                number(s.min, 7).c_str(), number(s.max, 7).c_str(), s.maskedFrames);
  return row;
}

}  // namespace

ClipSummary summarizeClip(const Clip& clip, const std::string& source) {
  ClipSummary s;
  s.source = source;
  s.frames = clip.frames;
  s.fps = clip.fps;
  s.seconds = clip.fps > 0.0 ? clip.frames / clip.fps : 0.0;
  s.dialect = clip.dialect;
  s.visemeFrames = maskedFrameCount(clip, 1);
  s.expressionFrames = maskedFrameCount(clip, 2);
  for (int fap = 3; fap <= kFapCount; ++fap) {
    if (maskedFrameCount(clip, fap) > 0) s.animated.push_back(summarizeFap(clip, fap));
  }
  return s;
}

std::string formatSummary(const ClipSummary& s) {
  std::string out = s.source + "\n";
  out += "  frames: " + std::to_string(s.frames) + "\n";
  out += "  fps: " + number(s.fps, 10) + "\n";
  out += "  duration: " + number(s.seconds, 6) + " s\n";
  out += "  dialect: " + describeDialect(s.dialect) + "\n";
  out += "  viseme (FAP 1) masked frames: " + std::to_string(s.visemeFrames) + "\n";
  out += "  expression (FAP 2) masked frames: " + std::to_string(s.expressionFrames) + "\n";
  out += "  animated FAPs: " + std::to_string(s.animated.size()) + "\n";
  if (s.animated.empty()) return out;
  char head[160];
  std::snprintf(head, sizeof head, "  %3s  %-22s %-6s %9s %9s %7s\n", "FAP", "name", "unit", "min",
                "max", "frames");
  out += head;
  for (const FapSummary& f : s.animated) out += tableRow(f);
  return out;
}

}  // namespace facemote
