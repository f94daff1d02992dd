// The validation check itself: the layer is loaded, and a known invalid usage is counted, so a
// clean VkTest run means something.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "host/copy_kernel.h"
#include "host/vk/command.h"
#include "host/vk/instance.h"
#include "host/vk/vk_check.h"
#include "tests/vulkan/vk_test_env.h"

namespace facemote::vk::test {
namespace {

TEST(VulkanValidationTest, KhronosValidationLayerIsInstalled) {
  loadVulkan();
  std::uint32_t count = 0;
  ASSERT_EQ(vkEnumerateInstanceLayerProperties(&count, nullptr), VK_SUCCESS);
  std::vector<VkLayerProperties> layers(count);
  ASSERT_EQ(vkEnumerateInstanceLayerProperties(&count, layers.data()), VK_SUCCESS);
  const bool found = std::any_of(layers.begin(), layers.end(), [](const VkLayerProperties& l) {
    return std::strcmp(l.layerName, "VK_LAYER_KHRONOS_validation") == 0;
  });
  EXPECT_TRUE(found) << "VK_LAYER_KHRONOS_validation is missing: install vulkan-validationlayers; "
                        "without it no Vulkan test checks anything";
}

// A sub-context of its own: its messages are expected and must not fail a fixture.
TEST(VulkanValidationTest, AnInvalidDispatchIsCounted) {
  auto context = makeValidatedContext();
  ASSERT_NE(context, nullptr);
  std::shared_ptr<ValidationLog> log = context->validationLog();
  EXPECT_EQ(log->count(), 0u);
  {
    const CopyKernel kernel(*context, 64);
    Buffer buffer(*context, 64);
    const DescriptorSet set = kernel.bind(buffer, buffer);
    CommandBuffer commands(*context);
    commands.begin();
    // Recorded but never submitted: only the layer sees it. groupCountX above the limit is
    // VUID-vkCmdDispatch-groupCountX-00386.
    const Grid tooWide{context->info().maxWorkGroupCount[0] + 1, 1, 1};
    commands.dispatch(kernel.pipeline(), set, tooWide, shaders::CopyPush{1, 0, 0, 0});
    commands.end();
  }
  context.reset();
  ASSERT_GT(log->count(), 0u) << "the validation layer did not report an invalid dispatch";
  const std::vector<std::string> messages = log->messages();
  const bool named = std::any_of(messages.begin(), messages.end(), [](const std::string& m) {
    return m.find("groupCountX") != std::string::npos;
  });
  EXPECT_TRUE(named) << joinMessages(messages);
}

}  // namespace
}  // namespace facemote::vk::test
