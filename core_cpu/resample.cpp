#include "core_cpu/resample.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core_cpu/error.h"
#include "core_cpu/text_format.h"

namespace facemote {
namespace {

// Output frames over the input's span: floor((N - 1) * fps / inFps) + 1, with a hair of slack
// so a frame that lands on the last input frame is kept despite rounding.
double resampledFrames(const Clip& clip, double fps) {
  if (clip.frames == 0) return 0;
  return std::floor((clip.frames - 1) * fps / clip.fps + 1e-9) + 1;
}

void copyHighLevel(const Clip& in, int from, Clip& out, int to) {
  for (int fap : {1, 2}) out.setMasked(to, fap, in.masked(from, fap));
  out.setViseme(to, in.viseme(from));
  out.setExpression(to, in.expression(from));
}

}  // namespace

Clip resampleClip(const Clip& clip, double fps, const std::string& source) {
  if (!acceptedFps(fps)) throw InputError("--fps: " + refusedFpsText(fps));
  if (fps == clip.fps) return clip;
  const double frames = resampledFrames(clip, fps);
  if (frames > static_cast<double>(kMaxResampledFrames)) {
    throw InputError(source, 0,
                     "--fps " + numberText(fps) + " would make " + numberText(frames, 9) +
                         " frames, more than the " + numberText(kMaxResampledFrames, 9) +
                         " a clip may have");
  }
  Clip out = clip;
  out.fps = fps;
  out.visemes = {};
  out.expressions = {};
  out.values.clear();
  out.mask = {};
  out.resize(static_cast<int>(frames));
  std::array<float, kFapCount> held{};  // what a holding player shows of the output so far
  for (int j = 0; j < out.frames; ++j) {
    const double position = j * clip.fps / fps;  // in input frames
    const int f0 = std::min(static_cast<int>(std::floor(position)), clip.frames - 1);
    const int f1 = std::min(f0 + 1, clip.frames - 1);
    const double w = std::clamp(position - f0, 0.0, 1.0);
    copyHighLevel(clip, w < 0.5 ? f0 : f1, out, j);
    for (int fap = 3; fap <= kFapCount; ++fap) {
      const auto v = static_cast<float>((1 - w) * clip.value(f0, fap) + w * clip.value(f1, fap));
      // Masked in where an input frame that weighs in is, and where a holding player would
      // otherwise keep an older value (a span's last frame fell between two output frames).
      const bool in =
          (w < 1 && clip.masked(f0, fap)) || (w > 0 && clip.masked(f1, fap)) || v != held[fap - 1];
      if (in) held[fap - 1] = v;
      out.setMasked(j, fap, in);
      out.value(j, fap) = held[fap - 1];
    }
  }
  return out;
}

}  // namespace facemote
