#pragma once
// Shared helpers of the modifier property tests: the clips they run on, channel access, and the
// signal measures the properties are stated in.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core_cpu/clip.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/modifier.h"
#include "core_cpu/synth.h"
#include "tests/test_data.h"

namespace facemote::test {

inline constexpr int kOpenJaw = 3;
inline constexpr int kLowerTMidlip = 4;
inline constexpr int kRaiseBMidlip = 5;
inline constexpr int kCloseTLEyelid = 19;
inline constexpr int kRaiseLIEyebrow = 31;
inline constexpr int kSqueezeLEyebrow = 37;

// The Effort parameters by index, as effortWith takes them.
inline constexpr int kSpace = 0, kWeight = 1, kTime = 2, kFlow = 3;

inline Model defaultModel() {
  return Model{defaultTables(), std::nullopt};
}

// The six real clips, read once.
inline const std::vector<Clip>& realClipData() {
  static const std::vector<Clip> clips = [] {
    std::vector<Clip> out;
    for (const std::string& path : realClips()) out.push_back(readFap(path));
    return out;
  }();
  return clips;
}

// Generated clips: symmetric and asymmetric ones at 25 fps, and one at 30 fps (fps enters the
// time threshold, the Free sine and Sustained's repeat count).
inline const std::vector<Clip>& generatedClipData() {
  static const std::vector<Clip> clips = [] {
    std::vector<Clip> out = synthesizeCorpus(4, 7, 200);
    out.push_back(synthesizeClip(SynthOptions{.seed = 11, .frames = 180, .fps = 30.0}));
    return out;
  }();
  return clips;
}

// Real clips first, then generated ones.
inline std::vector<Clip> allClips() {
  std::vector<Clip> all = realClipData();
  const auto& gen = generatedClipData();
  all.insert(all.end(), gen.begin(), gen.end());
  return all;
}

inline std::vector<double> channel(const Clip& clip, int fap) {
  std::vector<double> y(clip.frames);
  for (int f = 0; f < clip.frames; ++f) y[f] = clip.value(f, fap);
  return y;
}

inline double totalVariation(const std::vector<double>& y) {
  double tv = 0;
  for (size_t f = 1; f < y.size(); ++f) tv += std::abs(y[f] - y[f - 1]);
  return tv;
}

inline double peakToPeak(const std::vector<double>& y) {
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  return *hi - *lo;
}

inline double maxMagnitude(const std::vector<double>& y) {
  double m = 0;
  for (double v : y) m = std::max(m, std::abs(v));
  return m;
}

// Largest step between neighbouring frames.
inline double maxStep(const std::vector<double>& y) {
  double d = 0;
  for (size_t f = 1; f < y.size(); ++f) d = std::max(d, std::abs(y[f] - y[f - 1]));
  return d;
}

// Left channels copied onto their right partners: an exactly symmetric face.
inline Clip mirroredLeftToRight(Clip clip) {
  for (const FapInfo& info : fapTable()) {
    if (info.side != Side::kLeft) continue;
    for (int f = 0; f < clip.frames; ++f) {
      clip.value(f, info.mirror) = clip.value(f, info.number);
      clip.setMasked(f, info.mirror, clip.masked(f, info.number));
    }
  }
  return clip;
}

// Effort with parameter p (0 space, 1 weight, 2 time, 3 flow) set to v.
inline Effort effortWith(int p, float v) {
  Effort e;
  float* fields[] = {&e.space, &e.weight, &e.time, &e.flow};
  *fields[p] = v;
  return e;
}

inline const char* parameterName(int p) {
  static const char* names[] = {"space", "weight", "time", "flow"};
  return names[p];
}

}  // namespace facemote::test
