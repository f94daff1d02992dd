#pragma once
// The scalar reference of the FacEMOTE modifier: docs/algorithm.md, implemented literally, in
// double, one function per step and channel so a shader can mirror each one.
#include <optional>
#include <span>
#include <vector>

#include "core_cpu/clip.h"
#include "core_cpu/effort.h"
#include "core_cpu/ranges.h"
#include "core_cpu/tables.h"

namespace facemote {

// The paper's box filter ("a Box filter of window size 4", 4.2); fixed, not a table constant.
inline constexpr int kBoxWindow = 4;

// Everything the modifier needs besides the clip and the parameters.
struct Model {
  Tables tables;
  std::optional<Ranges> ranges;  // Step C runs only with ranges
};

// Strength in [0, 1] of Effort element k: max(0, -v) for the negative pole, max(0, v) else.
double elementStrength(const Effort& effort, int element);

// y = a * x + b.
struct LinearFunction {
  double a = 1;
  double b = 0;
  bool identity() const { return a == 1 && b == 0; }
};

// Step M: a_c = 1 + max(0, max_p da_p) + min(0, min_p da_p), b_c likewise, where parameter p
// (space, weight, time, flow, in that order) gives da_p = e_p * (A_c[k_p] - 1), db_p = e_p *
// B_c[k_p].
LinearFunction modulation(const Tables& tables, int fap, const Effort& effort);
// y[f] = a * y[f] + b.
void modulate(std::span<double> y, LinearFunction function);

// Step A, eq. 1a: eps_i = ((1 + k_alpha * flow) * eps_i0) * peak.
double intensityThreshold(const Constants& constants, double peak, double flow);
// Step A, eq. 1b: r = ((1 - k_beta * time) * tau0) * fps, a half-window in frames.
double timeRadius(const Constants& constants, double fps, double time);

// The local peak E and the gate G of every frame.
struct Envelope {
  std::vector<double> peak;  // E[f]
  std::vector<double> gate;  // G[f] in [0, 1]
};
// E[f] = (1 - phi) * W_R0[f] + phi * W_(R0+1)[f], R0 = floor(radius), phi = radius - R0, W_R the
// max of |y| within +-R frames (clipped to the clip); G = clamp((E - eps) / eps, 0, 1), 0 if eps =
// 0.
Envelope analyze(std::span<const double> y, double radius, double intensityThreshold);

// The Free regions and their sine phases (Step F).
enum class FreeRegion { kNone, kBrows, kCornerLips, kCheeks };
FreeRegion freeRegion(int fap);
double freePhase(const Constants& constants, FreeRegion region);
// Step F, Free: y[f] += (((strength * A_free) * E[f]) * G[f]) * sin(2pi * (nu * f / fps) + phase).
void addFree(std::span<double> y, const Envelope& envelope, double strength,
             const Constants& constants, double phase, double fps);

// Step T, Sustained: rho = ((strength * K25) * s) * s with s = fps / 25.
double sustainedRepeats(const Constants& constants, double strength, double fps);
// One box pass from `in` to `out` (same size): 0.25 * (((t0 + t1) + t2) + t3) over taps f-2..f+1
// when `pass` is even, f-1..f+2 when odd, indices clamped to the clip.
void boxPass(std::span<const double> in, std::span<double> out, int pass);
// floor(rho) whole passes, then (1 - phi) * z + phi * box(z) with phi = rho - floor(rho) if phi >
// 0.
void sustain(std::span<double> y, double repeats);
// Step T, Quick (eq. 3): y * min(|y| / E, 1)^X with X = (strength * (n_max - 1)) * G (= n - 1);
// unchanged where E = 0 or X = 0.
void quicken(std::span<double> y, const Envelope& envelope, double strength, double nMax);

// Step C: clamp every sample to [lo, hi].
void clampToRange(std::span<double> y, double lo, double hi);

// Steps M, A, F, T, C on one affected channel; `y` holds the (held) input on entry and the result
// on return. A stage whose strength is 0 is skipped, so neutral leaves `y` untouched.
void modifyChannel(std::vector<double>& y, int fap, const Effort& effort, const Model& model,
                   double fps);
// The modified clip: same frames, fps, masks, FAP 1/2 fields and unaffected FAPs; each affected
// channel runs modifyChannel over every frame, is rounded to float once, and masked-out frames
// then hold the last masked-in output (as any Clip). Throws InputError for bad parameters or a
// caricature below 1, or when a result does not fit a float.
Clip modifyClip(const Clip& clip, const Effort& effort, const Model& model);

}  // namespace facemote
