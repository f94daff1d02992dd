#pragma once
// Group counts for compute dispatches, computed in one place for every kernel.
#include <array>
#include <cstdint>

namespace facemote::vk {

// A dispatch's workgroup counts. Shaders linearise it as y * gl_NumWorkGroups.x + x.
struct Grid {
  std::uint32_t x = 1;
  std::uint32_t y = 1;
  std::uint32_t z = 1;
  // The number of workgroups the grid launches (x * y * z); may exceed what was asked for.
  std::uint64_t groups() const { return std::uint64_t{x} * y * z; }
};

// ceil(n / local): the workgroups needed for n items at `local` items per group. Throws
// std::invalid_argument for local == 0 and std::overflow_error above 2^32 - 1 groups.
std::uint32_t groupCount(std::uint64_t n, std::uint32_t local);

// A grid of at least `groups` workgroups within maxComputeWorkGroupCount: x first, then y.
// Throws std::overflow_error when even a full x * y grid is too small.
Grid gridFor(std::uint32_t groups, const std::array<std::uint32_t, 3>& maxCount);

}  // namespace facemote::vk
