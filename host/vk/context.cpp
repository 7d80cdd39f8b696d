#include "vk/context.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>

#include "util/version.h"
#include "vk/check.h"

namespace icvk::vk {
namespace {

const char* k_validation_layer = "VK_LAYER_KHRONOS_validation";
constexpr size_t k_kept_messages = 32;

VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT type,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  static_cast<Context*>(user)->on_validation_message(severity, type, data->pMessage ? data->pMessage : "");
  return VK_FALSE;
}

std::vector<VkExtensionProperties> instance_extensions(const char* layer) {
  uint32_t n = 0;
  vkEnumerateInstanceExtensionProperties(layer, &n, nullptr);
  std::vector<VkExtensionProperties> v(n);
  vkEnumerateInstanceExtensionProperties(layer, &n, v.data());
  return v;
}

bool contains(const std::vector<VkExtensionProperties>& v, const char* name) {
  return std::any_of(v.begin(), v.end(), [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

bool layer_present(const char* name) {
  uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> v(n);
  vkEnumerateInstanceLayerProperties(&n, v.data());
  return std::any_of(v.begin(), v.end(), [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return (v && *v) ? std::string(v) : fallback;
}

}  // namespace

bool env_flag(const char* name) {
  const char* v = std::getenv(name);
  if (!v) return false;
  std::string s(v);
  return s == "1" || s == "true" || s == "yes" || s == "on";
}

Context::Context(const ContextOptions& options) {
  create_instance(options);
  try {
    devices_ = describe_devices(instance_);
    info_ = select_device(devices_, options.device.empty() ? env_or("ICVK_DEVICE", "") : options.device);
    vkGetPhysicalDeviceMemoryProperties(info_.handle, &memory_);
    create_device();
  } catch (...) {
    if (device_) vkDestroyDevice(device_, nullptr);
    if (messenger_) reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"))(instance_, messenger_, nullptr);
    vkDestroyInstance(instance_, nullptr);
    throw;
  }
}

void Context::create_instance(const ContextOptions& options) {
  validation_ = options.validation || options.sync_validation || env_flag("ICVK_VALIDATION");
  print_validation_ = options.print_validation;
  if (validation_ && !layer_present(k_validation_layer))
    throw std::runtime_error(
        "validation was requested but the Khronos validation layer is not installed "
        "(on Debian or Ubuntu: sudo apt-get install vulkan-validationlayers)");

  std::vector<const char*> extensions;
  auto available = instance_extensions(nullptr);
  bool debug_utils = contains(available, VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  if (debug_utils) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  bool features_ext = validation_ && contains(instance_extensions(k_validation_layer), VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
  if (features_ext) extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);

  uint32_t loader_version = VK_API_VERSION_1_0;
  vkEnumerateInstanceVersion(&loader_version);
  if (loader_version < VK_API_VERSION_1_2)
    throw std::runtime_error("the Vulkan loader supports only Vulkan " + api_version_string(loader_version) +
                             "; icvk needs 1.2 or newer");

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "icvk";
  app.applicationVersion = VK_MAKE_API_VERSION(0, 0, 1, 0);
  app.pEngineName = "icvk";
  app.apiVersion = std::min(loader_version, static_cast<uint32_t>(VK_API_VERSION_1_3));

  VkDebugUtilsMessengerCreateInfoEXT messenger_info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger_info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger_info.pfnUserCallback = debug_callback;
  messenger_info.pUserData = this;

  VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enables;

  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pApplicationInfo = &app;
  ci.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  ci.ppEnabledExtensionNames = extensions.data();
  if (validation_) {
    ci.enabledLayerCount = 1;
    ci.ppEnabledLayerNames = &k_validation_layer;
  }
  const void* next = nullptr;
  if (debug_utils) {
    messenger_info.pNext = next;
    next = &messenger_info;
  }
  if (options.sync_validation && features_ext) {
    features.pNext = next;
    next = &features;
  }
  ci.pNext = next;

  VkResult r = vkCreateInstance(&ci, nullptr, &instance_);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
    throw std::runtime_error(
        "no Vulkan driver found (vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER). Install one: on Debian or "
        "Ubuntu, `sudo apt-get install mesa-vulkan-drivers` provides lavapipe, a CPU Vulkan device; select it "
        "with VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json");
  VK_CHECK(r);

  if (debug_utils) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (create) VK_CHECK(create(instance_, &messenger_info, nullptr, &messenger_));
    cmd_begin_label = reinterpret_cast<PFN_vkCmdBeginDebugUtilsLabelEXT>(vkGetInstanceProcAddr(instance_, "vkCmdBeginDebugUtilsLabelEXT"));
    cmd_end_label = reinterpret_cast<PFN_vkCmdEndDebugUtilsLabelEXT>(vkGetInstanceProcAddr(instance_, "vkCmdEndDebugUtilsLabelEXT"));
    set_object_name = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(vkGetInstanceProcAddr(instance_, "vkSetDebugUtilsObjectNameEXT"));
  }
}

void Context::create_device() {
  float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = queue_family();
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;

  std::vector<const char*> extensions = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};

  // Features icvk uses where present; kernels that need one are only built when it is there.
  VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  v12.shaderBufferInt64Atomics = info_.int64_atomics ? VK_TRUE : VK_FALSE;
  VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &v12};
  features.features.shaderInt64 = info_.shader_int64 ? VK_TRUE : VK_FALSE;

  VkDeviceCreateInfo ci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features};
  ci.queueCreateInfoCount = 1;
  ci.pQueueCreateInfos = &queue_info;
  ci.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  ci.ppEnabledExtensionNames = extensions.data();
  VK_CHECK(vkCreateDevice(info_.handle, &ci, nullptr, &device_));
  vkGetDeviceQueue(device_, queue_family(), 0, &queue_);

  cmd_push_descriptor_set = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(vkGetDeviceProcAddr(device_, "vkCmdPushDescriptorSetKHR"));
  if (!cmd_push_descriptor_set) throw std::runtime_error("vkCmdPushDescriptorSetKHR is missing on " + info_.name);
  info_.debug_utils_labels = cmd_begin_label && cmd_end_label;

  VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT | VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  pool.queueFamilyIndex = queue_family();
  VkCommandPool p = VK_NULL_HANDLE;
  VK_CHECK(vkCreateCommandPool(device_, &pool, nullptr, &p));
  command_pool_ = UniqueCommandPool(device_, p);
}

Context::~Context() {
  if (hung_) {
    // The GPU may still be executing: destroying what it uses is undefined, so leave the device to
    // the operating system, which reclaims it when the process exits.
    command_pool_.release();
    return;
  }
  if (device_) vkDeviceWaitIdle(device_);
  command_pool_.reset();
  if (device_) vkDestroyDevice(device_, nullptr);
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

void Context::on_validation_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT type,
                                    const char* message) {
  bool is_error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  bool counts = (type & VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT) != 0;
  std::string line = std::string(is_error ? "[vulkan error] " : "[vulkan warning] ") + message;
  {
    std::lock_guard<std::mutex> lock(messages_mutex_);
    if (counts) {
      if (is_error) ++counts_.errors;
      else ++counts_.warnings;
      messages_.push_back(line);
      if (messages_.size() > k_kept_messages) messages_.erase(messages_.begin());
    }
  }
  if (print_validation_ || is_error) std::cerr << line << "\n";
}

ValidationCounts Context::validation_counts() const {
  std::lock_guard<std::mutex> lock(messages_mutex_);
  return counts_;
}

std::vector<std::string> Context::validation_messages() const {
  std::lock_guard<std::mutex> lock(messages_mutex_);
  return messages_;
}

uint32_t Context::find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred,
                                   const char* what) const {
  int fallback = -1;
  for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
    if (!(type_bits & (1u << i))) continue;
    VkMemoryPropertyFlags f = memory_.memoryTypes[i].propertyFlags;
    if ((f & required) != required) continue;
    if ((f & preferred) == preferred) return i;
    if (fallback < 0) fallback = static_cast<int>(i);
  }
  if (fallback < 0) throw std::runtime_error(std::string("no suitable memory type for ") + what + " on " + info_.name);
  return static_cast<uint32_t>(fallback);
}

}  // namespace icvk::vk
