#pragma once
// OutputRows::make's rows in one AVX-512 pass over a job's frames, where the CPU has AVX-512F
// (core_cpu/dataset_layout.h): each frame's first 64 FAPs in four registers of 16, written
// (writtenValue), compared with the input's frame, held and packed into the row's 51 columns,
// with no pass over the row block between. The same bits as the portable passes
// (tests/core/dataset_layout_test.cpp); on W2-shaped jobs 1.73x as fast under --masks widen,
// 1.27x under keep (docs/performance.md, "The NumPy rows").
#include "core_cpu/clip.h"

namespace facemote {

// Whether this build and CPU run makeRowsAvx512: x86-64 with AVX-512F.
bool haveAvx512Rows();

// The rows of `out` at `rows` (out.frames x 51): its affected values, each its written value;
// with `input`, widened against it as --masks widen does. `input`'s values must be their own
// written values (a clip read from a FAP file), compared in place. False when an affected value
// of `out` is not finite (the rows are then incomplete). Only where haveAvx512Rows().
bool makeRowsAvx512(const Clip* input, const Clip& out, float* rows);

}  // namespace facemote
