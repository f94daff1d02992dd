#include "core_cpu/dataset_layout.h"

#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"

namespace facemote {

const std::vector<int>& affectedFaps() {
  static const std::vector<int> kFaps = [] {
    std::vector<int> faps;
    for (const FapInfo& info : fapTable())
      if (info.affected) faps.push_back(info.number);
    return faps;
  }();
  return kFaps;
}

std::vector<std::uint64_t> rowOffsets(std::span<const int> frames) {
  std::vector<std::uint64_t> offsets(frames.size() + 1, 0);
  for (std::size_t i = 0; i < frames.size(); ++i)
    offsets[i + 1] = offsets[i] + static_cast<std::uint64_t>(frames[i]);
  return offsets;
}

std::vector<float> affectedValues(const Clip& out) {
  const std::vector<int>& faps = affectedFaps();
  std::vector<float> values;
  values.reserve(static_cast<std::size_t>(out.frames) * faps.size());
  for (int f = 0; f < out.frames; ++f)
    for (int fap : faps) values.push_back(fapFileValue(out.value(f, fap)));
  return values;
}

std::unique_ptr<bool[]> maskValues(const Clip& clip) {
  const std::size_t count = static_cast<std::size_t>(clip.frames) * kFapCount;
  auto values = std::make_unique<bool[]>(count);
  for (std::size_t i = 0; i < count; ++i) values[i] = clip.mask.test(i);
  return values;
}

}  // namespace facemote
