#include "core_cpu/modifier.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <span>
#include <tuple>
#include <vector>

#include "core_cpu/error.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/text_format.h"
#include "core_cpu/vector_clones.h"

namespace facemote {

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

double parameter(const Effort& effort, int p) {
  switch (p) {
    case 0:
      return effort.space;
    case 1:
      return effort.weight;
    case 2:
      return effort.time;
    default:
      return effort.flow;
  }
}

// Each thread's scratch for the passes, kept from channel to channel and job to job. Allocated
// anew, a channel of a long clip took several frame-sized vectors, each above glibc's mmap
// threshold (128 KiB: 16,384 frames) unless an earlier free had happened to raise it, and so a
// fresh mapping and a page fault a page every time (docs/performance.md, "The reference's scratch
// kept").
struct PassScratch {
  std::vector<double> magnitudes, prefix, suffix;  // windowMaxima's
  std::vector<double> inners;                      // analyze's window maxima
  Envelope envelope;                               // modifyChannel's
  std::vector<double> sustained;                   // sustain's pass output
  std::vector<std::vector<double>> channels;       // modifyValidatedClip's group of channels
};

PassScratch& passScratch() {
  thread_local PassScratch scratch;
  return scratch;
}

// Largest |y[g]| for g in [from, to] clipped to the channel; 0 for an empty range.
double windowMax(std::span<const double> y, long from, long to) {
  const long last = static_cast<long>(y.size()) - 1;
  double m = 0;
  for (long g = std::max(from, 0L); g <= std::min(to, last); ++g) m = std::max(m, std::abs(y[g]));
  return m;
}

double peakMagnitude(std::span<const double> y) {
  return windowMax(y, 0, static_cast<long>(y.size()) - 1);
}

// windowMax(y, f - r, f + r) for every frame f, in three comparisons a frame whatever r (van
// Herk / Gil-Werman): |y| padded with r zeros a side (windowMax's clipping, as its maximum starts
// at 0), cut into blocks of 2r + 1, each window is a suffix of one block and a prefix of the next.
// Maxima of values >= 0 are exact in any order: the same bits as windowMax. r <= frames.
// Into `maxima` (resized).
void windowMaxima(std::span<const double> y, long r, std::vector<double>& maxima) {
  const long n = static_cast<long>(y.size()), width = 2 * r + 1, padded = n + 2 * r;
  PassScratch& scratch = passScratch();
  std::vector<double>& a = scratch.magnitudes;
  a.assign(static_cast<std::size_t>(padded), 0.0);
  for (long f = 0; f < n; ++f) a[f + r] = std::abs(y[f]);
  std::vector<double>& prefix = scratch.prefix;
  std::vector<double>& suffix = scratch.suffix;
  prefix.resize(static_cast<std::size_t>(padded));  // every entry written below
  suffix.resize(static_cast<std::size_t>(padded));
  for (long block = 0; block < padded; block += width) {
    const long end = std::min(block + width, padded);
    prefix[block] = a[block];
    for (long i = block + 1; i < end; ++i) prefix[i] = std::max(prefix[i - 1], a[i]);
    suffix[end - 1] = a[end - 1];
    for (long i = end - 2; i >= block; --i) suffix[i] = std::max(suffix[i + 1], a[i]);
  }
  maxima.resize(static_cast<std::size_t>(n));
  for (long f = 0; f < n; ++f) maxima[f] = std::max(suffix[f], prefix[f + width - 1]);
}

// analyze() into `env` (resized).
void analyzeInto(std::span<const double> y, double radius, double eps, Envelope& env) {
  const long r0 = static_cast<long>(std::floor(radius));
  const double phi = radius - static_cast<double>(r0);
  env.peak.resize(y.size());  // every entry written below
  env.gate.resize(y.size());
  // Past the clip's length every window is the whole clip; below 0 (not from timeRadius: tables.cpp
  // bounds k_beta to [0, 1]) every window is empty.
  const long frames = static_cast<long>(y.size());
  std::vector<double>& inners = passScratch().inners;
  if (r0 < 0) {
    inners.assign(y.size(), 0.0);
  } else {
    windowMaxima(y, std::min(r0, frames), inners);
  }
  const auto magnitudeAt = [&](long g) { return g >= 0 && g < frames ? std::abs(y[g]) : 0.0; };
  for (long f = 0; f < frames; ++f) {
    const double inner = inners[f];
    const double outer = std::max({inner, magnitudeAt(f - r0 - 1), magnitudeAt(f + r0 + 1)});
    const double e = (1.0 - phi) * inner + phi * outer;
    env.peak[f] = e;
    env.gate[f] = eps > 0 ? std::clamp((e - eps) / eps, 0.0, 1.0) : 0.0;
  }
}

}  // namespace

