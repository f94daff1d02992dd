#pragma once
// The layout of a NumPy dataset (docs/datasets.md, "NumPy datasets"): which FAPs vary between a
// clip and its outputs (the affected ones; the rest, the masks and FAP 1/2's fields are the
// input's, stored once per clip), and where each job's and clip's rows start.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core_cpu/clip.h"
#include "core_cpu/fap_table.h"

namespace facemote {

// A job's output columns are affectedFaps() (core_cpu/fap_table.h): modifyClip keeps every other
// FAP, the masks and FAP 1/2's fields as they were.

// offsets[i] = frames[0] + ... + frames[i - 1], one more entry than `frames`: item i's rows are
// [offsets[i], offsets[i + 1]).
std::vector<std::uint64_t> rowOffsets(std::span<const int> frames);

// The values of `out`'s affected FAPs, frame-major (frames x affectedFaps().size()), each as its
// FAP file holds it (fapFileValue): the row block of one job in outputs.npy.
std::vector<float> affectedValues(const Clip& out);

// `out`'s affected values as computed, frame-major (frames x affectedFaps().size()), into `into`
// (resized): what OutputRows gathers as it makes a job's rows.
void gatherAffected(const Clip& out, std::vector<float>& into);

// How a job's gathered values become its rows of outputs.npy, the values its FAP file holds.
// With `widened` (--masks widen, the default) the backend ran the job on
// maskEveryAffectedFrame(input) and the rows are affectedValues(widenMasks(input, computed)),
// made here from the computed values and the input alone, without the widened clip; otherwise
// (--masks keep) they are affectedValues(computed). Reads each input's values and masks in
// place, so `clips` must outlive it; copies an input's written affected values (51 floats a
// frame, on up to `threads` threads) only where one is not its own written value.
class OutputRows {
 public:
  // kFastest: one AVX-512 pass where the CPU has it and the input's values are written values
  // (core_cpu/output_rows_avx512.h), else the portable passes; kPortable: those always (tests
  // compare the two).
  enum class Path { kFastest, kPortable };
  OutputRows(std::span<const Clip> clips, bool widened, unsigned threads = 1,
             Path path = Path::kFastest);
  // Makes `rows` (resized) the rows of `out`, an output of clip `clip`: its affected values
  // gathered, rounded and widened, in one AVX-512 pass or in the portable passes over a block of
  // rows at a time while it is in cache.
  // Throws std::invalid_argument for a value that is not finite, as fapFileValue does.
  void make(std::uint32_t clip, const Clip& out, std::vector<float>& rows) const;

 private:
  struct Input {
    const Clip* clip = nullptr;
    // frames x 51: writtenValue of the input's affected values, where one of them differs from
    // it (a clip read from a FAP file has none: its values are compared in place).
    std::vector<float> written;
  };
  static Input inputOf(const Clip& clip);
  // The rows in three passes a block at a time (gather, write, widen); false if a value is not
  // finite.
  static bool portableRows(const Input* input, const Clip& out, float* rows);
  // Widens rows [first, end) of `values` (written values already) against `input`; `before`:
  // the columns that differed on the row before `first`, then on row end - 1.
  static void widen(const Input& input, float* values, int first, int end, std::uint64_t& before);
  std::vector<Input> inputs_;  // one per clip when widened, else none
  bool avx512_;
};

// A clip's mask, frame-major (frames x 68 bools; a std::vector<bool> has no span): its block in
// masks.npy.
std::unique_ptr<bool[]> maskValues(const Clip& clip);

}  // namespace facemote
