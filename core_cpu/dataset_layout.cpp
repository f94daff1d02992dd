#include "core_cpu/dataset_layout.h"

#include <algorithm>
#include <stdexcept>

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
  std::vector<float> values;
  gatherAffected(out, values);
  for (float& v : values) v = fapFileValue(v);
  return values;
}

void gatherAffected(const Clip& out, std::vector<float>& into) {
  const std::vector<int>& faps = affectedFaps();
  into.resize(static_cast<std::size_t>(out.frames) * faps.size());
  float* at = into.data();
  for (int f = 0; f < out.frames; ++f) {
    const float* frame = &out.values[Clip::index(f, 1)];
    for (int fap : faps) *at++ = frame[fap - 1];
  }
}

OutputRows::OutputRows(std::span<const Clip> clips, bool widened) {
  if (!widened) return;
  const std::vector<int>& faps = affectedFaps();
  for (const Clip& clip : clips) {
    Input input;
    gatherAffected(clip, input.written);
    for (float& v : input.written) v = writtenValue(v);  // inputs are finite (validateClip)
    input.masked.reserve(input.written.size());
    for (int f = 0; f < clip.frames; ++f)
      for (int fap : faps) input.masked.push_back(clip.masked(f, fap) ? 1 : 0);
    inputs_.push_back(std::move(input));
  }
}

void OutputRows::make(std::uint32_t clip, std::span<float> values) const {
  bool finite = true;
  for (float& v : values) {
    finite &= std::isfinite(v);  // not &&: no branch in the loop
    v = writtenValue(v);
  }
  // widenMasks masks in every value that is not finite (it differs from the input's), and
  // fapFileValue refuses it.
  if (!finite) throw std::invalid_argument("fapFileValue: value is not finite");
  if (!inputs_.empty()) widen(inputs_.at(clip), values);
}

// MaskWidening's rule (core_cpu/frame_mask.h), column by column, on written values: a value is
// masked in where the input's is, where it differs from the input's, and on the frame after such
// a run; a masked-out one holds the last masked-in one (0 before it). Column by column, not
// through MaskWidening's frame at a time: on W1's short clips that measured 1.4x this loop's
// CPU (docs/performance.md, "The output side off the critical path"). A block of kWidenFrames
// frames at a time, each column's state carried from block to block: a whole long clip's column at
// once (W2's 100,000 frames, 20 MB of rows) read a cache line for every value, 51 times over.
void OutputRows::widen(const Input& input, std::span<float> values) const {
  constexpr std::size_t kWidenFrames = 256;  // 51 KB of rows: in the L2 cache
  const std::size_t columns = affectedFaps().size();
  if (values.size() != input.written.size())
    throw std::logic_error("OutputRows: an output's frames differ from its clip's");
  const std::size_t frames = values.size() / columns;
  std::vector<std::uint8_t> differedBefore(columns, 0);
  std::vector<float> held(columns, 0.0f);
  for (std::size_t first = 0; first < frames; first += kWidenFrames) {
    const std::size_t end = std::min(frames, first + kWidenFrames) * columns;
    for (std::size_t k = 0; k < columns; ++k) {
      bool before = differedBefore[k] != 0;
      float last = held[k];
      for (std::size_t i = first * columns + k; i < end; i += columns) {
        const bool differs = values[i] != input.written[i];
        if (input.masked[i] != 0 || differs || before) last = values[i];
        before = differs;
        values[i] = last;
      }
      differedBefore[k] = before ? 1 : 0;
      held[k] = last;
    }
  }
}

std::unique_ptr<bool[]> maskValues(const Clip& clip) {
  const std::size_t count = static_cast<std::size_t>(clip.frames) * kFapCount;
  auto values = std::make_unique<bool[]>(count);
  for (std::size_t i = 0; i < count; ++i) values[i] = clip.mask.test(i);
  return values;
}

}  // namespace facemote
