// Timestamps: monotonic, non-negative, additive, and scaled by timestampPeriod.
#include <gtest/gtest.h>

#include <vector>

#include "host/copy_kernel.h"
#include "host/vk/buffer.h"
#include "host/vk/command.h"
#include "host/vk/timestamp.h"
#include "tests/vulkan/vk_test_env.h"

namespace facemote::vk::test {
namespace {

using VulkanTimestampTest = VkTest;

TEST_F(VulkanTimestampTest, MarksAroundDispatchesAreMonotonicAndAdditive) {
  ASSERT_GT(context().info().timestampValidBits, 0u) << "the compute queue has no timestamps";
  const CopyKernel kernel(context(), 64);
  const std::uint32_t count = 1u << 18;
  Buffer a(context(), count * shaders::kCopyElementBytes);
  Buffer b(context(), count * shaders::kCopyElementBytes);
  const DescriptorSet set = kernel.bind(a, b);
  TimestampPool timestamps(context(), 3);
  submitOnce(context(), [&](CommandBuffer& commands) {
    commands.resetTimestamps(timestamps, 0, 3);
    commands.writeTimestamp(timestamps, 0);
    kernel.record(commands, set, shaders::CopyPush{count, 0, 0, 0});
    commands.writeTimestamp(timestamps, 1);
    kernel.record(commands, set, shaders::CopyPush{count, 0, 0, 0});
    commands.writeTimestamp(timestamps, 2);
  });
  const std::vector<std::uint64_t> t = timestamps.ticks();
  ASSERT_EQ(t.size(), 3u);
  EXPECT_LE(t[0], t[1]);
  EXPECT_LE(t[1], t[2]);
  const double first = timestamps.elapsedNs(t[0], t[1]);
  const double second = timestamps.elapsedNs(t[1], t[2]);
  const double whole = timestamps.elapsedNs(0u, 2u);
  EXPECT_GE(first, 0.0);
  EXPECT_GE(second, 0.0);
  EXPECT_GT(whole, 0.0) << "copying 8 MiB twice took no time";
  EXPECT_NEAR(first + second, whole, 1e-6 * whole + 2 * context().info().timestampPeriod);
}

TEST_F(VulkanTimestampTest, ElapsedHandlesOneWrapOfTheValidBits) {
  TimestampPool timestamps(context(), 1);
  const double period = context().info().timestampPeriod;
  const std::uint32_t bits = context().info().timestampValidBits;
  const std::uint64_t mask = bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
  EXPECT_DOUBLE_EQ(timestamps.elapsedNs(mask - 9, std::uint64_t{10}), 20 * period);
  EXPECT_DOUBLE_EQ(timestamps.elapsedNs(std::uint64_t{5}, std::uint64_t{5}), 0.0);
}

}  // namespace
}  // namespace facemote::vk::test
