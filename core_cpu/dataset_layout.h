#pragma once
// The layout of a NumPy dataset (docs/datasets.md, "NumPy datasets"): which FAPs vary between a
// clip and its outputs (the affected ones; the rest, the masks and FAP 1/2's fields are the
// input's, stored once per clip), and where each job's and clip's rows start.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core_cpu/clip.h"

namespace facemote {

// The FAPs the modifier changes (FapInfo::affected), ascending: the columns of a job's outputs.
// modifyClip keeps every other FAP, the masks and FAP 1/2's fields as they were.
const std::vector<int>& affectedFaps();

// offsets[i] = frames[0] + ... + frames[i - 1], one more entry than `frames`: item i's rows are
// [offsets[i], offsets[i + 1]).
std::vector<std::uint64_t> rowOffsets(std::span<const int> frames);

// The values of `out`'s affected FAPs, frame-major (frames x affectedFaps().size()), each as its
// FAP file holds it (fapFileValue): the row block of one job in outputs.npy.
std::vector<float> affectedValues(const Clip& out);

// A clip's mask, frame-major (frames x 68 bools; a std::vector<bool> has no span): its block in
// masks.npy.
std::unique_ptr<bool[]> maskValues(const Clip& clip);

}  // namespace facemote
