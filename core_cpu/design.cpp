// Drawing the designs of design.h; docs/datasets.md gives the same construction in prose.
#include "core_cpu/design.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core_cpu/counter_hash.h"
#include "core_cpu/error.h"
#include "core_cpu/sobol.h"
#include "core_cpu/sweep_plan.h"

namespace facemote {
namespace {

constexpr std::array<float Effort::*, 4> kEffortFields{&Effort::space, &Effort::weight,
                                                       &Effort::time, &Effort::flow};

// The labels of a design key's sub-streams, per dimension d: one purpose each, so fixing or
// narrowing one parameter never changes another's draws.
constexpr std::uint64_t kUniformLabel = 0;      // + d
constexpr std::uint64_t kPermutationLabel = 4;  // + d
constexpr std::uint64_t kJitterLabel = 8;       // + d
constexpr std::uint64_t kScrambleLabel = 12;    // + d

void checkCount(std::size_t count) {
  if (count < 1 || count > kMaxDesignSets) {
    throw InputError("--count: expected an integer from 1 to " + std::to_string(kMaxDesignSets) +
                     ", got " + std::to_string(count));
  }
}

std::vector<double> uniformAxis(std::size_t count, const CounterStream& stream) {
  std::vector<double> unit(count);
  for (std::size_t i = 0; i < count; ++i)
    unit[i] = static_cast<double>(stream.at(i) >> 32) * 0x1p-32;
  return unit;
}

// Point i lies in stratum strata[i] of `count`, a Fisher-Yates shuffle of 0..count-1, at a
// 24-bit jitter within it. (stratum + jitter) is exact in double and the one division keeps it
// strictly inside the stratum for any count up to 2^29.
std::vector<double> latinAxis(std::size_t count, const CounterStream& permutation,
                              const CounterStream& jitter) {
  std::vector<std::uint32_t> strata(count);
  std::iota(strata.begin(), strata.end(), std::uint32_t{0});
  std::uint64_t counter = 0;
  for (std::size_t i = count - 1; i > 0; --i)
    std::swap(strata[i], strata[boundedDraw(permutation, counter, i + 1)]);
  std::vector<double> unit(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double offset = static_cast<double>(jitter.at(i) >> 40) * 0x1p-24;
    unit[i] = (strata[i] + offset) / static_cast<double>(count);
  }
  return unit;
}

std::vector<double> sobolAxis(std::size_t count, const CounterStream& scramble, int dim) {
  std::vector<double> unit(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t bits = sobolCoordinate(static_cast<std::uint32_t>(i), dim);
    unit[i] = static_cast<double>(owenScramble(bits, scramble)) * 0x1p-32;
  }
  return unit;
}

std::vector<Effort> drawWithKey(const Design& design, std::uint64_t key) {
  checkCount(design.count);
  for (int d = 0; d < 4; ++d) validateRange(design.ranges[d], kSweepOptions[d]);
  std::vector<Effort> sets(design.count);
  for (int d = 0; d < 4; ++d) {
    const ParameterRange& range = design.ranges[d];
    float Effort::*field = kEffortFields[d];
    if (range.lo == range.hi) {  // fixed: exactly the value, and no axis to draw
      for (Effort& set : sets) set.*field = range.lo;
      continue;
    }
    const std::vector<double> unit = drawUnitAxis(design.kind, design.count, key, d);
    for (std::size_t i = 0; i < sets.size(); ++i) sets[i].*field = mapToRange(unit[i], range);
  }
  return sets;
}

}  // namespace

std::vector<double> drawUnitAxis(DesignKind kind, std::size_t count, std::uint64_t key, int dim) {
  checkCount(count);
  if (dim < 0 || dim >= kSobolDimensions)
    throw std::invalid_argument("drawUnitAxis: no dimension " + std::to_string(dim));
  const CounterStream design(key);
  const auto d = static_cast<std::uint64_t>(dim);
  switch (kind) {
    case DesignKind::kSobol:
      return sobolAxis(count, design.child(kScrambleLabel + d), dim);
    case DesignKind::kLatinHypercube:
      return latinAxis(count, design.child(kPermutationLabel + d), design.child(kJitterLabel + d));
    case DesignKind::kUniform:
      return uniformAxis(count, design.child(kUniformLabel + d));
  }
  throw std::logic_error("drawUnitAxis: unknown design kind");
}

float mapToRange(double unit, const ParameterRange& range) {
  const double width = static_cast<double>(range.hi) - static_cast<double>(range.lo);
  // std::fma is correctly rounded everywhere; a plain lo + width * unit may or may not be fused
  // depending on the compiler and target, which would change the last bit.
  const auto value = static_cast<float>(std::fma(width, unit, static_cast<double>(range.lo)));
  return std::clamp(value, range.lo, range.hi);
}

std::uint64_t clipDesignKey(std::uint64_t seed, std::string_view clipName) {
  return CounterStream(seed).at(fnv1a64(clipName));
}

std::vector<Effort> drawDesign(const Design& design) {
  return drawWithKey(design, design.seed);
}

std::vector<Effort> drawClipDesign(const Design& design, std::string_view clipName) {
  return drawWithKey(design, clipDesignKey(design.seed, clipName));
}

}  // namespace facemote
