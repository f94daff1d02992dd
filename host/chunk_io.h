#pragma once
// Moving one chunk's data between the batch's clips and the mapped buffers, in either data
// layout, and what the chunk needs of the device (its job parts, the passes it runs).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core_cpu/batch.h"
#include "core_cpu/clip.h"
#include "host/batch_planner.h"
#include "host/vulkan_options.h"
#include "shaders/modifier_layout.h"

namespace facemote::vk {

// Writes every input slice of `chunk` (the held input values of its channels) into `inputs`.
void writeInputs(const Chunk& chunk, std::span<const Clip> clips, DataLayout layout,
                 std::span<float> inputs);

// One routed JobDesc per part of `chunk` into `descs` (resized to the parts): what the passes
// read, and what chunkWork (host/job_route.h) derives the chunk's passes from.
void describeParts(const Chunk& chunk, std::span<const Clip> clips, std::span<const Job> jobs,
                   const Model& model, DataLayout layout, std::vector<gpu::JobDesc>& descs);

// Each clip's 51 affected channels' input range (ChannelStats::xmin, ::xmax; peak 0), once a run,
// the clips on up to `threads` threads.
using ClipRanges = std::array<gpu::ChannelStats, gpu::kChannels>;
std::vector<ClipRanges> inputRanges(std::span<const Clip> clips, unsigned threads = 1);

// The stats of every part of `chunk` as the passes start: its channels' input ranges.
void writeStats(const Chunk& chunk, std::span<const Job> jobs, std::span<const ClipRanges> ranges,
                std::span<gpu::ChannelStats> stats);

// How a clip's channel is masked: every frame in, none with every value 0 (the output is then 0
// too, as the input clip already has it), or otherwise.
enum class ChannelMask : std::uint8_t { kAll, kNone, kMixed };
using ClipMasks = std::array<ChannelMask, gpu::kChannels>;
// With Holding::kNone every channel is kAll, as on maskEveryAffectedFrame (Backend::runUnheld).
std::vector<ClipMasks> channelMasks(std::span<const Clip> clips, unsigned threads = 1,
                                    Holding holding = Holding::kMaskedOut);

// Parts of at least this many frames are unpacked with their frames split over threads.
constexpr int kParallelUnpackFrames = 16384;

// Copies part `part`'s channels from `outputs` into `out` (a copy of the job's input clip, whose
// masks `masks` describes), holding masked-out frames at the last masked-in output as modifyClip
// does, on up to `threads` threads for clips of kParallelUnpackFrames or more. Throws InputError
// naming a frame and FAP whose value is not finite.
void readPart(const JobPart& part, DataLayout layout, std::span<const float> outputs,
              const ClipMasks& masks, Clip& out, unsigned threads = 1);

}  // namespace facemote::vk
