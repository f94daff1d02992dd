#include "host/vk/instance.h"

#include <algorithm>
#include <cstring>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "host/vk/vk_check.h"
#include "host/vk/vk_struct.h"

namespace facemote::vk {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool hasLayer(const char* name) {
  std::uint32_t count = 0;
  VK_CHECK(vkEnumerateInstanceLayerProperties(&count, nullptr));
  std::vector<VkLayerProperties> layers(count);
  VK_CHECK(vkEnumerateInstanceLayerProperties(&count, layers.data()));
  return std::any_of(layers.begin(), layers.end(), [&](const VkLayerProperties& l) {
    return std::strcmp(l.layerName, name) == 0;
  });
}

bool hasExtension(const char* layer, const char* name) {
  std::uint32_t count = 0;
  VK_CHECK(vkEnumerateInstanceExtensionProperties(layer, &count, nullptr));
  std::vector<VkExtensionProperties> extensions(count);
  VK_CHECK(vkEnumerateInstanceExtensionProperties(layer, &count, extensions.data()));
  return std::any_of(extensions.begin(), extensions.end(), [&](const VkExtensionProperties& e) {
    return std::strcmp(e.extensionName, name) == 0;
  });
}

// Throws unless VK_LAYER_KHRONOS_validation and VK_EXT_debug_utils are available.
void requireValidationLayer() {
  if (!hasLayer(kValidationLayer)) {
    throw DeviceError(std::string(kValidationLayer) +
                      " was not found by the loader: install vulkan-validationlayers or "
                      "point VK_ADD_LAYER_PATH at its manifest");
  }
  if (!hasExtension(kValidationLayer, VK_EXT_DEBUG_UTILS_EXTENSION_NAME) &&
      !hasExtension(nullptr, VK_EXT_DEBUG_UTILS_EXTENSION_NAME)) {
    throw DeviceError("validation needs VK_EXT_debug_utils, which the loader does not offer");
  }
}

std::uint32_t chooseApiVersion() {
  std::uint32_t loader = VK_API_VERSION_1_0;
  if (vkEnumerateInstanceVersion != nullptr) {
    VK_CHECK(vkEnumerateInstanceVersion(&loader));
  }
  if (loader < VK_API_VERSION_1_2) {
    throw DeviceError("the Vulkan loader supports API " + versionString(loader) +
                      "; facemote needs 1.2 or newer");
  }
  return std::min(loader, VK_API_VERSION_1_3);
}

// vkDestroyInstance as Owned calls it: instances have no parent.
VKAPI_ATTR void VKAPI_CALL destroyInstance(std::nullptr_t, VkInstance instance,
                                           const VkAllocationCallbacks* allocator) {
  vkDestroyInstance(instance, allocator);
}

}  // namespace

void loadVulkan() {
  static std::once_flag once;
  static VkResult result = VK_SUCCESS;
  std::call_once(once, [] { result = volkInitialize(); });
  if (result != VK_SUCCESS) {
    throw VulkanError(result,
                      "no Vulkan loader found (libvulkan.so.1): install a Vulkan driver, "
                      "e.g. mesa-vulkan-drivers for lavapipe");
  }
}

Instance::Instance(bool validation) : instance_(nullptr, destroyInstance) {
  loadVulkan();
  apiVersion_ = chooseApiVersion();
  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  if (validation) {
    requireValidationLayer();
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    log_ = std::make_shared<ValidationLog>();
  }
  auto app = vkStruct<VkApplicationInfo>(VK_STRUCTURE_TYPE_APPLICATION_INFO);
  app.pApplicationName = "facemote";
  app.apiVersion = apiVersion_;
  auto info = vkStruct<VkInstanceCreateInfo>(VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO);
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  // Chained so that messages from vkCreateInstance / vkDestroyInstance are recorded too.
  VkDebugUtilsMessengerCreateInfoEXT messengerInfo = ValidationLog::messengerInfo(log_.get());
  if (log_) {
    info.pNext = &messengerInfo;
  }
  const VkResult created = vkCreateInstance(&info, nullptr, instance_.out());
  if (created == VK_ERROR_INCOMPATIBLE_DRIVER) {
    throw VulkanError(created, "vkCreateInstance: no Vulkan driver (ICD) supports API " +
                                   versionString(apiVersion_) +
                                   " (lavapipe is in mesa-vulkan-drivers; check VK_ICD_FILENAMES)");
  }
  VK_CHECK(created);
  // volkLoadInstance (not volkLoadDevice): core calls go through the loader's trampolines, which
  // stay correct when several instances and devices exist, with and without layers. Extension
  // pointers are per instance, so the debug-utils ones are kept here, not in volk's globals.
  volkLoadInstance(instance_.get());
  if (log_) createMessenger(messengerInfo);
}

void Instance::createMessenger(const VkDebugUtilsMessengerCreateInfoEXT& info) {
  auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
      vkGetInstanceProcAddr(instance_.get(), "vkCreateDebugUtilsMessengerEXT"));
  auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
      vkGetInstanceProcAddr(instance_.get(), "vkDestroyDebugUtilsMessengerEXT"));
  // A throw here destroys the instance (a member) too.
  if (create == nullptr || destroy == nullptr) {
    throw DeviceError("the instance lacks the VK_EXT_debug_utils messenger functions");
  }
  messenger_ = Owned<VkDebugUtilsMessengerEXT, VkInstance>(instance_.get(), destroy);
  VK_CHECK(create(instance_.get(), &info, nullptr, messenger_.out()));
}

std::string versionString(std::uint32_t version) {
  return std::to_string(VK_API_VERSION_MAJOR(version)) + "." +
         std::to_string(VK_API_VERSION_MINOR(version)) + "." +
         std::to_string(VK_API_VERSION_PATCH(version));
}

}  // namespace facemote::vk
