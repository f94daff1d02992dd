// groupCount / gridFor: the one place dispatch sizes are computed.
#include <gtest/gtest.h>

#include <stdexcept>

#include "host/vk/group_count.h"

namespace facemote::vk {
namespace {

TEST(VulkanGroupCountTest, RoundsUp) {
  EXPECT_EQ(groupCount(0, 64), 0u);
  EXPECT_EQ(groupCount(1, 64), 1u);
  EXPECT_EQ(groupCount(63, 64), 1u);
  EXPECT_EQ(groupCount(64, 64), 1u);
  EXPECT_EQ(groupCount(65, 64), 2u);
  EXPECT_EQ(groupCount(1009, 64), 16u);
}

TEST(VulkanGroupCountTest, RejectsZeroWorkgroupAndOverflow) {
  EXPECT_THROW(groupCount(10, 0), std::invalid_argument);
  EXPECT_THROW(groupCount(std::uint64_t{1} << 40, 1), std::overflow_error);
}

TEST(VulkanGroupCountTest, GridSpillsIntoYBeyondTheXLimit) {
  const std::array<std::uint32_t, 3> limits{65535, 65535, 65535};
  Grid small = gridFor(100, limits);
  EXPECT_EQ(small.x, 100u);
  EXPECT_EQ(small.y, 1u);
  Grid big = gridFor(70000, limits);
  EXPECT_EQ(big.x, 65535u);
  EXPECT_EQ(big.y, 2u);
  EXPECT_GE(big.groups(), 70000u);
  EXPECT_EQ(gridFor(0, limits).groups(), 0u);
  EXPECT_THROW(gridFor(UINT32_MAX, {4, 4, 4}), std::overflow_error);
}

}  // namespace
}  // namespace facemote::vk
