#pragma once
// Parameter-set designs for dataset generation (docs/datasets.md): N Effort parameter sets drawn in
// a box of per-parameter ranges by scrambled Sobol', Latin hypercube or i.i.d. uniform sampling.
// The same design, count, seed and ranges give the same sets bit for bit on every machine and
// compiler: everything is built from counter_hash.h's integer hashes and one pinned float mapping.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "core_cpu/effort.h"

namespace facemote {

enum class DesignKind { kSobol, kLatinHypercube, kUniform };

// "sobol", "lhs", "uniform".
std::string_view designName(DesignKind kind);
// The inverse of designName. Throws InputError "OPTION: expected sobol, lhs or uniform, got 'X'".
DesignKind parseDesignKind(std::string_view text, std::string_view option);

// One parameter's range [lo, hi]; lo == hi fixes the parameter at that value.
struct ParameterRange {
  float lo = -1.0f;
  float hi = 1.0f;
  bool operator==(const ParameterRange&) const = default;
};
// In Effort order (space, weight, time, flow); the options naming them are kSweepOptions.
using ParameterRanges = std::array<ParameterRange, 4>;

// "LO:HI", or a single value V meaning V:V. Each is a finite number in [-1, 1] (a leading '+'
// allowed; -0 reads as 0) and LO <= HI. Throws InputError naming `option` and the text, e.g.
// "--space: '0.5:-0.5' has LO greater than HI".
ParameterRange parseParameterRange(std::string_view text, std::string_view option);
// The same checks for a range built in code; throws InputError naming `option`.
void validateRange(const ParameterRange& range, std::string_view option);

// The most sets one design may hold (16 bytes each, plus 12 bytes a set while one axis is drawn).
inline constexpr std::size_t kMaxDesignSets = std::size_t{1} << 24;
// A decimal integer from 1 to kMaxDesignSets. Throws InputError naming `option` and the text.
std::size_t parseDesignCount(std::string_view text, std::string_view option);
// A decimal integer from 0 to 2^64 - 1. Throws InputError naming `option` and the text.
std::uint64_t parseDesignSeed(std::string_view text, std::string_view option);

struct Design {
  DesignKind kind = DesignKind::kSobol;
  std::size_t count = 1;  // sets per design: 1 to kMaxDesignSets
  std::uint64_t seed = 0;
  ParameterRanges ranges{};
};

// The sets every clip shares, drawn with the seed as the key. Throws InputError for a count or a
// range out of bounds, naming the option ("--count", "--space", ...).
std::vector<Effort> drawDesign(const Design& design);
// One clip's own sets (`--per-clip`), drawn with clipDesignKey(seed, clipName): they depend on
// nothing but the design and the clip's name, so other clips never change them.
std::vector<Effort> drawClipDesign(const Design& design, std::string_view clipName);
// CounterStream(seed).at(fnv1a64(clipName)): the key of a clip's own design.
std::uint64_t clipDesignKey(std::uint64_t seed, std::string_view clipName);

// Coordinate `dim` (0..3) of each of the `count` points of the unit-cube design `kind` drawn with
// `key`, each in [0, 1). The sets are these mapped by mapToRange.
std::vector<double> drawUnitAxis(DesignKind kind, std::size_t count, std::uint64_t key, int dim);
// fma(double(hi) - double(lo), unit, double(lo)) rounded to the nearest float, clamped to [lo, hi].
float mapToRange(double unit, const ParameterRange& range);

}  // namespace facemote
