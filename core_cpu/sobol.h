#pragma once
// Sobol' points in 4 dimensions with Joe and Kuo's direction numbers, and Owen's nested uniform
// scrambling with its random bits taken from a counter hash (docs/datasets.md).
#include <cstdint>

#include "core_cpu/counter_hash.h"

namespace facemote {

inline constexpr int kSobolDimensions = 4;

// Coordinate `dim` (0..3) of point `index` of the unscrambled sequence, in Gray-code order (as
// Joe and Kuo's and Antonov and Saleev's generators give it), as a 32-bit fraction: the value is
// the result / 2^32.
std::uint32_t sobolCoordinate(std::uint32_t index, int dim);

// Owen's scrambling of a 32-bit fraction: bit j (j = 0 the most significant) is flipped when the
// top bit of stream.at(2^j + the j bits above bit j) is set, so each flip depends only on the
// digits before it, which keeps every (t, m, s)-net a net.
std::uint32_t owenScramble(std::uint32_t fraction, const CounterStream& stream);

}  // namespace facemote
