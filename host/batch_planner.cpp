#include "host/batch_planner.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "core_cpu/error.h"
#include "shaders/modifier_layout.h"

namespace facemote::vk {
namespace {

constexpr std::uint64_t kFloatBytes = 4;

// Fills chunks part by part, closing one when the next part would break a limit.
class ChunkBuilder {
 public:
  explicit ChunkBuilder(const PlanLimits& limits) : limits_(limits) {}

  void add(std::size_t job, std::uint32_t clip, std::uint32_t first, std::uint32_t channels,
           std::uint64_t frames, bool last) {
    const std::uint64_t floats = std::uint64_t{channels} * paddedFrames(frames);
    const std::pair key{clip, first};
    const bool haveInput = inputIndex_.contains(key);
    if (!fits(floats, haveInput ? 0 : floats)) close();
    if (!inputIndex_.contains(key)) {
      inputIndex_[key] = static_cast<std::uint32_t>(chunk_.inputs.size());
      chunk_.inputs.push_back({clip, first, channels, chunk_.inputFloats});
      chunk_.inputFloats += floats;
    }
    chunk_.parts.push_back({job, inputIndex_[key], first, channels, chunk_.outputFloats, last});
    chunk_.outputFloats += floats;
  }

  BatchPlan finish() {
    close();
    return std::move(plan_);
  }

 private:
  bool fits(std::uint64_t outFloats, std::uint64_t inFloats) const {
    const std::uint64_t maxFloats = limits_.bindingBytes / kFloatBytes;
    return chunk_.parts.size() < limits_.maxParts && chunk_.outputFloats + outFloats <= maxFloats &&
           chunk_.inputFloats + inFloats <= maxFloats;
  }

  void close() {
    if (chunk_.parts.empty()) return;
    plan_.maxInputFloats = std::max(plan_.maxInputFloats, chunk_.inputFloats);
    plan_.maxOutputFloats = std::max(plan_.maxOutputFloats, chunk_.outputFloats);
    plan_.maxParts = std::max(plan_.maxParts, static_cast<std::uint32_t>(chunk_.parts.size()));
    plan_.chunks.push_back(std::move(chunk_));
    chunk_ = {};
    inputIndex_.clear();
  }

  PlanLimits limits_;
  BatchPlan plan_;
  Chunk chunk_;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> inputIndex_;
};

}  // namespace

std::uint64_t paddedFrames(std::uint64_t frames) {
  return (frames + gpu::kQuad - 1) / gpu::kQuad * gpu::kQuad;
}

std::uint32_t channelsPerPart(std::uint64_t frames, const PlanLimits& limits) {
  const std::uint64_t maxFloats = limits.bindingBytes / kFloatBytes;
  const std::uint64_t row = paddedFrames(frames);
  if (frames == 0 || row > maxFloats) {
    throw InputError("a clip of " + std::to_string(frames) + " frames does not fit the device: " +
                     "one channel needs " + std::to_string(row * kFloatBytes) +
                     " bytes, but a buffer binding holds at most " +
                     std::to_string(limits.bindingBytes) + " (at most " +
                     std::to_string(maxFloats / gpu::kQuad * gpu::kQuad) + " frames)");
  }
  const std::uint64_t fit = std::min<std::uint64_t>(gpu::kChannels, maxFloats / row);
  const std::uint64_t parts = (gpu::kChannels + fit - 1) / fit;
  return static_cast<std::uint32_t>((gpu::kChannels + parts - 1) / parts);
}

BatchPlan planBatch(std::span<const std::uint64_t> clipFrames, std::span<const PlanJob> jobs,
                    const PlanLimits& limits) {
  if (limits.maxParts == 0 || limits.bindingBytes < kFloatBytes) {
    throw std::invalid_argument("planBatch: limits allow no job part");
  }
  std::vector<PlanJob> order(jobs.begin(), jobs.end());
  std::stable_sort(order.begin(), order.end(),
                   [](const PlanJob& a, const PlanJob& b) { return a.clip < b.clip; });
  ChunkBuilder builder(limits);
  for (const PlanJob& j : order) {
    if (j.clip >= clipFrames.size()) throw std::invalid_argument("planBatch: bad clip index");
    const std::uint64_t frames = clipFrames[j.clip];
    const std::uint32_t per = channelsPerPart(frames, limits);
    for (std::uint32_t first = 0; first < gpu::kChannels; first += per) {
      const std::uint32_t channels = std::min(per, gpu::kChannels - first);
      builder.add(j.job, j.clip, first, channels, frames, first + channels == gpu::kChannels);
    }
  }
  return builder.finish();
}

}  // namespace facemote::vk
