#include "host/job_route.h"

#include <algorithm>
#include <cmath>

namespace facemote::vk {

std::uint32_t sustainPassCount(float repeats) {
  const auto whole = static_cast<std::uint32_t>(std::floor(repeats));
  return whole + (repeats > static_cast<float>(whole) ? 1 : 0);
}

std::uint32_t sustainGroupCount(float repeats) {
  return (sustainPassCount(repeats) + gpu::kSustainFuse - 1) / gpu::kSustainFuse;
}

std::uint32_t sustainStages(std::uint32_t passes) {
  for (std::uint32_t stages : kSustainStageCounts) {
    if (passes != 0 && passes <= stages) return stages;
  }
  return gpu::kSustainFuse;
}

std::uint32_t sustainSpreadSteps(const gpu::JobDesc& d) {
  const std::uint32_t passes = d.spreadWhole + (d.spreadFraction > 0 ? 1 : 0);
  return passes + passes % 2;
}

namespace {

// Whether the part needs step A's envelope: for Quick, or for its Free movement.
bool needsEnvelope(const gpu::JobDesc& d) {
  return d.time > 0 || d.flow < 0;
}

// Whether `route` sends the part through fused.comp.
bool fusedRoute(std::uint32_t route) {
  return (route & (gpu::kRouteFused | gpu::kRouteFusedWide)) != 0;
}

// The cascade size of group `group` for a part of `passes` box passes (it has more than the
// earlier groups' group * kSustainFuse).
std::uint32_t groupStages(std::uint32_t passes, std::uint32_t group) {
  return sustainStages(std::min(passes - group * gpu::kSustainFuse, gpu::kSustainFuse));
}

// sustain.comp's steps of a Sustained part: its groups, its copy back, its spread passes.
std::uint32_t sustainStepsOf(const gpu::JobDesc& d) {
  const std::uint32_t copyBack = (d.route & gpu::kRouteCopyBack) != 0 ? 1 : 0;
  return d.sustainGroups + copyBack + sustainSpreadSteps(d);
}

}  // namespace

void routeJob(gpu::JobDesc& d) {
  // fused.comp's envelope reaches r0 + 1 frames either side.
  const bool envelope = needsEnvelope(d);
  const double reach = std::floor(d.radius) + 1;
  std::uint32_t route = 0;
  if (!envelope || reach <= gpu::kFusedReach) {
    route = gpu::kRouteFused;
  } else if (reach <= gpu::kFusedReachWide) {
    route = gpu::kRouteFusedWide;
  } else {
    route = gpu::kRouteModulate | (envelope ? gpu::kRouteAnalyze : 0u) |
            (d.flow < 0 ? gpu::kRouteFree : 0u) | (d.time > 0 ? gpu::kRouteQuick : 0u);
  }
  const bool fused = fusedRoute(route);
  if (fused && envelope) route |= static_cast<std::uint32_t>(reach - 1) << gpu::kRouteRadiusShift;
  d.sustainGroups = sustainGroupCount(d.repeats);
  const bool odd = d.sustainGroups % 2 == 1;
  if (d.time < 0) {
    route |= gpu::kRouteSustain;
    if (fused && d.sustainGroups > 0) route |= gpu::kRouteSustainModulates;
    // A fused part's y can start where an odd count of groups ends in the output; the others'
    // y is in the output, and an odd count ends in the envelope.
    if (fused && odd) route |= gpu::kRouteSustainFromEnvelope;
    if (!fused && odd) route |= gpu::kRouteCopyBack;
  }
  d.route = route;
}

bool fusedEnvelope(const gpu::JobDesc& d) {
  return fusedRoute(d.route) && needsEnvelope(d);
}

namespace {

// The sort key of orderForFused: 0 for a part fused.comp serves without an envelope or not at
// all, 1 + r0 with one.
std::uint32_t fusedKey(const gpu::JobDesc& d) {
  return fusedEnvelope(d) ? 1 + (d.route >> gpu::kRouteRadiusShift) : 0;
}

// Widens `range` to hold part p.
void include(PartRange& range, std::uint32_t p) {
  if (range.count == 0) range.first = p;
  range.count = p + 1 - range.first;
}

}  // namespace

void orderForFused(std::span<gpu::JobDesc> parts) {
  std::stable_sort(parts.begin(), parts.end(), [](const gpu::JobDesc& a, const gpu::JobDesc& b) {
    return fusedKey(a) < fusedKey(b);
  });
}

ChunkWork chunkWork(std::span<const gpu::JobDesc> parts, bool clamp) {
  ChunkWork work;
  work.clamp = clamp;
  for (std::uint32_t p = 0; p < parts.size(); ++p) {
    const gpu::JobDesc& d = parts[p];
    work.routes |= d.route;
    if (fusedEnvelope(d)) {
      const std::uint32_t r0 = d.route >> gpu::kRouteRadiusShift;
      work.fusedRadii |= std::uint32_t{1} << r0;
      include(work.fusedParts.at(r0), p);
    } else if (fusedRoute(d.route)) {
      include(work.fusedPlain, p);
    }
    work.frames = std::max(work.frames, d.frames);
    if ((d.route & gpu::kRouteAnalyze) != 0) {
      const double taps = std::min<double>(2.0 * std::floor(d.radius) + 1, d.frames);
      work.analyzeTaps = std::max(work.analyzeTaps, static_cast<std::uint32_t>(taps));
    }
    if ((d.route & gpu::kRouteSustain) == 0) continue;
    const std::uint32_t steps = sustainStepsOf(d);
    work.sustainOrder.push_back({p, sustainPassCount(d.repeats), steps});
    work.sustainSteps = std::max(work.sustainSteps, steps);
  }
  std::stable_sort(work.sustainOrder.begin(), work.sustainOrder.end(),
                   [](const SustainPart& a, const SustainPart& b) { return a.passes < b.passes; });
  work.orderWords = static_cast<std::uint32_t>(parts.size() * gpu::kJobDescWords);
  return work;
}

void addPipelineNeeds(const gpu::JobDesc& d, PipelineNeeds& needs) {
  needs.routes |= d.route;
  if (fusedEnvelope(d)) {
    needs.fusedRadii |= std::uint32_t{1} << (d.route >> gpu::kRouteRadiusShift);
  } else if (fusedRoute(d.route)) {
    needs.fusedPlain = true;
  }
  if ((d.route & gpu::kRouteSustain) == 0) return;
  const std::uint32_t passes = sustainPassCount(d.repeats);
  for (std::uint32_t g = 0; g < d.sustainGroups; ++g)
    needs.sustainStages |= std::uint32_t{1} << groupStages(passes, g);
  if (sustainStepsOf(d) > d.sustainGroups) needs.sustainPast = true;
}

std::vector<SustainDispatch> sustainDispatches(const ChunkWork& work, std::uint32_t step) {
  const std::vector<SustainPart>& order = work.sustainOrder;
  // Passes of earlier groups (a step past every group's counts as all of level 0's).
  const std::uint32_t before =
      std::min(step, gpu::kSustainLevelPasses / gpu::kSustainFuse) * gpu::kSustainFuse;
  // Passes ascend, so the parts whose groups end before this step come first.
  std::uint32_t past = 0;
  bool pastWork = false;
  for (; past < order.size() && order[past].passes <= before; ++past)
    pastWork = pastWork || order[past].steps > step;
  std::vector<SustainDispatch> dispatches;
  if (pastWork) dispatches.push_back({{0, past}, 0});
  for (std::uint32_t p = past; p < order.size(); ++p) {
    const std::uint32_t stages = groupStages(order[p].passes, before / gpu::kSustainFuse);
    if (dispatches.empty() || dispatches.back().stages != stages) {
      dispatches.push_back({{p, 0}, stages});
    }
    ++dispatches.back().places.count;
  }
  return dispatches;
}

}  // namespace facemote::vk
