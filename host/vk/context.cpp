#include "vk/context.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>

#include "util/env.h"
#include "vk/check.h"

namespace icvk::vk {
namespace {

const char* k_validation_layer = "VK_LAYER_KHRONOS_validation";
constexpr size_t k_kept_messages = 32;
std::atomic<uint32_t> g_validation_messages{0};

VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT type,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  static_cast<Instance*>(user)->on_message(severity, type, data->pMessage ? data->pMessage : "");
  return VK_FALSE;
}

std::vector<VkExtensionProperties> instance_extensions(const char* layer) {
  uint32_t n = 0;
  vkEnumerateInstanceExtensionProperties(layer, &n, nullptr);
  std::vector<VkExtensionProperties> v(n);
  vkEnumerateInstanceExtensionProperties(layer, &n, v.data());
  return v;
}

bool layer_present(const char* name) {
  uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> v(n);
  vkEnumerateInstanceLayerProperties(&n, v.data());
  return std::any_of(v.begin(), v.end(), [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

// A window needs VK_KHR_swapchain and a queue that can draw (the preview's overlay pass).
bool can_present(VkPhysicalDevice pd, uint32_t family) {
  uint32_t n = 0;
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> exts(n);
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, exts.data());
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
  std::vector<VkQueueFamilyProperties> families(n);
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, families.data());
  return has_extension(exts, VK_KHR_SWAPCHAIN_EXTENSION_NAME) && family < n &&
         (families[family].queueFlags & VK_QUEUE_GRAPHICS_BIT) != 0;
}

template <class Fn> Fn instance_proc(VkInstance instance, const char* name) {
  return reinterpret_cast<Fn>(vkGetInstanceProcAddr(instance, name));
}

}  // namespace

uint32_t validation_messages_in_process() { return g_validation_messages.load(); }

Instance::Instance(bool validation, bool sync_validation, bool print_validation,
                   const std::vector<std::string>& extra_extensions)
    : validation_(validation || sync_validation || env_flag("ICVK_VALIDATION")), print_(print_validation) {
  if (validation_ && !layer_present(k_validation_layer))
    throw std::runtime_error(
        "validation was requested but the Khronos validation layer is not installed "
        "(on Debian or Ubuntu: sudo apt-get install vulkan-validationlayers)");

  std::vector<const char*> extensions;
  bool debug_utils = has_extension(instance_extensions(nullptr), VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  if (debug_utils) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  if (sync_validation) {
    if (!has_extension(instance_extensions(k_validation_layer), VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME))
      throw std::runtime_error("synchronization validation was requested but this validation layer lacks "
                               "VK_EXT_validation_features");
    extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
  }
  for (const std::string& e : extra_extensions) {
    if (!has_extension(instance_extensions(nullptr), e.c_str()))
      throw std::runtime_error("the Vulkan instance lacks " + e + ", which presenting to a window needs");
    extensions.push_back(e.c_str());
  }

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
  // Chained into instance creation too, so messages raised while creating it are counted.
  const void* next = nullptr;
  if (debug_utils) next = &messenger_info;
  if (sync_validation) {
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
    auto create = instance_proc<PFN_vkCreateDebugUtilsMessengerEXT>(instance_, "vkCreateDebugUtilsMessengerEXT");
    if (create && create(instance_, &messenger_info, nullptr, &messenger_) != VK_SUCCESS) messenger_ = VK_NULL_HANDLE;
    cmd_begin_label = instance_proc<PFN_vkCmdBeginDebugUtilsLabelEXT>(instance_, "vkCmdBeginDebugUtilsLabelEXT");
    cmd_end_label = instance_proc<PFN_vkCmdEndDebugUtilsLabelEXT>(instance_, "vkCmdEndDebugUtilsLabelEXT");
    set_object_name = instance_proc<PFN_vkSetDebugUtilsObjectNameEXT>(instance_, "vkSetDebugUtilsObjectNameEXT");
  }
}

Instance::~Instance() {
  if (messenger_) {
    auto destroy = instance_proc<PFN_vkDestroyDebugUtilsMessengerEXT>(instance_, "vkDestroyDebugUtilsMessengerEXT");
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

void Instance::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT type,
                          const char* message) {
  bool is_error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  bool counts = (type & VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT) != 0;
  std::string line = std::string(is_error ? "[vulkan error] " : "[vulkan warning] ") + message;
  if (counts) {
    g_validation_messages.fetch_add(1);
    std::lock_guard<std::mutex> lock(mutex_);
    if (is_error) ++counts_.errors;
    else ++counts_.warnings;
    messages_.push_back(line);
    if (messages_.size() > k_kept_messages) messages_.erase(messages_.begin());
  }
  if (print_ || is_error) std::cerr << line << "\n";
}

ValidationCounts Instance::validation_counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

std::vector<std::string> Instance::validation_messages() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return messages_;
}

std::vector<DeviceInfo> list_devices(bool validation) {
  Instance instance(validation, false, true);
  std::vector<DeviceInfo> devices = describe_devices(instance.handle());
  for (DeviceInfo& d : devices) d.handle = VK_NULL_HANDLE;  // the instance is gone with this function
  return devices;
}

Context::Context(const ContextOptions& options)
    : instance_(std::make_unique<Instance>(options.validation, options.sync_validation, options.print_validation,
                                           options.instance_extensions)) {
  devices_ = describe_devices(instance_->handle());
  info_ = select_device(devices_, options.device.empty() ? env_string("ICVK_DEVICE") : options.device);
  vkGetPhysicalDeviceMemoryProperties(info_.handle, &memory_);
  bool any_device_local = false, all_device_local_mappable = true;
  for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
    VkMemoryPropertyFlags f = memory_.memoryTypes[i].propertyFlags;
    if (!(f & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)) continue;
    any_device_local = true;
    all_device_local_mappable &= (f & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) && (f & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  }
  unified_memory_ = any_device_local && all_device_local_mappable;
  memory_limit_ = options.device_memory_limit;
  if (memory_limit_ == 0) {
    const double mb = env_positive_number("ICVK_DEVICE_MEMORY_LIMIT_MB", 0.0);
    if (mb > 0.0) memory_limit_ = static_cast<uint64_t>(std::min(mb, 1e12) * double(1 << 20));
  }
  cmd_begin_label = instance_->cmd_begin_label;
  cmd_end_label = instance_->cmd_end_label;
  set_object_name = instance_->set_object_name;
  on_gpu_hang = [](const std::string& message) { std::cerr << "icvk: fatal: " << message << "\n" << std::flush; };
  create_device(options.swapchain);
}

void Context::create_device(bool swapchain) {
  float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = queue_family();
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;

  std::vector<const char*> extensions = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
  if (swapchain) {
    if (!can_present(info_.handle, queue_family()))
      throw std::runtime_error(info_.name + " cannot present to a window (no graphics queue or no VK_KHR_swapchain)");
    extensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
  }

  // Features icvk uses where present; kernels that need one are only built when it is there.
  VkPhysicalDeviceShaderAtomicFloatFeaturesEXT atomic_float{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT};
  atomic_float.shaderBufferFloat32AtomicAdd = info_.float32_atomic_add ? VK_TRUE : VK_FALSE;
  atomic_float.shaderBufferFloat32Atomics = info_.float32_atomics ? VK_TRUE : VK_FALSE;
  VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  v12.shaderBufferInt64Atomics = info_.int64_atomics ? VK_TRUE : VK_FALSE;
  if (info_.float32_atomic_add) {
    extensions.push_back(VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);
    v12.pNext = &atomic_float;
  }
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
  if (!cmd_push_descriptor_set) {
    vkDestroyDevice(device_, nullptr);
    throw std::runtime_error("vkCmdPushDescriptorSetKHR is missing on " + info_.name);
  }

  VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT | VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  pool.queueFamilyIndex = queue_family();
  VkCommandPool p = VK_NULL_HANDLE;
  VkResult r = vkCreateCommandPool(device_, &pool, nullptr, &p);
  if (r != VK_SUCCESS) vkDestroyDevice(device_, nullptr);
  VK_CHECK(r);
  command_pool_ = UniqueCommandPool(device_, p);
}

Context::~Context() {
  if (device_) vkDeviceWaitIdle(device_);  // returns at once on a lost device
  command_pool_.reset();
  if (device_) vkDestroyDevice(device_, nullptr);
}

void Context::report_hang(const std::string& message) {
  if (on_gpu_hang) on_gpu_hang(message);
  // Whatever the handler did (log, flush), nothing may be freed now: end the process here.
  std::_Exit(3);
}

void Context::name_object(VkObjectType type, uint64_t handle, const std::string& name) const {
  if (!set_object_name || name.empty()) return;
  VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
  info.objectType = type;
  info.objectHandle = handle;
  info.pObjectName = name.c_str();
  set_object_name(device_, &info);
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
