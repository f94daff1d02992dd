// `facemote devices [--validate]`: every Vulkan physical device, its limits, and whether facemote
// can use it (and why not). Exit 1 when there is no loader, no device or no usable device, or
// with --validate when the validation layer reported anything.
#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

#include "cli/commands.h"
#include "core_cpu/text_format.h"
#include "host/vk/device_info.h"
#include "host/vk/instance.h"
#include "host/vk/vk_check.h"

namespace facemote::cli {
namespace {

std::string bytes(VkDeviceSize n) {
  char text[64];
  const double mib = static_cast<double>(n) / (1024.0 * 1024.0);
  if (mib >= 1024.0) {
    std::snprintf(text, sizeof text, "%llu (%.1f GiB)", static_cast<unsigned long long>(n),
                  mib / 1024.0);
  } else {
    std::snprintf(text, sizeof text, "%llu (%.1f MiB)", static_cast<unsigned long long>(n), mib);
  }
  return text;
}

void printDevice(const vk::DeviceInfo& d, bool selected) {
  std::printf("[%u] %s\n", d.index, d.name.c_str());
  std::printf("  type                     %s\n", std::string(vk::typeName(d.type)).c_str());
  std::printf("  API version              %s\n", vk::versionString(d.apiVersion).c_str());
  std::printf("  driver                   %s %s\n", d.driverName.c_str(), d.driverInfo.c_str());
  std::printf("  subgroup size            %u\n", d.subgroupSize);
  std::printf("  maxStorageBufferRange    %s\n", bytes(d.maxStorageBufferRange).c_str());
  std::printf("  maxMemoryAllocationSize  %s\n", bytes(d.maxMemoryAllocationSize).c_str());
  std::printf("  max workgroup size       %u x %u x %u, %u invocations\n", d.maxWorkGroupSize[0],
              d.maxWorkGroupSize[1], d.maxWorkGroupSize[2], d.maxWorkGroupInvocations);
  std::printf("  max workgroup count      %u x %u x %u\n", d.maxWorkGroupCount[0],
              d.maxWorkGroupCount[1], d.maxWorkGroupCount[2]);
  for (std::size_t h = 0; h < d.heaps.size(); ++h) {
    std::printf("  heap %zu                   %s%s\n", h, bytes(d.heaps[h].size).c_str(),
                d.heaps[h].deviceLocal ? " device-local" : "");
  }
  std::printf("  unified memory           %s\n", d.unifiedMemory ? "yes" : "no");
  std::printf("  timestamps               %u valid bits, %.3f ns/tick\n", d.timestampValidBits,
              d.timestampPeriod);
  if (d.usable()) {
    std::printf("  usable                   yes%s\n", selected ? " (selected by default)" : "");
  } else {
    std::printf("  usable                   no: %s\n", d.rejection.c_str());
  }
}

void runDevices(bool validate) {
  vk::Instance instance(validate);
  const std::vector<vk::DeviceInfo> devices = vk::surveyDevices(instance, {});
  const vk::DeviceInfo* selected = nullptr;
  std::exception_ptr failure;  // no usable device: reported after the list
  try {
    selected = &vk::selectDevice(devices, std::nullopt);
  } catch (const vk::DeviceError&) {
    failure = std::current_exception();
  }
  for (const vk::DeviceInfo& d : devices) {
    printDevice(d, &d == selected);
  }
  if (validate) {
    const std::vector<std::string> messages = instance.validationLog()->messages();
    std::printf("validation: %s\n", countText(messages.size(), "message").c_str());
    for (const std::string& m : messages) {
      std::printf("  %s\n", m.c_str());
    }
  }
  if (failure) {
    std::rethrow_exception(failure);
  }
  if (validate && instance.validationLog()->count() > 0) {
    throw std::runtime_error("the validation layer reported messages; see above");
  }
}

}  // namespace

void addDevicesCommand(CLI::App& app) {
  auto validate = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "devices", "List the Vulkan devices, their limits, and whether facemote can use each");
  cmd->add_flag("--validate", *validate,
                "Enable VK_LAYER_KHRONOS_validation and report its messages");
  cmd->callback([validate] { runDevices(*validate); });
}

}  // namespace facemote::cli
