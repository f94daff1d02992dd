#include "core_cpu/sobol.h"

#include <array>

namespace facemote {
namespace {

// Rows d = 2, 3, 4 of Joe and Kuo's new-joe-kuo-6.21201 (SIAM J. Sci. Comput. 30, 2008): the
// degree s of the primitive polynomial, its inner coefficients a (a_1 the most significant of
// s - 1 bits) and the initial odd m_1..m_s. Dimension 1 is van der Corput's, all m_k = 1.
struct PrimitiveRow {
  int degree;
  std::uint32_t coefficients;
  std::array<std::uint32_t, 3> initial;
};
constexpr std::array<PrimitiveRow, kSobolDimensions - 1> kJoeKuoRows{{
    {1, 0, {1, 0, 0}},
    {2, 1, {1, 3, 0}},
    {3, 1, {1, 3, 1}},
}};

using DirectionNumbers = std::array<std::uint32_t, 32>;

// v[k] = m_(k+1) * 2^(31-k), with Bratley and Fox's recurrence for k >= s:
// v[k] = v[k-s] ^ (v[k-s] >> s) ^ (a_i * v[k-i] for i = 1..s-1).
constexpr DirectionNumbers directionNumbers(int dim) {
  DirectionNumbers v{};
  if (dim == 0) {
    for (int k = 0; k < 32; ++k) v[k] = std::uint32_t{1} << (31 - k);
    return v;
  }
  const PrimitiveRow& row = kJoeKuoRows[dim - 1];
  const int s = row.degree;
  for (int k = 0; k < s; ++k) v[k] = row.initial[k] << (31 - k);
  for (int k = s; k < 32; ++k) {
    v[k] = v[k - s] ^ (v[k - s] >> s);
    for (int i = 1; i < s; ++i) {
      if ((row.coefficients >> (s - 1 - i)) & 1) v[k] ^= v[k - i];
    }
  }
  return v;
}

constexpr std::array<DirectionNumbers, kSobolDimensions> kDirections{
    directionNumbers(0), directionNumbers(1), directionNumbers(2), directionNumbers(3)};

}  // namespace

std::uint32_t sobolCoordinate(std::uint32_t index, int dim) {
  const DirectionNumbers& v = kDirections.at(static_cast<std::size_t>(dim));
  std::uint32_t gray = index ^ (index >> 1);
  std::uint32_t x = 0;
  for (int k = 0; gray != 0; ++k, gray >>= 1) {
    if (gray & 1) x ^= v[k];
  }
  return x;
}

std::uint32_t owenScramble(std::uint32_t fraction, const CounterStream& stream) {
  std::uint32_t flips = 0;
  for (int j = 0; j < 32; ++j) {
    // The node of the binary tree of prefixes: 2^j plus the j digits above bit j.
    const std::uint64_t node = (std::uint64_t{1} << j) | (std::uint64_t{fraction} >> (32 - j));
    flips |= static_cast<std::uint32_t>(stream.at(node) >> 63) << (31 - j);
  }
  return fraction ^ flips;
}

}  // namespace facemote