double elementStrength(const Effort& effort, int element) {
  const double v = parameter(effort, element / 2);
  return element % 2 == 0 ? std::max(0.0, -v) : std::max(0.0, v);
}

LinearFunction modulation(const Tables& tables, int fap, const Effort& effort) {
  const ElementRow slopes = channelSlopes(tables, fap);
  const ElementRow offsets = channelOffsets(tables, fap);
  double upA = 0, downA = 0, upB = 0, downB = 0;
  for (int p = 0; p < 4; ++p) {
    const double v = parameter(effort, p);
    const int k = v < 0 ? 2 * p : 2 * p + 1;  // the pole v points to
    const double e = std::abs(v);
    const double da = e * (slopes[k] - 1.0);
    const double db = e * offsets[k];
    upA = std::max(upA, da);
    downA = std::min(downA, da);
    upB = std::max(upB, db);
    downB = std::min(downB, db);
  }
  return {1.0 + upA + downA, upB + downB};
}

void modulate(std::span<double> y, LinearFunction function) {
  for (double& v : y) v = function.a * v + function.b;
}

double intensityThreshold(const Constants& c, double peak, double flow) {
  return (1.0 + c.kAlpha * flow) * c.epsI0 * peak;
}

double timeRadius(const Constants& c, double fps, double time) {
  return (1.0 - c.kBeta * time) * c.tau0S * fps;
}

Envelope analyze(std::span<const double> y, double radius, double eps) {
  Envelope env;
  analyzeInto(y, radius, eps, env);
  return env;
}

FreeRegion freeRegion(int fap) {
  if (fap >= 31 && fap <= 38) return FreeRegion::kBrows;
  if (fap >= 39 && fap <= 42) return FreeRegion::kCheeks;
  switch (fap) {
    case 6:
    case 7:
    case 12:
    case 13:
    case 53:
    case 54:
    case 59:
    case 60:
      return FreeRegion::kCornerLips;
    default:
      return FreeRegion::kNone;
  }
}

double freePhase(const Constants& c, FreeRegion region) {
  switch (region) {
    case FreeRegion::kBrows:
      return c.phaseBrows;
    case FreeRegion::kCornerLips:
      return c.phaseCornerLips;
    case FreeRegion::kCheeks:
      return c.phaseCheeks;
    default:
      return 0;
  }
}

void addFree(std::span<double> y, const Envelope& env, double strength, const Constants& c,
             double phase, double fps) {
  const double amplitude = strength * c.freeAmplitude;
  for (size_t f = 0; f < y.size(); ++f) {
    const double cycles = c.freeFrequencyHz * static_cast<double>(f) / fps;
    y[f] += amplitude * env.peak[f] * env.gate[f] * std::sin(kTwoPi * cycles + phase);
  }
}

double sustainedRepeats(const Constants& c, double strength, double fps) {
  const double scale = fps / 25.0;
  return strength * c.sustainedK25 * scale * scale;
}

