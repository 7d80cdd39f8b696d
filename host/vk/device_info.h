#pragma once
// What icvk needs to know about a Vulkan physical device, gathered once, and printed by
// `icvk devices`.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <vector>

namespace icvk::vk {

struct DeviceInfo {
  uint32_t index = 0;  // position in vkEnumeratePhysicalDevices
  VkPhysicalDevice handle = VK_NULL_HANDLE;
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  std::string driver_name;  // e.g. "llvmpipe", "NVIDIA"
  std::string driver_info;  // e.g. "Mesa 22.3.6 (LLVM 15.0.6)"
  uint32_t api_version = 0;
  uint32_t vendor_id = 0, device_id = 0;
  uint8_t pipeline_cache_uuid[VK_UUID_SIZE] = {};

  uint32_t subgroup_size = 0;
  uint32_t max_shared_memory = 0;
  uint32_t max_storage_buffer_range = 0;
  uint32_t max_texel_buffer_elements = 0;
  uint32_t max_push_constants = 0;
  uint32_t max_workgroup_invocations = 0;
  uint32_t max_workgroup_count[3] = {0, 0, 0};
  uint32_t max_uniform_buffer_range = 0;
  uint32_t min_storage_offset_alignment = 1;
  uint32_t min_uniform_offset_alignment = 1;
  uint32_t max_push_descriptors = 0;
  bool float32_atomic_add = false;  // VK_EXT_shader_atomic_float's shaderBufferFloat32AtomicAdd
  bool float32_atomics = false;     // ... and its shaderBufferFloat32Atomics (load/store/exchange)
  bool int64_atomics = false;       // shaderBufferInt64Atomics
  bool shader_int64 = false;
  float timestamp_period_ns = 0;  // nanoseconds per tick
  uint32_t timestamp_valid_bits = 0;  // of the compute queue; 0 = no timestamps
  bool push_descriptors = false;

  int compute_queue_family = -1;
  std::string unsuitable_reason;  // empty when icvk can run on it

  bool suitable() const { return unsuitable_reason.empty(); }
};

const char* device_type_name(VkPhysicalDeviceType type);
bool has_extension(const std::vector<VkExtensionProperties>& extensions, const char* name);
std::string api_version_string(uint32_t version);

// Every device the instance sees, with the facts above.
std::vector<DeviceInfo> describe_devices(VkInstance instance);

// One line per device: "  0: llvmpipe (LLVM 15.0.6, 256 bits) [cpu, llvmpipe]".
std::string device_list_summary(const std::vector<DeviceInfo>& devices);

// The device a selector names: an index ("1") or a case-insensitive substring of the name
// ("llvmpipe", "nvidia"). Empty selector: the best suitable device (discrete > integrated >
// virtual > cpu). Throws with the device list when nothing matches or nothing is suitable.
const DeviceInfo& select_device(const std::vector<DeviceInfo>& devices, const std::string& selector);

}  // namespace icvk::vk
