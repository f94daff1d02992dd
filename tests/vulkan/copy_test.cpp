// The streaming-copy kernel: exact copies over tail sizes, every workgroup / unroll variant,
// push-constant offsets, 2-D grids and dependent dispatches.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "host/copy_kernel.h"
#include "host/vk/buffer.h"
#include "host/vk/command.h"
#include "host/vk/transfer.h"
#include "tests/vulkan/vk_test_env.h"

namespace facemote::vk::test {
namespace {

using shaders::CopyPush;
using shaders::kCopyElementBytes;
using Words = std::vector<std::uint32_t>;

constexpr std::uint32_t kWordsPerItem = kCopyElementBytes / sizeof(std::uint32_t);

Words randomWords(std::size_t items, std::uint32_t seed) {
  std::mt19937 rng(seed);
  Words w(items * kWordsPerItem);
  for (std::uint32_t& x : w) {
    x = rng();
  }
  return w;
}

// Copies push.count items src -> dst (dst starts as 0xFFFFFFFF words) and returns dst.
Words runCopy(Context& context, const CopyKernel& kernel, const Words& src, std::size_t dstItems,
              const CopyPush& push) {
  Buffer in(context, src.size() * sizeof(std::uint32_t));
  Buffer out(context, dstItems * kCopyElementBytes);
  upload(context, in, std::span<const std::uint32_t>(src));
  const Words fill(dstItems * kWordsPerItem, 0xFFFFFFFFu);
  upload(context, out, std::span<const std::uint32_t>(fill));
  const DescriptorSet set = kernel.bind(in, out);
  submitOnce(context, [&](CommandBuffer& commands) {
    kernel.record(commands, set, push);
    commands.computeToHost();
  });
  Words result(fill.size());
  download(context, out, std::span<std::uint32_t>(result));
  return result;
}

// The first word index where a and b differ, or -1.
long firstMismatch(const Words& a, const Words& b) {
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (a[i] != b[i]) return static_cast<long>(i);
  }
  return a.size() == b.size() ? -1 : static_cast<long>(std::min(a.size(), b.size()));
}

struct Shape {
  std::uint32_t workgroup;
  std::uint32_t itemsPerInvocation;
};

class VulkanCopyTest : public VkTest, public ::testing::WithParamInterface<Shape> {};

TEST_P(VulkanCopyTest, CopiesExactlyCountItemsOverTailSizes) {
  const Shape shape = GetParam();
  const CopyKernel kernel(context(), shape.workgroup, shape.itemsPerInvocation);
  const std::uint32_t perGroup = shape.workgroup * shape.itemsPerInvocation;
  for (std::uint32_t count : {1u, perGroup - 1, perGroup, perGroup + 1, 1009u, 1u << 20}) {
    if (count == 0) continue;
    const Words src = randomWords(count, count);
    // One spare item after the end proves nothing is written past count.
    const Words dst = runCopy(context(), kernel, src, count + 1, CopyPush{count, 0, 0, 0});
    Words expected = src;
    expected.resize(src.size() + kWordsPerItem, 0xFFFFFFFFu);
    EXPECT_EQ(firstMismatch(dst, expected), -1)
        << "count " << count << ", workgroup " << shape.workgroup << " x "
        << shape.itemsPerInvocation;
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, VulkanCopyTest,
                         ::testing::Values(Shape{64, 1}, Shape{32, 1}, Shape{256, 1}, Shape{64, 4},
                                           Shape{128, 8}),
                         [](const ::testing::TestParamInfo<Shape>& info) {
                           return "Wg" + std::to_string(info.param.workgroup) + "x" +
                                  std::to_string(info.param.itemsPerInvocation);
                         });

using VulkanCopyDispatchTest = VkTest;

TEST_F(VulkanCopyDispatchTest, PushConstantOffsetsSelectTheRanges) {
  const CopyKernel kernel(context(), 64);
  const Words src = randomWords(300, 3);
  const Words dst = runCopy(context(), kernel, src, 200, CopyPush{100, 150, 40, 0});
  Words expected(200 * kWordsPerItem, 0xFFFFFFFFu);
  std::copy(src.begin() + 150 * kWordsPerItem, src.begin() + 250 * kWordsPerItem,
            expected.begin() + 40 * kWordsPerItem);
  EXPECT_EQ(firstMismatch(dst, expected), -1);
}

TEST_F(VulkanCopyDispatchTest, TwoDimensionalGridBeyondTheXLimit) {
  const std::uint32_t maxX = context().info().maxWorkGroupCount[0];
  const CopyKernel kernel(context(), 1);  // One item per group: count > maxX needs y > 1.
  const std::uint32_t count = maxX + 1000;
  ASSERT_GT(kernel.grid(count).y, 1u);
  const Words src = randomWords(count, 5);
  const Words dst = runCopy(context(), kernel, src, count, CopyPush{count, 0, 0, 0});
  EXPECT_EQ(firstMismatch(dst, src), -1);
}

TEST_F(VulkanCopyDispatchTest, DependentDispatchesSeeEachOthersWrites) {
  const CopyKernel kernel(context(), 64);
  const std::uint32_t count = 5000;
  const Words src = randomWords(count, 9);
  Buffer a(context(), count * kCopyElementBytes);
  Buffer b(context(), count * kCopyElementBytes);
  Buffer c(context(), count * kCopyElementBytes);
  upload(context(), a, std::span<const std::uint32_t>(src));
  const DescriptorSet ab = kernel.bind(a, b);
  const DescriptorSet bc = kernel.bind(b, c);
  submitOnce(context(), [&](CommandBuffer& commands) {
    kernel.record(commands, ab, CopyPush{count, 0, 0, 0});
    commands.computeToCompute();
    kernel.record(commands, bc, CopyPush{count, 0, 0, 0});
    commands.computeToHost();
  });
  Words result(src.size());
  download(context(), c, std::span<std::uint32_t>(result));
  EXPECT_EQ(firstMismatch(result, src), -1);
}

TEST_F(VulkanCopyDispatchTest, WrongPushConstantSizeAndBadWorkgroupAreRejected) {
  const CopyKernel kernel(context(), 64);
  Buffer a(context(), 64);
  const DescriptorSet set = kernel.bind(a, a);
  CommandBuffer commands(context());
  commands.begin();
  const std::uint32_t tooShort = 1;
  EXPECT_THROW(commands.dispatch(kernel.pipeline(), set, Grid{}, tooShort), std::invalid_argument);
  commands.end();
  EXPECT_THROW(CopyKernel(context(), 0), std::invalid_argument);
  EXPECT_THROW(CopyKernel(context(), context().info().maxWorkGroupInvocations + 1),
               std::invalid_argument);
}

TEST_F(VulkanCopyDispatchTest, DescriptorRangeBeyondMaxStorageBufferRangeIsRejected) {
  const VkDeviceSize range = context().info().maxStorageBufferRange;
  if (range + 16 > context().info().maxMemoryAllocationSize) {
    GTEST_SKIP() << "the device cannot allocate more than maxStorageBufferRange";
  }
  const CopyKernel kernel(context(), 64);
  Buffer big(context(), range + 16);
  EXPECT_THROW(kernel.bind(big, big), std::invalid_argument);
  EXPECT_NO_THROW(kernel.bind(big, big, 0, 0, range));  // A window within the limit is fine.
}

}  // namespace
}  // namespace facemote::vk::test