namespace {

using Taps = std::array<long, kBoxWindow>;  // a pass's tap offsets from its frame, ascending

// out[f] = (((0 + in[f + taps[0]]) + in[f + taps[1]]) + ...) / kBoxWindow for f in [begin, end),
// every index clamped to the channel.
void clampedMeans(std::span<const double> in, std::span<double> out, const Taps& taps, long begin,
                  long end) {
  const long last = static_cast<long>(in.size()) - 1;
  for (long f = begin; f < end; ++f) {
    double sum = 0;
    for (long t : taps) sum += in[std::clamp(f + t, 0L, last)];
    out[f] = sum / kBoxWindow;
  }
}

// The same where no index needs clamping, frames side by side in vector lanes: each lane adds in
// the same order, so the sums are the clamped loop's bit for bit. No FMA in the clone: adds only.
FACEMOTE_AVX2_CLONE void innerMeans(const double* in, double* out, Taps taps, long begin,
                                    long end) {
  static_assert(kBoxWindow == 4, "the four taps below");
  const long t0 = taps[0], t1 = taps[1], t2 = taps[2], t3 = taps[3];  // clang 14: no bindings here
#pragma omp simd
  for (long f = begin; f < end; ++f) {
    double sum = 0;
    sum += in[f + t0];
    sum += in[f + t1];
    sum += in[f + t2];
    sum += in[f + t3];
    out[f] = sum / kBoxWindow;
  }
}

// One 4-tap pass: the clip's edges clamped, the frames between them in vector lanes.
void meansOf(std::span<const double> in, std::span<double> out, const Taps& taps) {
  const long n = static_cast<long>(in.size());
  const long begin = std::clamp(-taps.front(), 0L, n);     // from here f + taps[0] >= 0
  const long end = std::clamp(n - taps.back(), begin, n);  // below here f + taps[3] <= n - 1
  clampedMeans(in, out, taps, 0, begin);
  innerMeans(in.data(), out.data(), taps, begin, end);
  clampedMeans(in, out, taps, end, n);
}

}  // namespace

void boxPass(std::span<const double> in, std::span<double> out, int pass) {
  const long first = pass % 2 == 0 ? -kBoxWindow / 2 : -kBoxWindow / 2 + 1;
  meansOf(in, out, {first, first + 1, first + 2, first + 3});
}

SustainLevels sustainLevels(double repeats) {
  SustainLevels levels{};
  double rest = repeats;  // in window-4 passes
  double worth = 1;       // window-4 passes one pass of this level is worth: 16^level
  for (int level = 0; level < kSustainLevels && rest > 0; ++level) {
    levels[level] = std::min(rest / worth, static_cast<double>(kSustainLevelPasses));
    rest -= levels[level] * worth;
    worth *= 16;
  }
  return levels;
}

int sustainStride(int level) {
  return 1 << (2 * level);
}

void spreadBoxPass(std::span<const double> in, std::span<double> out, int stride) {
  const long h = stride / 2;
  meansOf(in, out, {-3 * h, -h, h, 3 * h});
}

namespace {

// floor(repeats) passes of `pass` (called with the pass's 0-based number), then the fractional
// one blended in.
template <typename Pass>
void repeatPasses(std::span<double> y, double repeats, std::vector<double>& scratch, Pass pass) {
  const int whole = static_cast<int>(std::floor(repeats));
  const double phi = repeats - whole;
  for (int k = 0; k < whole; ++k) {
    pass(y, scratch, k);
    std::copy(scratch.begin(), scratch.end(), y.begin());
  }
  if (phi > 0) {
    pass(y, scratch, whole);
    for (size_t f = 0; f < y.size(); ++f) y[f] = (1.0 - phi) * y[f] + phi * scratch[f];
  }
}

}  // namespace

void sustain(std::span<double> y, double repeats) {
  const SustainLevels levels = sustainLevels(repeats);
  std::vector<double>& scratch = passScratch().sustained;
  scratch.resize(y.size());  // each pass writes all of it
  repeatPasses(y, levels[0], scratch, boxPass);
  for (int level = 1; level < kSustainLevels && levels[level] > 0; ++level) {
    const int stride = sustainStride(level);
    repeatPasses(y, levels[level], scratch,
                 [stride](std::span<const double> in, std::span<double> out, int) {
                   spreadBoxPass(in, out, stride);
                 });
  }
}

void quicken(std::span<double> y, const Envelope& env, double strength, double nMax) {
  const double gain = strength * (nMax - 1.0);
  for (size_t f = 0; f < y.size(); ++f) {
    const double exponent = gain * env.gate[f];  // n - 1
    if (env.peak[f] <= 0 || exponent == 0) continue;
    const double ratio = std::min(std::abs(y[f]) / env.peak[f], 1.0);
    y[f] *= std::pow(ratio, exponent);
  }
}

void clampToRange(std::span<double> y, double lo, double hi) {
  for (double& v : y) v = std::clamp(v, lo, hi);
}

