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

// Fills a chunk part by part while the parts fit its limits.
class ChunkBuilder {
 public:
  explicit ChunkBuilder(const PlanLimits& limits) : limits_(limits) {}

  // Adds the part, unless the chunk holds a part already and this one would break a limit: then
  // returns false and adds nothing.
  bool add(const PlanJob& job, std::uint32_t first, std::uint32_t channels, std::uint64_t frames) {
    const std::uint32_t clip = job.clip;
    const std::uint64_t floats = std::uint64_t{channels} * paddedFrames(frames);
    const std::pair key{clip, first};
    const auto input = inputIndex_.find(key);
    const bool haveInput = input != inputIndex_.end();
    if (!chunk_.parts.empty() && !fits(floats, haveInput ? 0 : floats)) return false;
    std::uint32_t index = haveInput ? input->second : 0;
    if (!haveInput) {
      index = static_cast<std::uint32_t>(chunk_.inputs.size());
      inputIndex_.emplace(key, index);
      chunk_.inputs.push_back({clip, first, channels, chunk_.inputFloats});
      chunk_.inputFloats += floats;
    }
    const bool last = first + channels == gpu::kChannels;
    chunk_.parts.push_back({job.job, index, first, channels, chunk_.outputFloats, last});
    chunk_.outputFloats += floats;
    return true;
  }

  bool empty() const { return chunk_.parts.empty(); }

  // The chunk so far; the builder starts an empty one.
  Chunk take() {
    inputIndex_.clear();
    return std::exchange(chunk_, {});
  }

 private:
  bool fits(std::uint64_t outFloats, std::uint64_t inFloats) const {
    const std::uint64_t maxFloats = limits_.bindingBytes / kFloatBytes;
    return chunk_.parts.size() < limits_.maxParts && chunk_.outputFloats + outFloats <= maxFloats &&
           chunk_.inputFloats + inFloats <= maxFloats;
  }

  PlanLimits limits_;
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

template <typename Add>
void BatchPlan::forEachPart(ChunkStart from, Add add) const {
  for (std::size_t i = from.index; i < order_.size(); ++i) {
    const PlanJob& j = order_[i];
    const std::uint32_t per = clipChannels_[j.clip];
    for (std::uint32_t first = i == from.index ? from.firstChannel : 0; first < gpu::kChannels;
         first += per) {
      if (!add(ChunkStart{i, first}, j, first, std::min(per, gpu::kChannels - first))) return;
    }
  }
}

BatchPlan::BatchPlan(std::span<const std::uint64_t> clipFrames, std::vector<PlanJob> jobs,
                     const PlanLimits& limits)
    : limits_(limits),
      clipFrames_(clipFrames.begin(), clipFrames.end()),
      clipChannels_(clipFrames.size(), 0),
      order_(std::move(jobs)) {
  if (limits.maxParts == 0 || limits.bindingBytes < kFloatBytes) {
    throw std::invalid_argument("BatchPlan: limits allow no job part");
  }
  std::stable_sort(order_.begin(), order_.end(),
                   [](const PlanJob& a, const PlanJob& b) { return a.clip < b.clip; });
  for (const PlanJob& j : order_) {
    if (j.clip >= clipFrames_.size()) throw std::invalid_argument("BatchPlan: bad clip index");
    if (clipChannels_[j.clip] == 0) {
      clipChannels_[j.clip] = channelsPerPart(clipFrames_[j.clip], limits_);
    }
  }
  // Each chunk is made once here, for its start and its needs, then dropped.
  ChunkBuilder builder(limits_);
  const auto close = [&] {
    const Chunk chunk = builder.take();
    maxInputFloats_ = std::max(maxInputFloats_, chunk.inputFloats);
    maxOutputFloats_ = std::max(maxOutputFloats_, chunk.outputFloats);
    maxParts_ = std::max(maxParts_, static_cast<std::uint32_t>(chunk.parts.size()));
  };
  if (!order_.empty()) starts_.push_back({});
  forEachPart({}, [&](ChunkStart at, const PlanJob& j, std::uint32_t first, std::uint32_t n) {
    if (!builder.add(j, first, n, clipFrames_[j.clip])) {
      close();
      starts_.push_back(at);
      builder.add(j, first, n, clipFrames_[j.clip]);  // an empty chunk holds any one part
    }
    return true;
  });
  if (!builder.empty()) close();
}

Chunk BatchPlan::chunk(std::size_t c) const {
  ChunkBuilder builder(limits_);
  forEachPart(starts_.at(c),
              [&](ChunkStart, const PlanJob& j, std::uint32_t first, std::uint32_t n) {
                return builder.add(j, first, n, clipFrames_[j.clip]);
              });
  return builder.take();
}

}  // namespace facemote::vk
