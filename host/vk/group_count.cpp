#include "host/vk/group_count.h"

#include <stdexcept>
#include <string>

namespace facemote::vk {

std::uint32_t groupCount(std::uint64_t n, std::uint32_t local) {
  if (local == 0) {
    throw std::invalid_argument("groupCount: workgroup size is 0");
  }
  const std::uint64_t groups = n / local + (n % local != 0 ? 1 : 0);
  if (groups > UINT32_MAX) {
    throw std::overflow_error("groupCount: " + std::to_string(n) + " items at " +
                              std::to_string(local) + " per group need more than 2^32-1 groups");
  }
  return static_cast<std::uint32_t>(groups);
}

Grid gridFor(std::uint32_t groups, const std::array<std::uint32_t, 3>& maxCount) {
  Grid grid;
  if (groups == 0) {
    grid.x = 0;  // An empty dispatch is valid and does nothing.
    return grid;
  }
  grid.x = groups < maxCount[0] ? groups : maxCount[0];
  grid.y = groupCount(groups, grid.x);
  if (grid.y > maxCount[1]) {
    throw std::overflow_error("gridFor: " + std::to_string(groups) +
                              " workgroups exceed maxComputeWorkGroupCount " +
                              std::to_string(maxCount[0]) + " x " + std::to_string(maxCount[1]));
  }
  return grid;
}

}  // namespace facemote::vk
