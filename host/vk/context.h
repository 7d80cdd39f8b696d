#pragma once
// The Vulkan instance, the chosen device and its compute queue: created once per process,
// headless (no window or surface needed).
#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "vk/device_info.h"
#include "vk/handle.h"

namespace icvk::vk {

struct ContextOptions {
  std::string device;            // index or name substring; empty: $ICVK_DEVICE, else automatic
  bool validation = false;       // Khronos validation layer; also on when $ICVK_VALIDATION=1
  bool sync_validation = false;  // synchronization validation (implies validation)
  bool print_validation = true;  // echo validation messages to stderr
};

// Validation-layer messages seen so far (errors and warnings of the validation type).
struct ValidationCounts {
  uint32_t errors = 0;
  uint32_t warnings = 0;
  uint32_t total() const { return errors + warnings; }
};

class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical_device() const { return info_.handle; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return static_cast<uint32_t>(info_.compute_queue_family); }
  VkCommandPool command_pool() const { return command_pool_.get(); }
  const DeviceInfo& info() const { return info_; }
  const std::vector<DeviceInfo>& all_devices() const { return devices_; }
  bool validation_enabled() const { return validation_; }

  ValidationCounts validation_counts() const;
  std::vector<std::string> validation_messages() const;  // the most recent ones, for test failures

  // A memory type index with all `required` flags, preferring one that also has `preferred`.
  // Throws naming `what` if none exists.
  uint32_t find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred,
                            const char* what) const;
  const VkPhysicalDeviceMemoryProperties& memory_properties() const { return memory_; }

  // Device-local buffers go through staging copies even where they could be mapped: lets
  // lavapipe (one memory type) exercise the path discrete GPUs take.
  void set_force_staging(bool on) { force_staging_ = on; }
  bool force_staging() const { return force_staging_; }

  // After a GPU timeout the device may still be running: teardown then skips waiting for it.
  void mark_hung() { hung_ = true; }
  bool hung() const { return hung_; }

  // Extension entry points (null when unavailable: labels are optional, push descriptors not).
  PFN_vkCmdPushDescriptorSetKHR cmd_push_descriptor_set = nullptr;
  PFN_vkCmdBeginDebugUtilsLabelEXT cmd_begin_label = nullptr;
  PFN_vkCmdEndDebugUtilsLabelEXT cmd_end_label = nullptr;
  PFN_vkSetDebugUtilsObjectNameEXT set_object_name = nullptr;

  void on_validation_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT type,
                             const char* message);

 private:
  void create_instance(const ContextOptions& options);
  void create_device();

  bool validation_ = false;
  bool print_validation_ = true;
  bool force_staging_ = false;
  std::atomic<bool> hung_{false};
  mutable std::mutex messages_mutex_;
  ValidationCounts counts_;
  std::vector<std::string> messages_;

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  std::vector<DeviceInfo> devices_;
  DeviceInfo info_;
  VkPhysicalDeviceMemoryProperties memory_{};
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  UniqueCommandPool command_pool_;
};

// True when the environment variable is set to 1/true/yes/on.
bool env_flag(const char* name);

}  // namespace icvk::vk
