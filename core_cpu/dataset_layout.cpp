#include "core_cpu/dataset_layout.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <stdexcept>

#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/frame_mask.h"
#include "core_cpu/output_rows_avx512.h"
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
  int column;  // where `first` is among the affected FAPs: its column in a job's rows
};

// affectedFaps() as runs (the standard's three: 3-28, 31-42, 48-60), so that a frame's values
// are copied a run at a time rather than one index at a time.
const std::vector<FapRun>& affectedRuns() {
  static const std::vector<FapRun> runs = [] {
    std::vector<FapRun> found;
    int column = 0;
    for (int fap : affectedFaps()) {
      // OutputRows reads a frame's affected mask bits from FrameMask::low alone, and holds a
      // row's columns in one word.
      if (fap > 64) throw std::logic_error("an affected FAP above 64");
      if (!found.empty() && found.back().first + found.back().count == fap) {
        ++found.back().count;
      } else {
        found.push_back({fap, 1, column});
      }
      ++column;
    }
    return found;
  }();
  return runs;
}

// Frames [first, end) of gatherAffected(out, ...), into `into`'s rows (already sized).
void gatherRows(const Clip& out, float* into, int first, int end) {
  float* at = into + static_cast<std::size_t>(first) * affectedFaps().size();
  const std::vector<FapRun>& runs = affectedRuns();  // once: each call tests its static's guard
  for (int f = first; f < end; ++f) {
    const float* frame = &out.values[Clip::index(f, 1)];
    for (const FapRun& run : runs) at = std::copy_n(frame + run.first - 1, run.count, at);
  }
}

}  // namespace

void gatherAffected(const Clip& out, std::vector<float>& into) {
  into.resize(static_cast<std::size_t>(out.frames) * affectedFaps().size());
  gatherRows(out, into.data(), 0, out.frames);
}

OutputRows::OutputRows(std::span<const Clip> clips, bool widened, unsigned threads, Path path)
    : avx512_(path == Path::kFastest && haveAvx512Rows()) {
  if (!widened) return;
  inputs_.resize(clips.size());
  forEachItem(clips.size(), threads, [&](std::size_t c) { inputs_[c] = inputOf(clips[c]); });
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

// Whether every one of `values` is its own written value, as a value read from a FAP file is.
FACEMOTE_AVX2_CLONE bool allWritten(std::span<const float> values) {
  std::uint32_t moved = 0;
  const float* v = values.data();
#pragma omp simd reduction(| : moved)
  for (std::size_t i = 0; i < values.size(); ++i) moved |= writtenValue(v[i]) != v[i] ? 1u : 0u;
  return moved == 0;
}

std::uint64_t lowBits(std::size_t count) {
  return count >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << count) - 1;
}

// The columns of a job's row whose values differ from its input's frame: `input` the frame's
// kFapCount values, or its affected values alone (51 floats) when `gathered`.
std::uint64_t differingColumns(const float* row, const float* input, bool gathered,
                               std::span<const FapRun> runs) {
  if (gathered) return differingBits(row, input, static_cast<int>(affectedFaps().size()));
  std::uint64_t bits = 0;
  for (const FapRun& run : runs)
    bits |= differingBits(row + run.column, input + run.first - 1, run.count) << run.column;
  return bits;
}

// The columns that frame `f` of `clip` masks in.
std::uint64_t maskedColumns(const Clip& clip, int f, std::span<const FapRun> runs) {
  const std::uint64_t low = frameMask(clip, f).low;  // the affected FAPs are 3 to 60
  std::uint64_t bits = 0;
  for (const FapRun& run : runs)
    bits |= ((low >> (run.first - 1)) & lowBits(static_cast<std::size_t>(run.count))) << run.column;
  return bits;
}

// Rows written, then widened, a block at a time: the block is still in cache for the second.
constexpr int kBlockRows = 256;

}  // namespace

OutputRows::Input OutputRows::inputOf(const Clip& clip) {
  Input input{&clip, {}};
  if (!allWritten(clip.values)) {  // inputs are finite (validateClip)
    gatherAffected(clip, input.written);
    for (float& v : input.written) v = writtenValue(v);
  }
  return input;
}

void OutputRows::make(std::uint32_t clip, const Clip& out, std::vector<float>& rows) const {
  const Input* input = inputs_.empty() ? nullptr : &inputs_.at(clip);
  if (input != nullptr && out.frames != input->clip->frames)
    throw std::logic_error("OutputRows: an output's frames differ from its clip's");
  rows.resize(static_cast<std::size_t>(out.frames) * affectedFaps().size());
  const bool finite = avx512_ && (input == nullptr || input->written.empty())
                          ? makeRowsAvx512(input ? input->clip : nullptr, out, rows.data())
                          : portableRows(input, out, rows.data());
  // widenMasks masks in every value that is not finite (it differs from the input's), and
  // fapFileValue refuses it.
  if (!finite) throw std::invalid_argument("fapFileValue: value is not finite");
}

bool OutputRows::portableRows(const Input* input, const Clip& out, float* rows) {
  const std::size_t columns = affectedFaps().size();
  std::uint64_t before = 0;  // the columns that differed on the row before
  bool finite = true;
  for (int first = 0; first < out.frames; first += kBlockRows) {
    const int end = std::min(out.frames, first + kBlockRows);
    gatherRows(out, rows, first, end);
    float* block = rows + static_cast<std::size_t>(first) * columns;
    finite = writeValues({block, static_cast<std::size_t>(end - first) * columns}) && finite;
    if (input != nullptr) widen(*input, rows, first, end, before);
  }
  return finite;
}

// MaskWidening's rule (core_cpu/frame_mask.h) a row at a time, its columns as the bits of one
// word: a value is masked in where the input's is, where it differs from the input's, and on
// the frame after such a run; a masked-out one holds the last masked-in one (0 before it), which
// is the row before's value, already made.
void OutputRows::widen(const Input& input, float* values, int first, int end,
                       std::uint64_t& before) {
  const Clip& clip = *input.clip;
  const std::size_t columns = affectedFaps().size();
  const bool gathered = !input.written.empty();
  const std::uint64_t every = lowBits(columns);
  const std::vector<FapRun>& runs = affectedRuns();
  for (int f = first; f < end; ++f) {
    float* row = values + static_cast<std::size_t>(f) * columns;
    const float* in = gathered ? &input.written[static_cast<std::size_t>(f) * columns]
                               : &clip.values[Clip::index(f, 1)];
    const std::uint64_t differ = differingColumns(row, in, gathered, runs);
    std::uint64_t held = ~(maskedColumns(clip, f, runs) | differ | before) & every;
    for (; held != 0; held &= held - 1) {
      const int k = std::countr_zero(held);
      row[k] = f == 0 ? 0.0f : *(row - columns + k);
    }
    before = differ;
  }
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