void modifyChannel(std::vector<double>& y, int fap, const Effort& effort, const Model& model,
                   double fps) {
  const Constants& c = model.tables.constants;
  const auto [xmin, xmax] = std::minmax_element(y.begin(), y.end());
  const double inputLo = y.empty() ? 0 : *xmin, inputHi = y.empty() ? 0 : *xmax;
  if (const LinearFunction m = modulation(model.tables, fap, effort); !m.identity()) modulate(y, m);
  const double free = elementStrength(effort, kFree);
  const double sustained = elementStrength(effort, kSustained);
  const double quick = elementStrength(effort, kQuick);
  const FreeRegion region = freeRegion(fap);
  const bool freeHere = free > 0 && region != FreeRegion::kNone;
  if (freeHere || quick > 0) {
    Envelope& env = passScratch().envelope;
    analyzeInto(y, timeRadius(c, fps, effort.time),
                intensityThreshold(c, peakMagnitude(y), effort.flow), env);
    if (freeHere) addFree(y, env, free, c, freePhase(c, region), fps);
    if (quick > 0) quicken(y, env, quick, c.quickNMax);
  }
  if (sustained > 0) sustain(y, sustainedRepeats(c, sustained, fps));
  if (!model.ranges) return;
  if (const auto bounds = caricatureBounds(*model.ranges, fap)) {
    clampToRange(y, std::min(bounds->first, inputLo), std::max(bounds->second, inputHi));
  }
}

double modifiedBound(const Tables& tables, double x) {
  // A secondary's slopes and offsets blend the primaries' with weights summing to 1 (or none),
  // and a and b of any parameters lie between the identity and those (docs/algorithm.md).
  double slope = 1, offset = 0;
  for (int i = 0; i < kPrimaryCount; ++i) {
    for (int k = 0; k < kElementCount; ++k) {
      slope = std::max(slope, std::abs(tables.a[i][k]));
      offset = std::max(offset, std::abs(tables.b[i][k]));
    }
  }
  return (1 + tables.constants.freeAmplitude) * (slope * x + offset);
}

namespace {

// The largest |value| of the clip's affected FAPs, and whether one is not finite: a flat pass
// over each frame that vectorizes (every run checks every clip, W2's 82 M values at a time).
struct ClipExtent {
  float largest = 0;
  bool special = false;
};

FACEMOTE_AVX2_CLONE ClipExtent extentOf(const Clip& clip) {
  // |x| as its bits (the sign cleared), or 0 for a FAP not affected. A non-negative float's bits
  // order as the float does, and an infinity's or a NaN's (exponent all ones) lie above every
  // finite one's: one integer maximum finds both, and vectorizes with no branch.
  static const std::array<std::uint32_t, kFapCount> keep = [] {
    std::array<std::uint32_t, kFapCount> in{};
    for (int fap : affectedFaps()) in[fap - 1] = 0x7fffffffu;
    return in;
  }();
  constexpr std::uint32_t kSpecial = 0x7f800000u;  // the smallest bits of an infinity or a NaN
  std::uint32_t largest = 0;
  for (int f = 0; f < clip.frames; ++f) {
    const float* v = &clip.values[Clip::index(f, 1)];
#pragma omp simd reduction(max : largest)
    for (int c = 0; c < kFapCount; ++c) {
      largest = std::max(largest, std::bit_cast<std::uint32_t>(v[c]) & keep[c]);
    }
  }
  return {std::bit_cast<float>(largest), largest >= kSpecial};
}

}  // namespace

void validateClip(const Clip& clip, const Model& model, const std::string& source) {
  if (!acceptedFps(clip.fps)) throw InputError(source, 0, refusedFpsText(clip.fps));
  // The decision from the flat pass; the frame and FAP an error names from the loop below.
  const ClipExtent extent = extentOf(clip);
  if (!extent.special && modifiedBound(model.tables, extent.largest) <= kMaxModifiedMagnitude)
    return;
  double largest = 0;
  int largestFrame = 0, largestFap = 0;
  for (int f = 0; f < clip.frames; ++f) {
    for (const FapInfo& info : fapTable()) {
      if (!info.affected) continue;
      const double x = std::abs(clip.value(f, info.number));
      if (!std::isfinite(x)) {
        throw InputError(source, 0,
                         "frame " + std::to_string(f) + ", " + std::string(info.name) +
                             ": the value is not a finite number");
      }
      if (x > largest) std::tie(largest, largestFrame, largestFap) = std::tuple{x, f, info.number};
    }
  }
  const double bound = modifiedBound(model.tables, largest);
  if (bound > kMaxModifiedMagnitude) {
    throw InputError(source, 0,
                     "frame " + std::to_string(largestFrame) + ", " +
                         std::string(fapInfo(largestFap).name) + ": the value " +
                         numberText(largest, 3) + " could become " + numberText(bound, 3) +
                         " under " + model.tables.source + ", beyond the " +
                         numberText(kMaxModifiedMagnitude, 3) +
                         " facemote computes in float (docs/algorithm.md, \"Bounds\")");
  }
}

