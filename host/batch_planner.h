#pragma once
// Packs a batch's jobs into chunks that fit the device: pure logic, no Vulkan, unit-tested alone.
//
// A job part is channels [firstChannel, firstChannel + channels) of one job (all 51 unless the
// clip is too long for one binding: channels are independent, so a long clip is split by channel).
// A chunk is what one submission runs, one dispatch per pass serving all its parts: its inputs
// (each clip part it needs, once), its parts' outputs, envelopes and stats each fit one binding.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace facemote::vk {

// What bounds a chunk. Sizes are in bytes; a binding holds floats (4 bytes).
struct PlanLimits {
  std::uint64_t bindingBytes = 128u << 20;  // the most one buffer binding may hold
  std::uint32_t maxParts = 16384;           // job parts per chunk (invocations = 51 x parts)
};

// A job the plan must run: batch job index `job` on batch clip `clip`.
struct PlanJob {
  std::size_t job = 0;
  std::uint32_t clip = 0;
};

// Channels [firstChannel, firstChannel + channels) of clip `clip`, at `offset` floats in the
// chunk's input buffer (channels x paddedFrames(frames) floats).
struct InputSlice {
  std::uint32_t clip = 0;
  std::uint32_t firstChannel = 0;
  std::uint32_t channels = 0;
  std::uint64_t offset = 0;
  bool operator==(const InputSlice&) const = default;
};

// One job part: its input slice (an index into Chunk::inputs) and its output at `offset` floats.
struct JobPart {
  std::size_t job = 0;
  std::uint32_t input = 0;
  std::uint32_t firstChannel = 0;
  std::uint32_t channels = 0;
  std::uint64_t offset = 0;
  bool lastOfJob = true;  // the job's output is complete once this part is
  bool operator==(const JobPart&) const = default;
};

struct Chunk {
  std::vector<InputSlice> inputs;
  std::vector<JobPart> parts;
  std::uint64_t inputFloats = 0;
  std::uint64_t outputFloats = 0;  // also the envelope's size
  bool operator==(const Chunk&) const = default;
};

// The frames a part's rows hold: `frames` padded to a whole quad (gpu::kQuad), so that the
// streaming passes move vec4s and every part starts on a quad.
std::uint64_t paddedFrames(std::uint64_t frames);

// The channels of each part of a clip of `frames` frames: all 51 when they fit one binding, else
// as few equal parts as fit. Throws InputError when one channel alone exceeds the binding.
std::uint32_t channelsPerPart(std::uint64_t frames, const PlanLimits& limits);

// Where a chunk starts: the part from channel `firstChannel` of jobs()[index].
struct ChunkStart {
  std::size_t index = 0;
  std::uint32_t firstChannel = 0;
};

// The chunks running every job in `jobs` (grouped by clip so each clip is uploaded once per chunk;
// a job's parts are consecutive). The plan keeps where each chunk starts and makes its parts when
// it is asked for (chunk()): a part a job kept for the whole run was 40 bytes a job, 240 MB of a
// 6,000,000-job augment (docs/performance.md, "Peak memory of `augment --format npy`").
class BatchPlan {
 public:
  BatchPlan() = default;
  // `clipFrames[i]` is clip i's frame count. Throws InputError when a clip cannot fit
  // (channelsPerPart) and std::invalid_argument for bad limits or a bad clip index.
  BatchPlan(std::span<const std::uint64_t> clipFrames, std::vector<PlanJob> jobs,
            const PlanLimits& limits);

  // The jobs in plan order (stably sorted by clip): what a plan with other limits starts from.
  std::span<const PlanJob> jobs() const { return order_; }
  std::size_t chunkCount() const { return starts_.size(); }
  // Chunk `c` (< chunkCount()), the same each time it is made.
  Chunk chunk(std::size_t c) const;

  // The largest chunk's needs: buffers allocated once at these sizes serve every chunk.
  std::uint64_t maxInputFloats() const { return maxInputFloats_; }
  std::uint64_t maxOutputFloats() const { return maxOutputFloats_; }
  std::uint32_t maxParts() const { return maxParts_; }

 private:
  // Calls add(at, job, channels [first, first + channels)) for each part from `from` on, in plan
  // order, until add returns false.
  template <typename Add>
  void forEachPart(ChunkStart from, Add add) const;

  PlanLimits limits_;
  std::vector<std::uint64_t> clipFrames_;
  std::vector<std::uint32_t> clipChannels_;  // channelsPerPart of each clip a job runs on
  std::vector<PlanJob> order_;               // the jobs, stably sorted by clip
  std::vector<ChunkStart> starts_;
  std::uint64_t maxInputFloats_ = 0;
  std::uint64_t maxOutputFloats_ = 0;
  std::uint32_t maxParts_ = 0;
};

}  // namespace facemote::vk
