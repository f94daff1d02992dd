#include "core_cpu/clip_compare.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core_cpu/fap_table.h"
#include "core_cpu/text_format.h"

namespace facemote {
namespace {

// Frame `frame` differs and `previous` was the last one that did: extends or opens a span, and
// lists the first kMaxListedSpans.
void addDifferingFrame(FapDifference& d, int frame, int previous, std::size_t& spanCount) {
  const bool continues = previous == frame - 1;
  if (!continues) ++spanCount;
  if (spanCount > kMaxListedSpans) return;
  if (continues) {
    d.spans.back().second = frame;
  } else {
    d.spans.emplace_back(frame, frame);
  }
}

FapDifference compareFap(const Clip& a, const Clip& b, int fap, int frames) {
  FapDifference d;
  d.fap = fap;
  double sum = 0;
  int previous = -2;
  std::size_t spanCount = 0;
  for (int f = 0; f < frames; ++f) {
    const double diff = std::abs(static_cast<double>(a.value(f, fap)) - b.value(f, fap));
    const bool maskDiffers = a.masked(f, fap) != b.masked(f, fap);
    sum += diff;
    if (diff > d.maxDiff) std::tie(d.maxDiff, d.maxFrame) = std::pair{diff, f};
    d.valueFrames += diff > 0;
    d.maskFrames += maskDiffers;
    if (diff == 0 && !maskDiffers) continue;
    addDifferingFrame(d, f, previous, spanCount);
    previous = f;
  }
  d.moreSpans = spanCount - d.spans.size();
  d.meanDiff = frames > 0 ? sum / frames : 0;
  return d;
}

bool fieldsDiffer(const Clip& a, const Clip& b, int f) {
  for (int fap : {1, 2})
    if (a.masked(f, fap) != b.masked(f, fap)) return true;
  if (a.masked(f, 1) && a.viseme(f) != b.viseme(f)) return true;
  return a.masked(f, 2) && a.expression(f) != b.expression(f);
}

std::string spansText(const FapDifference& d) {
  std::string text;
  for (const auto& [first, last] : d.spans) {
    text += (text.empty() ? "" : ", ") + std::to_string(first);
    if (last > first) text += "-" + std::to_string(last);
  }
  if (d.moreSpans > 0) text += " and " + countText(d.moreSpans, "more span");
  return text;
}

}  // namespace

ClipDifference compareClipValues(const Clip& a, const Clip& b) {
  ClipDifference d;
  std::tie(d.framesA, d.framesB, d.fpsA, d.fpsB) = std::tuple{a.frames, b.frames, a.fps, b.fps};
  const int frames = std::min(a.frames, b.frames);
  for (int f = 0; f < frames; ++f) d.fieldFrames += fieldsDiffer(a, b, f);
  for (int fap = 3; fap <= kFapCount; ++fap) {
    FapDifference diff = compareFap(a, b, fap, frames);
    if (diff.valueFrames > 0 || diff.maskFrames > 0) d.faps.push_back(std::move(diff));
  }
  return d;
}

std::string formatDifference(const ClipDifference& d, const std::string& nameA,
                             const std::string& nameB) {
  if (d.same()) return nameA + " and " + nameB + ": the same values and masks on every frame\n";
  std::string out;
  if (d.framesA != d.framesB) {
    out += nameA + " has " + countText(d.framesA, "frame") + ", " + nameB + " " +
           countText(d.framesB, "frame") + "; compared the first " +
           std::to_string(std::min(d.framesA, d.framesB)) + "\n";
  }
  if (d.fpsA != d.fpsB) out += "fps: " + numberText(d.fpsA) + " and " + numberText(d.fpsB) + "\n";
  if (d.fieldFrames > 0)
    out += "FAP 1/2 (viseme, expression): differ on " + countText(d.fieldFrames, "frame") + "\n";
  for (const FapDifference& f : d.faps) {
    out += std::to_string(f.fap) + " " + std::string(fapInfo(f.fap).name) + ": max " +
           numberText(f.maxDiff) + " at frame " + std::to_string(f.maxFrame) + ", mean " +
           numberText(f.meanDiff) + ", values differ on " + countText(f.valueFrames, "frame");
    if (f.maskFrames > 0) out += ", mask on " + countText(f.maskFrames, "frame");
    out += ": " + spansText(f) + "\n";
  }
  return out;
}

}  // namespace facemote