Clip modifyClip(const Clip& clip, const Effort& effort, const Model& model) {
  validate(effort, "effort");
  if (model.ranges) validateCaricature(model.ranges->caricature);
  validateClip(clip, model, "clip '" + clip.name + "'");
  Clip out;
  modifyValidatedClip(clip, effort, model, out);
  return out;
}

namespace {

// A clip is frame-major: one channel at a time would read and write a long clip, larger than the
// caches, once per affected FAP. So kGroup channels are gathered and written back together, in
// blocks of kBlockFrames frames (docs/performance.md); each is still modified alone.
constexpr std::size_t kGroup = 8;
constexpr int kBlockFrames = 256;

void gatherChannels(const Clip& clip, std::span<const int> faps,
                    std::span<std::vector<double>> ys) {
  for (int block = 0; block < clip.frames; block += kBlockFrames) {
    const int end = std::min(clip.frames, block + kBlockFrames);
    for (std::size_t k = 0; k < faps.size(); ++k) {
      for (int f = block; f < end; ++f) ys[k][f] = clip.value(f, faps[k]);
    }
  }
}

// Rounds each channel to float, throwing at the first value that does not fit (channel by channel,
// frame by frame, as one channel at a time would), then writes them into `out`, with masked-out
// frames holding the last masked-in value unless `holding` is kNone.
void scatterChannels(const Clip& clip, std::span<const int> faps,
                     std::span<const std::vector<double>> ys, const Model& model, Holding holding,
                     Clip& out) {
  for (std::size_t k = 0; k < faps.size(); ++k) {
    for (int f = 0; f < clip.frames; ++f) {
      if (!std::isfinite(static_cast<float>(ys[k][f]))) {
        throw InputError("frame " + std::to_string(f) + ", " + std::string(fapInfo(faps[k]).name) +
                         ": modified value does not fit a float, under " + model.tables.source);
      }
    }
  }
  std::array<float, kGroup> held{};
  for (int block = 0; block < clip.frames; block += kBlockFrames) {
    const int end = std::min(clip.frames, block + kBlockFrames);
    for (std::size_t k = 0; k < faps.size(); ++k) {
      for (int f = block; f < end; ++f) {
        if (holding == Holding::kNone || clip.masked(f, faps[k]))
          held[k] = static_cast<float>(ys[k][f]);
        out.value(f, faps[k]) = held[k];
      }
    }
  }
}

}  // namespace

void modifyValidatedClip(const Clip& clip, const Effort& effort, const Model& model, Clip& out,
                         Holding holding) {
  out = clip;                    // copy-assigned: the vectors keep their capacity
  if (effort.neutral()) return;  // every stage is the identity (docs/algorithm.md)
  const std::span<const int> all = affectedFaps();  // FAP order: the order errors are found in
  std::vector<std::vector<double>>& ys = passScratch().channels;
  ys.resize(std::min(kGroup, all.size()));
  for (std::vector<double>& y : ys) y.resize(static_cast<size_t>(clip.frames));  // gathered below
  for (std::size_t g = 0; g < all.size(); g += kGroup) {
    const std::span<const int> faps = all.subspan(g, std::min(kGroup, all.size() - g));
    const std::span<std::vector<double>> group(ys.data(), faps.size());
    gatherChannels(clip, faps, group);
    for (std::size_t k = 0; k < faps.size(); ++k) {
      modifyChannel(group[k], faps[k], effort, model, clip.fps);
    }
    scatterChannels(clip, faps, group, model, holding, out);
  }
}

}  // namespace facemote
