#include "host/modifier_model.h"

#include <cmath>
#include <numbers>

#include "core_cpu/fap_table.h"
#include "core_cpu/ranges.h"
#include "core_cpu/tables.h"
#include "host/job_route.h"

namespace facemote::vk {

// describeJob splits Sustained's passes into levels as the reference does (sustainLevels).
static_assert(gpu::kSustainLevelPasses == static_cast<gpu::uint>(facemote::kSustainLevelPasses));

namespace {

std::array<int, gpu::kChannels> listChannels() {
  std::array<int, gpu::kChannels> faps{};
  std::size_t c = 0;
  for (const FapInfo& info : fapTable()) {
    if (info.affected) faps.at(c++) = info.number;
  }
  return faps;
}

gpu::uint regionCode(FreeRegion region) {
  switch (region) {
    case FreeRegion::kBrows:
      return gpu::kRegionBrows;
    case FreeRegion::kCornerLips:
      return gpu::kRegionCornerLips;
    case FreeRegion::kCheeks:
      return gpu::kRegionCheeks;
    default:
      return gpu::kRegionNone;
  }
}

// A phase in radians as cycles in [0, 1).
float cycles(double radians) {
  const double c = radians / (2 * std::numbers::pi);
  return static_cast<float>(c - std::floor(c));
}

void packChannel(const Model& model, std::size_t c, gpu::ModelTables& t) {
  const int fap = channelFaps()[c];
  const ElementRow slopes = channelSlopes(model.tables, fap);
  const ElementRow offsets = channelOffsets(model.tables, fap);
  for (std::size_t k = 0; k < gpu::kElements; ++k) {
    t.slope[c * gpu::kElements + k] = static_cast<float>(slopes[k]);
    t.offset[c * gpu::kElements + k] = static_cast<float>(offsets[k]);
  }
  t.region[c] = regionCode(freeRegion(fap));
  if (!model.ranges) return;
  if (const auto bounds = caricatureBounds(*model.ranges, fap)) {
    t.rangeLo[c] = static_cast<float>(bounds->first);
    t.rangeHi[c] = static_cast<float>(bounds->second);
    t.hasRange[c] = 1;
  }
}

}  // namespace

const std::array<int, gpu::kChannels>& channelFaps() {
  static const std::array<int, gpu::kChannels> kFaps = listChannels();
  return kFaps;
}

gpu::ModelTables packModel(const Model& model) {
  gpu::ModelTables t{};
  for (std::size_t c = 0; c < gpu::kChannels; ++c) packChannel(model, c, t);
  const Constants& k = model.tables.constants;
  t.epsI0 = static_cast<float>(k.epsI0);
  t.kAlpha = static_cast<float>(k.kAlpha);
  t.nMax = static_cast<float>(k.quickNMax);
  t.freeAmplitude = static_cast<float>(k.freeAmplitude);
  t.phaseBrows = cycles(k.phaseBrows);
  t.phaseCornerLips = cycles(k.phaseCornerLips);
  t.phaseCheeks = cycles(k.phaseCheeks);
  return t;
}

gpu::JobDesc describeJob(const Effort& effort, double fps, const Constants& constants) {
  gpu::JobDesc d{};
  d.space = effort.space;
  d.weight = effort.weight;
  d.time = effort.time;
  d.flow = effort.flow;
  d.radius = static_cast<float>(timeRadius(constants, fps, effort.time));
  const SustainLevels levels =
      sustainLevels(sustainedRepeats(constants, elementStrength(effort, kSustained), fps));
  d.repeats = static_cast<float>(levels[0]);
  double spread = 0;  // levels 1, 2, ...: all but the last are whole
  for (int level = 1; level < kSustainLevels; ++level) spread += levels[level];
  d.spreadWhole = static_cast<gpu::uint>(std::floor(spread));
  d.spreadFraction = static_cast<float>(spread - std::floor(spread));
  for (int j = 0; j < 3; ++j) {
    // fract(nu * 2^(10j) / fps): fmod is exact, so only the division rounds.
    const double perStep = std::fmod(std::ldexp(constants.freeFrequencyHz, 10 * j), fps) / fps;
    const double hi = std::floor(std::ldexp(perStep, 12)) / 4096.0;  // a multiple of 2^-12
    d.cyclesHi[j] = static_cast<float>(hi);
    d.cyclesLo[j] = static_cast<float>(perStep - hi);
  }
  routeJob(d);
  return d;
}

}  // namespace facemote::vk
