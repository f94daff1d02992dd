#pragma once
// The route each job part takes through the passes, decided here once (the kRoute* flags in
// shaders/modifier_layout.h), and what a chunk's parts ask of the passes. Pure logic: no Vulkan,
// unit-tested without a device (tests/host/job_route_test.cpp).
#include <cstdint>
#include <span>

#include "shaders/modifier_layout.h"

namespace facemote::vk {

// The sustain.comp groups (dispatches of kSustainFuse box passes) that Sustained's `repeats`
// passes take, counted from the float the shader reads: ceil(repeats) passes, the last one
// fractional.
std::uint32_t sustainGroupCount(float repeats);

// The sustain.comp dispatches of Sustained's passes past level 0 (high rates; spreadWhole and
// spreadFraction), one a pass, rounded up to even so that they end in the output, where they
// start (modifier_common.glsl's spreadSteps counts the same).
std::uint32_t sustainSpreadSteps(const gpu::JobDesc& d);

// Sets d.route and d.sustainGroups from the part's job-level fields (time, flow, radius,
// repeats): fused at the narrowest reach that holds its envelope (kFusedReach, then
// kFusedReachWide), else the separate passes; then Sustained, reading y where an odd group count
// ends in the output (fused parts) or copying back (the others).
void routeJob(gpu::JobDesc& d);

// What a chunk asks of the passes.
struct ChunkWork {
  std::uint32_t routes = 0;        // every part's route flags, or-ed: a pass none names is skipped
  bool clamp = false;              // the model has ranges: clamp.comp runs
  std::uint32_t frames = 0;        // the longest part's frames
  std::uint32_t analyzeTaps = 1;   // the most window taps one frame of analyze.comp reads
  std::uint32_t sustainSteps = 0;  // sustain.comp dispatches: groups, copy back, spread passes

  bool runs(std::uint32_t route) const { return (routes & route) != 0; }
};

// The work of a chunk whose parts are `parts` (routed JobDescs); `clamp`: the model has ranges.
ChunkWork chunkWork(std::span<const gpu::JobDesc> parts, bool clamp);

}  // namespace facemote::vk
