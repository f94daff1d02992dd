// Context creation and device selection: the automatic choice, `--device N`, rejection reasons.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "host/vk/context.h"
#include "host/vk/device_info.h"
#include "host/vk/instance.h"
#include "host/vk/vk_check.h"
#include "tests/vulkan/vk_test_env.h"

namespace facemote::vk::test {
namespace {

using VulkanContextTest = VkTest;

TEST_F(VulkanContextTest, AutoSelectsAUsableDeviceWithComputeQueue) {
  const DeviceInfo& info = context().info();
  EXPECT_TRUE(info.usable());
  ASSERT_TRUE(info.computeFamily.has_value());
  EXPECT_GE(info.apiVersion, VK_API_VERSION_1_2);
  EXPECT_NE(context().device(), VK_NULL_HANDLE);
  EXPECT_NE(context().queue(), VK_NULL_HANDLE);
  std::printf("selected [%u] %s (%s)\n", info.index, info.name.c_str(),
              std::string(typeName(info.type)).c_str());
}

TEST_F(VulkanContextTest, AutoSelectionIsTheBestRankedUsableDevice) {
  Instance instance(false);
  const std::vector<DeviceInfo> devices = surveyDevices(instance, {});
  ASSERT_FALSE(devices.empty());
  const DeviceInfo& chosen = selectDevice(devices, std::nullopt);
  EXPECT_EQ(chosen.name, context().info().name);
  // On this CI machine lavapipe is the only device, so it must be the one picked.
  if (devices.size() == 1 && devices[0].driverName == "llvmpipe") {
    EXPECT_EQ(context().info().type, VK_PHYSICAL_DEVICE_TYPE_CPU);
  }
}

TEST_F(VulkanContextTest, LimitsThatKernelsRelyOnAreReported) {
  const DeviceInfo& info = context().info();
  EXPECT_GT(info.subgroupSize, 0u);
  EXPECT_GE(info.maxStorageBufferRange, 1u << 27);    // Vulkan guarantees 2^27.
  EXPECT_GE(info.maxMemoryAllocationSize, 1u << 30);  // Vulkan 1.1 guarantees 2^30.
  EXPECT_GE(info.maxWorkGroupInvocations, 128u);
  EXPECT_GE(info.maxWorkGroupCount[0], 65535u);
  EXPECT_GE(info.maxPushConstantsSize, 128u);
  EXPECT_GT(info.timestampPeriod, 0.0);
  ASSERT_FALSE(info.heaps.empty());
  if (info.driverName == "llvmpipe") {
    EXPECT_TRUE(info.unifiedMemory) << "lavapipe's memory is host memory";
    EXPECT_EQ(info.subgroupSize, 8u) << "AVX2 llvmpipe runs 8 lanes";
  }
}

TEST(VulkanDeviceSelectionTest, OutOfRangeIndexNamesTheIndexAndTheCount) {
  Instance instance(true);
  const std::vector<DeviceInfo> devices = surveyDevices(instance, {});
  const std::uint32_t bad = static_cast<std::uint32_t>(devices.size()) + 5;
  try {
    Context context(ContextOptions{true, bad, {}});
    FAIL() << "--device " << bad << " was accepted";
  } catch (const DeviceIndexError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("--device " + std::to_string(bad)), std::string::npos) << text;
    EXPECT_NE(text.find("there are " + std::to_string(devices.size())), std::string::npos) << text;
  }
  expectNoValidationMessages(*instance.validationLog(), "while surveying devices");
}

TEST(VulkanDeviceSelectionTest, ExplicitIndexSelectsThatDevice) {
  auto context = makeValidatedContext(ContextOptions{true, 0u, {}});
  ASSERT_NE(context, nullptr);
  EXPECT_EQ(context->info().index, 0u);
}

TEST(VulkanDeviceSelectionTest, NoUsableDeviceListsEveryRejectionReason) {
  DeviceRequirements impossible;
  impossible.minApiVersion = VK_MAKE_API_VERSION(0, 9, 0, 0);
  try {
    Context context(ContextOptions{true, std::nullopt, impossible});
    FAIL() << "a device was accepted for Vulkan 9.0";
  } catch (const DeviceError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("no usable Vulkan device"), std::string::npos) << text;
    EXPECT_NE(text.find("[0] "), std::string::npos) << text;
    EXPECT_NE(text.find("< 9.0.0"), std::string::npos) << text;
  }
}

TEST(VulkanDeviceSelectionTest, UnknownFeatureNameIsAnError) {
  DeviceRequirements requirements;
  requirements.features = {"warpDrive"};
  EXPECT_THROW(Context(ContextOptions{false, std::nullopt, requirements}), std::invalid_argument);
}

TEST(VulkanDeviceSelectionTest, RequiredFeatureIsEnabledOnTheDevice) {
  DeviceRequirements requirements;
  requirements.features = {"shaderInt64"};
  Instance instance(false);
  const std::vector<DeviceInfo> devices = surveyDevices(instance, requirements);
  for (const DeviceInfo& d : devices) {
    if (!d.usable()) {
      EXPECT_NE(d.rejection.find("shaderInt64"), std::string::npos) << d.rejection;
    }
  }
  auto context = makeValidatedContext(ContextOptions{true, std::nullopt, requirements});
  EXPECT_NE(context, nullptr);
}

DeviceInfo fakeDevice(std::uint32_t index, VkPhysicalDeviceType type, std::string rejection) {
  DeviceInfo d;
  d.index = index;
  d.name = "fake" + std::to_string(index);
  d.type = type;
  d.rejection = std::move(rejection);
  return d;
}

TEST(VulkanDeviceSelectionTest, PrefersDiscreteThenIntegratedThenVirtualThenCpu) {
  std::vector<DeviceInfo> devices = {
      fakeDevice(0, VK_PHYSICAL_DEVICE_TYPE_CPU, ""),
      fakeDevice(1, VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU, ""),
      fakeDevice(2, VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU, ""),
      fakeDevice(3, VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, "no compute queue family"),
      fakeDevice(4, VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, ""),
  };
  EXPECT_EQ(selectDevice(devices, std::nullopt).index, 4u);
  devices.pop_back();
  EXPECT_EQ(selectDevice(devices, std::nullopt).index, 2u) << "rejected discrete is skipped";
  devices.erase(devices.begin() + 2);
  EXPECT_EQ(selectDevice(devices, std::nullopt).index, 1u);
  EXPECT_EQ(selectDevice(devices, 0u).index, 0u) << "an explicit index wins";
  EXPECT_THROW(selectDevice(devices, 2u), DeviceError) << "index 2 is the rejected discrete";
  EXPECT_THROW(selectDevice({}, std::nullopt), DeviceError);
  EXPECT_THROW(selectDevice(devices, 9u), DeviceIndexError);
}

}  // namespace
}  // namespace facemote::vk::test
