#pragma once
// The scalar reference of the FacEMOTE modifier: docs/algorithm.md, implemented literally, in
// double, one function per step and channel so a shader can mirror each one.
#include <array>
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

// Step T, Sustained: rho = ((strength * K25) * s) * s with s = fps / 25, in window-4 passes.
double sustainedRepeats(const Constants& constants, double strength, double fps);
// Sustained's passes per level (docs/algorithm.md, Step T): level 0 runs up to
// kSustainLevelPasses window-4 box passes; level j >= 1 spreads the 4 taps 4^j frames apart, so
// that one of its passes smooths as much as 16^j window-4 passes (it widens the box to 4^(j+1)
// frames), and runs up to as many passes once the levels below it are full. At most
// kSustainLevels * kSustainLevelPasses passes of 4 taps, at any rate and table.
inline constexpr int kSustainLevelPasses = 72;  // every rate up to 61 fps at the default K25
inline constexpr int kSustainLevels = 5;        // covers rho = 1000 * (1000 / 25)^2 and more
using SustainLevels = std::array<double, kSustainLevels>;
// The passes of each level for `repeats` window-4 passes' worth of smoothing: level 0 takes
// min(rho, kSustainLevelPasses), level j min(rest / 16^j, kSustainLevelPasses) of what the
// levels below left. Continuous and monotone in rho; {rho, 0, ...} for rho <= kSustainLevelPasses.
SustainLevels sustainLevels(double repeats);
// The frames between the taps of a level-`level` pass: 4^level.
int sustainStride(int level);
// One box pass from `in` to `out` (same size): 0.25 * (((t0 + t1) + t2) + t3) over taps f-2..f+1
// when `pass` is even, f-1..f+2 when odd, indices clamped to the clip.
void boxPass(std::span<const double> in, std::span<double> out, int pass);
// One pass of a level >= 1 (`stride` = 4^level): 0.25 * (((t0 + t1) + t2) + t3) over taps f - 3h,
// f - h, f + h, f + 3h with h = stride / 2 (symmetric: no shift to undo), clamped to the clip.
void spreadBoxPass(std::span<const double> in, std::span<double> out, int stride);
// Each level in turn: floor(rho_j) whole passes, then (1 - phi) * z + phi * pass(z) with phi =
// rho_j - floor(rho_j) if phi > 0 (rho_j = sustainLevels(repeats)[j]).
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
// The largest magnitude the modifier computes in float (docs/algorithm.md, "Bounds"): a float
// holds 34 times it, so even a box pass's float sum of 4 taps stays finite.
inline constexpr double kMaxModifiedMagnitude = 1e37;
// What the modified values of inputs of magnitude at most `x` can reach under `tables`, for any
// parameters: (1 + A_free) * (max(1, max A) * x + max |B|) (docs/algorithm.md, "Bounds").
double modifiedBound(const Tables& tables, double x);
// Throws InputError, naming `source` ("clips/beg.fap", "clip 3"), unless every job on `clip`
// can run: its fps is in [kMinFps, kMaxFps], its affected values are finite, and
// modifiedBound(their largest magnitude) is at most kMaxModifiedMagnitude, so that no result
// can leave float range. Backends check every clip before a run.
void validateClip(const Clip& clip, const Model& model, const std::string& source);
// The modified clip: same frames, fps, masks, FAP 1/2 fields and unaffected FAPs; each affected
// channel runs modifyChannel over every frame, is rounded to float once, and masked-out frames
// then hold the last masked-in output (as any Clip). Throws InputError for bad parameters, a
// caricature below 1 or a clip validateClip refuses, or when a result does not fit a float.
Clip modifyClip(const Clip& clip, const Effort& effort, const Model& model);
// Whether masked-out frames of an output hold the last masked-in value (kMaskedOut, as any Clip),
// or every affected value is the modifier's own (kNone: as on maskEveryAffectedFrame(clip), for
// Backend::runUnheld, without copying the clip to change its masks).
enum class Holding { kMaskedOut, kNone };
// modifyClip into `out` (its buffers reused: a backend running many jobs allocates once), for a
// clip validateClip accepted and parameters and caricature already validated (validateJobs, once
// a run): the same result without checking the clip again per job. Throws InputError when a
// result does not fit a float. `out` has the clip's masks, whatever `holding`.
void modifyValidatedClip(const Clip& clip, const Effort& effort, const Model& model, Clip& out,
                         Holding holding = Holding::kMaskedOut);

}  // namespace facemote
