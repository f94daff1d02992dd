#include "core_cpu/synth.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "core_cpu/error.h"

namespace facemote {
namespace {

// Portable random numbers. std::mt19937_64's output sequence is fixed by the standard, but the
// std:: distributions are not, and libm's transcendental functions may differ in the last bit
// between libraries; so everything below is built from raw 64-bit draws with +, -, * only.
class Rng {
 public:
  explicit Rng(uint64_t seed) : gen_(seed) {}
  // Uniform in [0, 1): the top 53 bits of one draw, scaled exactly.
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [lo, hi].
  int uniformInt(int lo, int hi) {
    return lo + std::min(hi - lo, static_cast<int>(uniform() * (hi - lo + 1)));
  }
  bool chance(double p) { return uniform() < p; }

 private:
  std::mt19937_64 gen_;
};

// SplitMix64 finaliser: turns (corpus seed, index) into well-separated clip seeds.
uint64_t mixSeed(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Easing shapes, polynomial so that they are bit-identical everywhere.
double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}
// 0 at t = 0 and 1, peak 1 at t = 0.5.
double bump(double t) {
  if (t <= 0.0 || t >= 1.0) return 0.0;
  return 16.0 * t * t * (1.0 - t) * (1.0 - t);
}

// Per-FAP float curves before rounding; the generator writes left (and centre) FAPs only and
// mirrorSides() fills the right ones.
class Curves {
 public:
  Curves(int frames, double fps) : frames_(frames), fps_(fps), v_(Clip::index(frames, 1), 0.0) {}
  double& at(int frame, int fap) { return v_[Clip::index(frame, fap)]; }
  int frames() const { return frames_; }
  double fps() const { return fps_; }
  double seconds() const { return frames_ / fps_; }
  int frameAt(double t) const { return static_cast<int>(std::ceil(t * fps_)); }

