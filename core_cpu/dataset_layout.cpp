#include "core_cpu/dataset_layout.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <stdexcept>

#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/frame_mask.h"
#include "core_cpu/parallel_items.h"
#include "core_cpu/vector_clones.h"

namespace facemote {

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

namespace {

// A run of consecutive FAP numbers among the affected ones.
struct FapRun {
  int first;
  int count;
};

// affectedFaps() as runs (the standard's three: 3-28, 31-42, 48-60), so that a frame's values
// are copied a run at a time rather than one index at a time.
const std::vector<FapRun>& affectedRuns() {
  static const std::vector<FapRun> runs = [] {
    std::vector<FapRun> found;
    for (int fap : affectedFaps()) {
      // OutputRows reads a frame's affected mask bits from FrameMask::low alone.
      if (fap > 64) throw std::logic_error("an affected FAP above 64");
      if (!found.empty() && found.back().first + found.back().count == fap) {
        ++found.back().count;
      } else {
        found.push_back({fap, 1});
      }
    }
    return found;
  }();
  return runs;
}

}  // namespace

void gatherAffected(const Clip& out, std::vector<float>& into) {
  const std::vector<FapRun>& runs = affectedRuns();
  into.resize(static_cast<std::size_t>(out.frames) * affectedFaps().size());
  float* at = into.data();
  for (int f = 0; f < out.frames; ++f) {
    const float* frame = &out.values[Clip::index(f, 1)];
    for (const FapRun& run : runs) at = std::copy_n(frame + run.first - 1, run.count, at);
  }
}

OutputRows::OutputRows(std::span<const Clip> clips, bool widened, unsigned threads) {
  if (!widened) return;
  inputs_.resize(clips.size());
  forEachItem(clips.size(), threads, [&](std::size_t c) { inputs_[c] = inputOf(clips[c]); });
}

OutputRows::Input OutputRows::inputOf(const Clip& clip) {
  Input input;
  gatherAffected(clip, input.written);
  for (float& v : input.written) v = writtenValue(v);  // inputs are finite (validateClip)
  input.masked.resize(input.written.size());
  std::uint8_t* at = input.masked.data();
  const std::vector<FapRun>& runs = affectedRuns();
  for (int f = 0; f < clip.frames; ++f) {              // the frame's mask as a word, not bit by bit
    const std::uint64_t low = frameMask(clip, f).low;  // the affected FAPs are 3 to 60
    for (const FapRun& run : runs) {
      for (int k = 0; k < run.count; ++k) *at++ = (low >> (run.first - 1 + k)) & 1u;
    }
  }
  return input;
}

namespace {

constexpr std::uint32_t kExponent = 0x7f800000u;  // all ones: an infinity or a NaN

// writtenValue of each value, in place; false when one is not finite. `omp simd` (with
// -fopenmp-simd, no OpenMP runtime): GCC's -O2 cost model leaves this loop scalar.
FACEMOTE_AVX2_CLONE bool writeValues(std::span<float> values) {
  std::uint32_t special = 0;
  float* v = values.data();
#pragma omp simd reduction(| : special)
  for (std::size_t i = 0; i < values.size(); ++i) {
    special |= (std::bit_cast<std::uint32_t>(v[i]) & kExponent) == kExponent ? 1u : 0u;
    v[i] = writtenValue(v[i]);
  }
  return special == 0;
}

// MaskWidening's rule (core_cpu/frame_mask.h) on written values, over a job's rows (`columns`
// values each) as one flat run: a value is masked in where the input's is, where it differs from
// the input's, and on the frame after such a run; a masked-out one holds the last masked-in one
// (0 before it), which is the row before's value, already made. Value i depends on value
// i - columns alone, so any 32 in a row are independent lanes (`safelen`), with no scalar tail
// per row. False when a value is not finite.
FACEMOTE_AVX2_CLONE bool widenRows(std::span<float> values, const float* written,
                                   const std::uint8_t* masked, std::size_t columns) {
  const std::size_t n = values.size();
  float* v = values.data();
  // Where each written value differs from the input's: every entry is written before it is read.
  // Kept from job to job on this thread, so a job allocates nothing (W1 has 60,000).
  thread_local std::vector<std::uint8_t> differs;
  if (differs.size() < n) differs.resize(n);
  std::uint8_t* d = differs.data();
  std::uint32_t special = 0;
  for (std::size_t i = 0; i < std::min(columns, n); ++i) {  // the first row: nothing before it
    special |= (std::bit_cast<std::uint32_t>(v[i]) & kExponent) == kExponent ? 1u : 0u;
    const float value = writtenValue(v[i]);
    d[i] = value != written[i] ? 1 : 0;
    v[i] = masked[i] != 0 || d[i] != 0 ? value : 0.0f;
  }
#pragma omp simd safelen(32) reduction(| : special)
  for (std::size_t i = columns; i < n; ++i) {
    special |= (std::bit_cast<std::uint32_t>(v[i]) & kExponent) == kExponent ? 1u : 0u;
    const float value = writtenValue(v[i]);
    const std::uint8_t differ = value != written[i] ? 1 : 0;
    const float before = v[i - columns];  // loaded whatever the choice: no branch in the loop
    d[i] = differ;
    v[i] = (masked[i] | differ | d[i - columns]) != 0 ? value : before;
  }
  return special == 0;
}

}  // namespace

void OutputRows::make(std::uint32_t clip, std::span<float> values) const {
  // widenMasks masks in every value that is not finite (it differs from the input's), and
  // fapFileValue refuses it.
  const bool finite = inputs_.empty() ? writeValues(values) : widen(inputs_.at(clip), values);
  if (!finite) throw std::invalid_argument("fapFileValue: value is not finite");
}

// widenRows over the job's rows: one vectorized pass (docs/performance.md, "The NumPy rows made
// in one vector pass"; column by column, as before, it could not be vectorized).
bool OutputRows::widen(const Input& input, std::span<float> values) const {
  const std::size_t columns = affectedFaps().size();
  if (values.size() != input.written.size())
    throw std::logic_error("OutputRows: an output's frames differ from its clip's");
  return widenRows(values, input.written.data(), input.masked.data(), columns);
}

std::unique_ptr<bool[]> maskValues(const Clip& clip) {
  const std::size_t count = static_cast<std::size_t>(clip.frames) * kFapCount;
  auto values = std::make_unique<bool[]>(count);
  for (std::size_t i = 0; i < count; i += 64) {  // a word at a time, not bit by bit
    const std::uint64_t bits = clip.mask.word(i);
    const std::size_t n = std::min<std::size_t>(64, count - i);
    for (std::size_t k = 0; k < n; ++k) values[i + k] = ((bits >> k) & 1u) != 0;
  }
  return values;
}

}  // namespace facemote
