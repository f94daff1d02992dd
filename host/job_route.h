#pragma once
// The route each job part takes through the passes, decided here once (the kRoute* flags in
// shaders/modifier_layout.h), and what a chunk's parts ask of the passes. Pure logic: no Vulkan,
// unit-tested without a device (tests/host/job_route_test.cpp).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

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
// kFusedReachWide; with its r0 from kRouteRadiusShift up when it has one), else the separate
// passes; then Sustained, reading y where an odd group count ends in the output (fused parts) or
// copying back (the others).
void routeJob(gpu::JobDesc& d);

// Whether a routed part runs fused.comp with an envelope: the pipeline of its r0 serves it.
bool fusedEnvelope(const gpu::JobDesc& d);

// The box passes `repeats` takes in all: ceil(repeats), the last one fractional.
std::uint32_t sustainPassCount(float repeats);

// sustain.comp's cascade stages for a group of `passes` box passes: the fewest of
// kSustainStageCounts that hold them (kSustainFuse for 0: the dispatch runs no cascade).
std::uint32_t sustainStages(std::uint32_t passes);

// The cascade sizes sustain.comp is built with: even (each pair of stages lags 3 frames), with a
// lag that is not a whole number of quads (its delay line would be empty).
inline constexpr std::array<std::uint32_t, 5> kSustainStageCounts{2, 4, 6, 10, gpu::kSustainFuse};

// Orders a chunk's routed parts so that those fused.comp serves with an envelope come last,
// grouped by r0 (stable): each r0's dispatch then covers its own parts only. The JobDescs say
// where each part's data lies, so their order changes no output.
void orderForFused(std::span<gpu::JobDesc> parts);

// Parts [first, first + count) of a chunk.
struct PartRange {
  std::uint32_t first = 0;
  std::uint32_t count = 0;
};

// A part sustain.comp serves: its index in the chunk, its box passes at level 0 and its steps
// (groups, copy back, spread passes).
struct SustainPart {
  std::uint32_t part = 0;
  std::uint32_t passes = 0;
  std::uint32_t steps = 0;
};

// What a chunk asks of the passes.
struct ChunkWork {
  std::uint32_t routes = 0;      // every part's route flags, or-ed: a pass none names is skipped
  std::uint32_t fusedRadii = 0;  // bit r0 set: a fused part with an envelope has that r0
  // The parts from the first to the last fused part with envelope r0 (fusedParts[r0]) and
  // without an envelope (fusedPlain; count 0: none).
  std::array<PartRange, gpu::kFusedReachWide> fusedParts{};
  PartRange fusedPlain;
  bool clamp = false;              // the model has ranges: clamp.comp runs
  std::uint32_t frames = 0;        // the longest part's frames
  std::uint32_t analyzeTaps = 1;   // the most window taps one frame of analyze.comp reads
  std::uint32_t sustainSteps = 0;  // sustain.comp steps: groups, copy back, spread passes
  // The parts sustain.comp serves, fewest box passes first (stable): its lanes index this order
  // (the host writes the parts' indices after the JobDescs, at word orderWords), so that in each
  // group the parts of one cascade size are one range of it (sustainDispatches).
  std::vector<SustainPart> sustainOrder;
  std::uint32_t orderWords = 0;

  bool runs(std::uint32_t route) const { return (routes & route) != 0; }
};

// The work of a chunk whose parts are `parts` (routed JobDescs); `clamp`: the model has ranges.
ChunkWork chunkWork(std::span<const gpu::JobDesc> parts, bool clamp);

// The pipeline variants (specialization constant 2) a run's parts use, gathered from their
// JobDescs before the first chunk so that they can be created together (ModifierKernels::prepare).
struct PipelineNeeds {
  std::uint32_t routes = 0;         // every part's route flags, or-ed
  std::uint32_t fusedRadii = 0;     // bit r0: a fused part with an envelope of that r0
  bool fusedPlain = false;          // a fused part without an envelope
  std::uint32_t sustainStages = 0;  // bit s: a group runs an s-stage cascade
  bool sustainPast = false;         // a part copies back or spreads after its groups
};

// Adds what routed part `d` uses: its route's passes, its r0, its cascade size in each group.
void addPipelineNeeds(const gpu::JobDesc& d, PipelineNeeds& needs);

// One sustain.comp dispatch of a step: a range of ChunkWork::sustainOrder and the cascade size it
// runs (0: the parts in it are past their groups, copying back or spreading: any size serves).
struct SustainDispatch {
  PartRange places;
  std::uint32_t stages = 0;
};

// sustain.comp's dispatches at `step`: the parts past their groups that still have a step to run
// (one range: the order's start), then one range per cascade size of the parts in group `step`.
std::vector<SustainDispatch> sustainDispatches(const ChunkWork& work, std::uint32_t step);

}  // namespace facemote::vk