 private:
  int frames_;
  double fps_;
  std::vector<double> v_;
};

// A facial action with a smooth attack, a hold and a smooth release (seconds), at `amount` of
// its full strength.
struct Event {
  double start, amount, attack, hold, release;
};

// Draws an event starting in [0, latestStart) with each part in its [lo, hi) range.
Event randomEvent(Rng& rng, double latestStart, const double (&amount)[2],
                  const double (&attack)[2], const double (&hold)[2], const double (&release)[2]) {
  Event e;
  e.start = rng.uniform(0.0, latestStart);
  e.amount = rng.uniform(amount[0], amount[1]);
  e.attack = rng.uniform(attack[0], attack[1]);
  e.hold = rng.uniform(hold[0], hold[1]);
  e.release = rng.uniform(release[0], release[1]);
  return e;
}

// Adds `full` * e.amount * the event's trapezoid to `fap`.
void addEnvelope(Curves& c, int fap, double full, const Event& e) {
  const double end = e.start + e.attack + e.hold + e.release;
  for (int f = std::max(0, c.frameAt(e.start)); f < c.frames() && f / c.fps() < end; ++f) {
    const double t = f / c.fps() - e.start;
    const double up = smoothstep(t / e.attack);
    const double down = 1.0 - smoothstep((t - e.attack - e.hold) / e.release);
    c.at(f, fap) += full * e.amount * std::min(up, down);
  }
}

// Syllables at 4-5 Hz in bursts of 1.5-3.5 s with 0.2-0.6 s pauses: each syllable opens the jaw
// by 100-300 MNS and back, and moves the upper lip and the corner stretch a little with it.
void addSpeech(Rng& rng, Curves& c) {
  double burstStart = rng.uniform(0.1, 0.5);
  while (burstStart < c.seconds()) {
    const double burstEnd = std::min(c.seconds(), burstStart + rng.uniform(1.5, 3.5));
    const double period = 1.0 / rng.uniform(4.0, 5.0);
    for (double s = burstStart; s + period <= burstEnd; s += period) {
      const double jaw = rng.uniform(100.0, 300.0);
      const double upperLip = rng.uniform(0.0, 14.0);
      const double stretch = rng.uniform(-10.0, 40.0);
      for (int f = c.frameAt(s); f < c.frames() && f / c.fps() < s + period; ++f) {
        const double b = bump((f / c.fps() - s) / period);
        c.at(f, 3) += jaw * b;
        c.at(f, 4) += upperLip * b;
        c.at(f, 6) += stretch * b;
      }
    }
    burstStart = burstEnd + rng.uniform(0.2, 0.6);
  }
}

// The lip FAPs that follow the jaw and upper lip, as in the Xface clips: the bottom lip drops
// with the jaw, the mid-lip points move with the mid-lip.
void deriveLips(Curves& c) {
  for (int f = 0; f < c.frames(); ++f) {
    c.at(f, 4) += 10.0;
    c.at(f, 5) = 10.0 - 1.2 * c.at(f, 3);
    c.at(f, 8) = c.at(f, 4);
    c.at(f, 10) = c.at(f, 5);
  }
}

// The outer lip contour (group 8) follows the inner one, FAP n + 47 for n = 4, 5, 6, 8, 10, 12.
void copyOuterLips(Curves& c) {
  for (int fap : {4, 5, 6, 8, 10, 12}) {
    for (int f = 0; f < c.frames(); ++f) c.at(f, fap + 47) = c.at(f, fap);
  }
}

// 0-2 smiles: corners up to 150 MNS and out by up to 60 MW, cheeks lifted up to 120 ENS.
void addSmiles(Rng& rng, Curves& c) {
  const int count = rng.uniformInt(0, 2);
  for (int i = 0; i < count; ++i) {
    const Event e =
        randomEvent(rng, c.seconds() - 1.0, {0.4, 1.0}, {0.3, 0.6}, {1.0, 3.0}, {0.4, 0.8});
    addEnvelope(c, 12, 150.0, e);
    addEnvelope(c, 6, 60.0, e);
    addEnvelope(c, 41, 120.0, e);
  }
}

// 1-3 brow movements: a raise (inner, middle and outer brow up) or a frown (brows squeezed
// together, inner brow down), as in the joy/fear and anger clips.
void addBrows(Rng& rng, Curves& c) {
  const int count = rng.uniformInt(1, 3);
  for (int i = 0; i < count; ++i) {
    const Event e =
        randomEvent(rng, c.seconds() - 0.5, {0.3, 1.0}, {0.2, 0.4}, {0.4, 2.0}, {0.3, 0.6});
    const bool frown = rng.chance(0.3);
    addEnvelope(c, 31, frown ? -60.0 : 50.0, e);
    addEnvelope(c, 33, frown ? -30.0 : 90.0, e);
    addEnvelope(c, frown ? 37 : 35, frown ? 70.0 : 45.0, e);
  }
}

// Blinks every 2-5 s: the top eyelid 0 -> ~1024 -> 0 over 0.24 s (6 frames at 25 fps, shaped
// 0, 1/2, 1, 1, 1/2, 0 like beg.fap), the bottom one up by 6% of that. Returns the blink frames.
std::vector<int> addBlinks(Rng& rng, Curves& c) {
  const int length = std::max(4, static_cast<int>(std::lround(0.24 * c.fps())));
  const double ramp = std::max(1, (length - 2) / 2);
  std::vector<int> blinkFrames;
  for (double t = rng.uniform(0.3, 2.0); t < c.seconds(); t += rng.uniform(2.0, 5.0)) {
    const double peak = rng.uniform(0.92, 1.0) * 1024.0;
    for (int i = 0; i < length && c.frameAt(t) + i < c.frames(); ++i) {
      const int f = c.frameAt(t) + i;
      const double shape = std::min(1.0, std::min(i, length - 1 - i) / ramp);
      c.at(f, 19) = peak * shape;
      c.at(f, 21) = 0.06 * peak * shape;
      blinkFrames.push_back(f);
    }
  }
  return blinkFrames;
}

// Moves to a new random pose in [lo, hi] after holding each one for `minHold`-`maxHold` s,
// easing over `minMove`-`maxMove` s; starts at 0 (the neutral pose the real clips start in).
struct Motion {
  int fap;
  double lo, hi, minHold, maxHold, minMove, maxMove;
};
void addMotion(Rng& rng, Curves& c, const Motion& m, double scale) {
  double from = 0.0;
  double moveStart = rng.uniform(m.minHold, m.maxHold);
  int f = 0;
  while (f < c.frames()) {
    const double to = scale * rng.uniform(m.lo, m.hi);
    const double move = rng.uniform(m.minMove, m.maxMove);
    const double nextStart = moveStart + move + rng.uniform(m.minHold, m.maxHold);
    for (; f < c.frames() && f / c.fps() < nextStart; ++f) {
      c.at(f, m.fap) = from + (to - from) * smoothstep((f / c.fps() - moveStart) / move);
    }
    from = to;
    moveStart = nextStart;
  }
}

// Head pitch/yaw/roll drift smoothly (AU, thousands, as in the real clips); the eyes make quick
// saccades between fixations.
void addHeadAndEyes(Rng& rng, Curves& c, bool eyes) {
  const double liveliness = rng.uniform(0.4, 1.0);
  addMotion(rng, c, {48, -1500, 3000, 0.0, 0.5, 0.8, 2.5}, liveliness);
  addMotion(rng, c, {49, -3500, 3000, 0.0, 0.5, 0.8, 2.5}, liveliness);
  addMotion(rng, c, {50, -3000, 4000, 0.0, 0.5, 0.8, 2.5}, liveliness);
  if (!eyes) return;
  addMotion(rng, c, {23, -2400, 1500, 0.3, 1.5, 0.08, 0.16}, 1.0);
  addMotion(rng, c, {25, -2000, 2500, 0.3, 1.5, 0.08, 0.16}, 1.0);
}

// Fills every right-side FAP from its left partner: equal, or with a per-side gain in
// asymmetric clips (one side of the face moving 10-30% less; eyelids excepted, so that every
// blink still closes the eye).
void mirrorSides(Rng& rng, Curves& c, bool symmetric) {
  const double weak = symmetric ? 1.0 : rng.uniform(0.7, 0.9);
  const bool leftWeak = rng.chance(0.5);
  for (const FapInfo& info : fapTable()) {
    if (info.side != Side::kLeft) continue;
    const bool eyelid = info.number == 19 || info.number == 21;
    const double left = leftWeak && !eyelid ? weak : 1.0;
    const double right = leftWeak || eyelid ? 1.0 : weak;
    for (int f = 0; f < c.frames(); ++f) {
      const double v = c.at(f, info.number);
      c.at(f, info.number) = left * v;
      c.at(f, info.mirror) = right * v;
    }
  }
}

// Limits per animated FAP, each inside the range the real Xface clips show for it.
struct Limit {
  int fap;
  double lo, hi;
};
constexpr Limit kLimits[] = {
    {3, 0, 320},       {4, 9, 24},        {5, -370, 76},     {6, -10, 110},     {8, 9, 24},
    {10, -370, 76},    {12, 0, 150},      {19, 0, 1024},     {21, 0, 64},       {23, -2600, 1600},
    {25, -2500, 2800}, {31, -70, 50},     {33, -35, 100},    {35, 0, 50},       {37, 0, 75},
    {41, -8, 150},     {48, -1900, 3900}, {49, -4700, 3600}, {50, -4700, 8500}, {51, 9, 24},
    {52, -370, 76},    {53, -10, 110},    {55, 9, 24},       {57, -370, 76},    {59, 0, 150},
};

// Rounds (half away from zero, exact in IEEE arithmetic; + 0.0 turns -0 into 0) and clamps one
// curve into the clip, masked in on `maskedFrames`, or on every frame when that is empty.
void storeFap(Curves& c, Clip& clip, int fap, const Limit& limit,
              const std::vector<int>& maskedFrames) {
  for (int f = 0; f < c.frames(); ++f) {
    const double v = std::round(std::clamp(c.at(f, fap), limit.lo, limit.hi)) + 0.0;
    clip.value(f, fap) = static_cast<float>(v);
    clip.setMasked(f, fap, maskedFrames.empty());
  }
  for (int f : maskedFrames) clip.setMasked(f, fap, true);
}

// Stores every animated FAP and its partner; eyelids are masked in only on blink frames when
// `blinkOnlyEyelids`, and eyeballs are left out when `!eyes`.
void fillClip(Curves& c, Clip& clip, bool eyes, bool blinkOnlyEyelids,
              const std::vector<int>& blinkFrames) {
  const std::vector<int> always;
  for (const Limit& limit : kLimits) {
    if ((limit.fap == 23 || limit.fap == 25) && !eyes) continue;
    const bool eyelid = limit.fap == 19 || limit.fap == 21;
    const std::vector<int>& masked = eyelid && blinkOnlyEyelids ? blinkFrames : always;
    storeFap(c, clip, limit.fap, limit, masked);
    const int partner = fapInfo(limit.fap).mirror;
    if (partner != limit.fap) storeFap(c, clip, partner, limit, masked);
  }
  holdMaskedOut(clip);
}

}  // namespace

Clip synthesizeClip(const SynthOptions& options) {
  if (options.frames < 1) throw InputError("synth: frames must be at least 1");
  if (!acceptedFps(options.fps)) throw InputError("synth", 0, refusedFpsText(options.fps));
  Rng rng(options.seed);
  Curves curves(options.frames, options.fps);
  const bool eyes = rng.chance(0.75);
  const bool blinkOnlyEyelids = rng.chance(0.5);
  addSpeech(rng, curves);
  deriveLips(curves);
  addSmiles(rng, curves);
  copyOuterLips(curves);
  addBrows(rng, curves);
  const std::vector<int> blinkFrames = addBlinks(rng, curves);
  addHeadAndEyes(rng, curves, eyes);
  mirrorSides(rng, curves, options.symmetric);

  Clip clip;
  clip.fps = options.fps;
  clip.resize(options.frames);
  clip.name = "synth_" + std::string(options.symmetric ? "sym" : "asym") + "_s" +
              std::to_string(options.seed);
  fillClip(curves, clip, eyes, blinkOnlyEyelids, blinkFrames);
  return clip;
}

std::vector<Clip> synthesizeCorpus(int count, uint64_t seed, int frames) {
  std::vector<Clip> clips;
  for (int i = 0; i < count; ++i) {
    SynthOptions options;
    options.seed = mixSeed(seed * 0x100000001B3ull + static_cast<uint64_t>(i));
    options.frames = frames;
    options.symmetric = i % 2 == 0;
    Clip clip = synthesizeClip(options);
    char name[64];
    std::snprintf(name, sizeof name, "synth_%03d_%s_s%llu", i, options.symmetric ? "sym" : "asym",
                  static_cast<unsigned long long>(seed));
    clip.name = name;
    clips.push_back(std::move(clip));
  }
  return clips;
}

}  // namespace facemote
