// Buffers: mapping, upload/download round trips, flush/invalidate ranges, limits, moves.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "host/vk/buffer.h"
#include "host/vk/transfer.h"
#include "host/vk/vk_check.h"
#include "tests/vulkan/vk_test_env.h"

namespace facemote::vk::test {
namespace {

using VulkanBufferTest = VkTest;

std::vector<std::uint32_t> iota(std::size_t n, std::uint32_t first) {
  std::vector<std::uint32_t> v(n);
  std::iota(v.begin(), v.end(), first);
  return v;
}

TEST_F(VulkanBufferTest, UploadDownloadRoundTripForEveryMemoryKind) {
  for (MemoryRequest memory : {kDeviceMemory, kUploadMemory, kReadbackMemory}) {
    Buffer buffer(context(), 4096 * sizeof(std::uint32_t), kStorageUsage, memory);
    const std::vector<std::uint32_t> data = iota(4096, 7);
    upload(context(), buffer, std::span<const std::uint32_t>(data));
    std::vector<std::uint32_t> back(4096, 0);
    download(context(), buffer, std::span<std::uint32_t>(back));
    EXPECT_EQ(back, data) << "memory flags 0x" << std::hex << buffer.memoryFlags();
  }
}

TEST_F(VulkanBufferTest, PartialRangesAtUnalignedOffsets) {
  Buffer buffer(context(), 1000, kStorageUsage, kUploadMemory);
  ASSERT_TRUE(buffer.mapped());
  std::fill(buffer.bytes().begin(), buffer.bytes().end(), std::byte{0});
  buffer.flush();
  const std::vector<std::uint32_t> data = iota(10, 100);
  upload(context(), buffer, std::span<const std::uint32_t>(data), 333);  // Not atom-aligned.
  std::vector<std::uint32_t> back(10);
  download(context(), buffer, std::span<std::uint32_t>(back), 333);
  EXPECT_EQ(back, data);
  EXPECT_EQ(buffer.bytes()[332], std::byte{0});
  EXPECT_EQ(buffer.bytes()[333 + 40], std::byte{0});
}

TEST_F(VulkanBufferTest, UnifiedDevicesMapDeviceLocalStorage) {
  Buffer buffer(context(), 256);
  EXPECT_TRUE(buffer.memoryFlags() & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  if (context().info().unifiedMemory) {
    EXPECT_TRUE(buffer.mapped()) << "unified memory needs no staging";
    EXPECT_EQ(buffer.as<std::uint32_t>().size(), 64u);
  }
}

TEST_F(VulkanBufferTest, RangesAndSizesAreChecked) {
  Buffer buffer(context(), 64, kStorageUsage, kUploadMemory);
  std::vector<std::byte> big(65);
  EXPECT_THROW(buffer.write(big), std::out_of_range);
  EXPECT_THROW(buffer.write(std::span<const std::byte>(big).first(8), 60), std::out_of_range);
  EXPECT_THROW(Buffer(context(), 0), std::invalid_argument);
  const VkDeviceSize tooBig = context().info().maxMemoryAllocationSize + 1;
  EXPECT_THROW(Buffer(context(), tooBig), DeviceError) << "a limit, not a failed call";
}

TEST_F(VulkanBufferTest, MoveTransfersOwnership) {
  Buffer a(context(), 128, kStorageUsage, kUploadMemory);
  const VkBuffer handle = a.handle();
  Buffer b(std::move(a));
  EXPECT_EQ(b.handle(), handle);
  EXPECT_EQ(a.handle(), VK_NULL_HANDLE);  // NOLINT(bugprone-use-after-move): the moved-from state.
  Buffer c(context(), 64, kStorageUsage, kUploadMemory);
  c = std::move(b);
  EXPECT_EQ(c.handle(), handle);
  EXPECT_EQ(c.size(), 128u);
}

}  // namespace
}  // namespace facemote::vk::test
