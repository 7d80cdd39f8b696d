#include "vk/device_info.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace icvk::vk {
bool has_extension(const std::vector<VkExtensionProperties>& exts, const char* name) {
  return std::any_of(exts.begin(), exts.end(), [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

int type_rank(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
  }
}

DeviceInfo describe(VkPhysicalDevice pd, uint32_t index) {
  DeviceInfo d;
  d.index = index;
  d.handle = pd;

  uint32_t ext_count = 0;
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &ext_count, nullptr);
  std::vector<VkExtensionProperties> exts(ext_count);
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &ext_count, exts.data());
  d.push_descriptors = has_extension(exts, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
  bool atomic_float_ext = has_extension(exts, VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);

  VkPhysicalDevicePushDescriptorPropertiesKHR push{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PUSH_DESCRIPTOR_PROPERTIES_KHR};
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES, d.push_descriptors ? &push : nullptr};
  VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES, &driver};
  VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &subgroup};
  vkGetPhysicalDeviceProperties2(pd, &props);
  const VkPhysicalDeviceLimits& lim = props.properties.limits;
  d.name = props.properties.deviceName;
  d.type = props.properties.deviceType;
  d.api_version = props.properties.apiVersion;
  d.vendor_id = props.properties.vendorID;
  d.device_id = props.properties.deviceID;
  std::memcpy(d.pipeline_cache_uuid, props.properties.pipelineCacheUUID, VK_UUID_SIZE);
  d.driver_name = driver.driverName;
  d.driver_info = driver.driverInfo;
  d.subgroup_size = subgroup.subgroupSize;
  d.max_shared_memory = lim.maxComputeSharedMemorySize;
  d.max_storage_buffer_range = lim.maxStorageBufferRange;
  d.max_texel_buffer_elements = lim.maxTexelBufferElements;
  d.max_push_constants = lim.maxPushConstantsSize;
  d.max_workgroup_invocations = lim.maxComputeWorkGroupInvocations;
  for (int i = 0; i < 3; ++i) d.max_workgroup_count[i] = lim.maxComputeWorkGroupCount[i];
  d.max_uniform_buffer_range = lim.maxUniformBufferRange;
  d.min_storage_offset_alignment = static_cast<uint32_t>(lim.minStorageBufferOffsetAlignment);
  d.min_uniform_offset_alignment = static_cast<uint32_t>(lim.minUniformBufferOffsetAlignment);
  d.max_push_descriptors = push.maxPushDescriptors;
  d.timestamp_period_ns = lim.timestampPeriod;

  VkPhysicalDeviceShaderAtomicFloatFeaturesEXT atomic_float{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT};
  VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, atomic_float_ext ? &atomic_float : nullptr};
  VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &v12};
  if (d.api_version >= VK_API_VERSION_1_2) vkGetPhysicalDeviceFeatures2(pd, &features);
  d.int64_atomics = v12.shaderBufferInt64Atomics == VK_TRUE;
  d.float32_atomic_add = atomic_float_ext && atomic_float.shaderBufferFloat32AtomicAdd == VK_TRUE;
  d.float32_atomics = atomic_float_ext && atomic_float.shaderBufferFloat32Atomics == VK_TRUE;
  d.shader_int64 = features.features.shaderInt64 == VK_TRUE;

  uint32_t family_count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &family_count, nullptr);
  std::vector<VkQueueFamilyProperties> families(family_count);
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &family_count, families.data());
  // Prefer a family with graphics too (the preview presents from it), then any compute family.
  for (int pass = 0; pass < 2 && d.compute_queue_family < 0; ++pass) {
    for (uint32_t i = 0; i < family_count; ++i) {
      VkQueueFlags f = families[i].queueFlags;
      bool ok = (f & VK_QUEUE_COMPUTE_BIT) && (pass == 1 || (f & VK_QUEUE_GRAPHICS_BIT));
      if (ok) {
        d.compute_queue_family = static_cast<int>(i);
        d.timestamp_valid_bits = families[i].timestampValidBits;
        break;
      }
    }
  }

  if (d.api_version < VK_API_VERSION_1_2)
    d.unsuitable_reason = "Vulkan " + api_version_string(d.api_version) + " < 1.2";
  else if (d.compute_queue_family < 0)
    d.unsuitable_reason = "no compute queue";
  else if (!d.push_descriptors)
    d.unsuitable_reason = "no VK_KHR_push_descriptor";
  return d;
}

}  // namespace

const char* device_type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

std::string api_version_string(uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

std::vector<DeviceInfo> describe_devices(VkInstance instance) {
  uint32_t count = 0;
  vkEnumeratePhysicalDevices(instance, &count, nullptr);
  std::vector<VkPhysicalDevice> handles(count);
  vkEnumeratePhysicalDevices(instance, &count, handles.data());
  std::vector<DeviceInfo> out;
  for (uint32_t i = 0; i < count; ++i) out.push_back(describe(handles[i], i));
  return out;
}

std::string device_list_summary(const std::vector<DeviceInfo>& devices) {
  std::ostringstream s;
  for (const DeviceInfo& d : devices) {
    s << "  " << d.index << ": " << d.name << " [" << device_type_name(d.type) << ", " << d.driver_name << "]";
    if (!d.suitable()) s << " (unusable: " << d.unsuitable_reason << ")";
    s << "\n";
  }
  if (devices.empty()) s << "  (none)\n";
  return s.str();
}

const DeviceInfo& select_device(const std::vector<DeviceInfo>& devices, const std::string& selector) {
  auto fail = [&](const std::string& what) -> const DeviceInfo& {
    throw std::runtime_error(what + "; available devices:\n" + device_list_summary(devices) +
                             "Choose one with --device NAME|INDEX or ICVK_DEVICE.");
  };
  const DeviceInfo* chosen = nullptr;
  if (selector.empty()) {
    for (const DeviceInfo& d : devices)
      if (d.suitable() && (!chosen || type_rank(d.type) > type_rank(chosen->type))) chosen = &d;
    if (!chosen) {
      if (devices.empty())
        throw std::runtime_error(
            "no Vulkan device found. Install a driver: on Debian or Ubuntu, `sudo apt-get install "
            "mesa-vulkan-drivers` provides lavapipe, a CPU Vulkan device; if it is installed but not "
            "found, point the loader at it with "
            "VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json");
      return fail("no usable Vulkan device (icvk needs Vulkan 1.2, a compute queue and VK_KHR_push_descriptor)");
    }
    return *chosen;
  }
  bool numeric = std::all_of(selector.begin(), selector.end(), [](unsigned char c) { return std::isdigit(c); });
  if (numeric) {
    // Digits only; more than 9 of them cannot be an index (and would overflow stoul).
    if (selector.size() <= 9) {
      unsigned long idx = std::stoul(selector);
      if (idx < devices.size()) chosen = &devices[idx];
    }
  } else {
    for (const DeviceInfo& d : devices)
      if (lower(d.name).find(lower(selector)) != std::string::npos) {
        chosen = &d;
        break;
      }
  }
  if (!chosen) return fail("no Vulkan device matches '" + selector + "'");
  if (!chosen->suitable()) return fail("device '" + chosen->name + "' cannot run icvk: " + chosen->unsuitable_reason);
  return *chosen;
}

}  // namespace icvk::vk
