// Buffer views and texel-buffer descriptors: their checks, and that a bound view is usable.
#include <gtest/gtest.h>

#include <stdexcept>

#include "host/vk/buffer.h"
#include "host/vk/buffer_view.h"
#include "host/vk/descriptor.h"
#include "tests/vulkan/vk_test_env.h"

namespace facemote::vk::test {
namespace {

using VulkanBufferViewTest = VkTest;

constexpr VkBufferUsageFlags kTexelUsage = kStorageUsage | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
constexpr VkFormat kRgba32f = VK_FORMAT_R32G32B32A32_SFLOAT;

TEST_F(VulkanBufferViewTest, WholeTexelsWithinTheLimitsAreViewed) {
  const Buffer buffer(context(), 1024, kTexelUsage);
  EXPECT_NO_THROW(BufferView(context(), buffer, kRgba32f, 16));
  EXPECT_NO_THROW(BufferView(context(), buffer, kRgba32f, 16, 0, 512));
  EXPECT_THROW(BufferView(context(), buffer, kRgba32f, 16, 0, 1000), std::invalid_argument);
  EXPECT_THROW(BufferView(context(), buffer, kRgba32f, 16, 1024), std::invalid_argument);
  EXPECT_THROW(BufferView(context(), buffer, kRgba32f, 16, 0, 2048), std::invalid_argument);
}

TEST_F(VulkanBufferViewTest, TexelBindingsFollowTheStorageBindings) {
  const DescriptorLayout layout(context(), 2, 1);
  EXPECT_EQ(layout.storageBuffers(), 2u);
  EXPECT_EQ(layout.texelBuffers(), 1u);
  const Buffer buffer(context(), 256, kTexelUsage);
  const BufferView view(context(), buffer, kRgba32f, 16);
  DescriptorSet set(context(), layout);
  EXPECT_NO_THROW(set.bind(1, buffer));
  EXPECT_NO_THROW(set.bindTexels(2, view));
  EXPECT_THROW(set.bindTexels(1, view), std::invalid_argument);  // a storage binding
  EXPECT_THROW(set.bindTexels(3, view), std::invalid_argument);  // past the layout
  EXPECT_THROW(set.bind(2, buffer), std::invalid_argument);      // a texel binding
}

TEST_F(VulkanBufferViewTest, MoveTransfersOwnership) {
  const Buffer buffer(context(), 256, kTexelUsage);
  BufferView a(context(), buffer, kRgba32f, 16);
  const VkBufferView handle = a.handle();
  BufferView b(std::move(a));
  EXPECT_EQ(b.handle(), handle);
  EXPECT_EQ(a.handle(), VK_NULL_HANDLE);  // NOLINT(bugprone-use-after-move): the moved-from state
  a = std::move(b);
  EXPECT_EQ(a.handle(), handle);
}

}  // namespace
}  // namespace facemote::vk::test
