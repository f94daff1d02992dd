#include "host/job_route.h"

#include <algorithm>
#include <cmath>

namespace facemote::vk {

std::uint32_t sustainGroupCount(float repeats) {
  const auto whole = static_cast<std::uint32_t>(std::floor(repeats));
  const std::uint32_t passes = whole + (repeats > static_cast<float>(whole) ? 1 : 0);
  return (passes + gpu::kSustainFuse - 1) / gpu::kSustainFuse;
}

std::uint32_t sustainSpreadSteps(const gpu::JobDesc& d) {
  const std::uint32_t passes = d.spreadWhole + (d.spreadFraction > 0 ? 1 : 0);
  return passes + passes % 2;
}

void routeJob(gpu::JobDesc& d) {
  // fused.comp's envelope reaches r0 + 1 frames either side.
  const bool envelope = d.time > 0 || d.flow < 0;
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
  const bool fused = (route & (gpu::kRouteFused | gpu::kRouteFusedWide)) != 0;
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

ChunkWork chunkWork(std::span<const gpu::JobDesc> parts, bool clamp) {
  ChunkWork work;
  work.clamp = clamp;
  for (const gpu::JobDesc& d : parts) {
    work.routes |= d.route;
    work.frames = std::max(work.frames, d.frames);
    if ((d.route & gpu::kRouteAnalyze) != 0) {
      const double taps = std::min<double>(2.0 * std::floor(d.radius) + 1, d.frames);
      work.analyzeTaps = std::max(work.analyzeTaps, static_cast<std::uint32_t>(taps));
    }
    const std::uint32_t copyBack = (d.route & gpu::kRouteCopyBack) != 0 ? 1 : 0;
    work.sustainSteps =
        std::max(work.sustainSteps, d.sustainGroups + copyBack + sustainSpreadSteps(d));
  }
  return work;
}

}  // namespace facemote::vk
