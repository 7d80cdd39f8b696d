#pragma once
// The Vulkan instance, the chosen device and its compute queue: created once per process,
// headless (no window or surface needed).
#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "vk/device_info.h"
#include "vk/handle.h"

namespace icvk::vk {

struct ContextOptions {
  std::string device;            // index or name substring; empty: $ICVK_DEVICE, else automatic
  bool validation = false;       // Khronos validation layer; also on when $ICVK_VALIDATION=1
  bool sync_validation = false;  // synchronization validation (implies validation); an error if unavailable
  // Device memory icvk may allocate, in bytes, as if the GPU were that small; 0: $ICVK_DEVICE_MEMORY_LIMIT_MB
  // (mebibytes), else no limit but the driver's. The fault tests use it to make allocations fail.
  uint64_t device_memory_limit = 0;
  bool print_validation = true;  // echo validation messages to stderr (errors are always echoed)
  // Presentation (icvk view): the instance extensions the window system needs (what
  // glfwGetRequiredInstanceExtensions lists) and VK_KHR_swapchain on the device. Empty/false: headless.
  std::vector<std::string> instance_extensions;
  bool swapchain = false;
};

// Validation-layer messages (errors and warnings of the validation type).
struct ValidationCounts {
  uint32_t errors = 0;
  uint32_t warnings = 0;
  uint32_t total() const { return errors + warnings; }
};

// Validation messages counted by every instance this process created, including those that
// arrived while an instance was being created or destroyed.
uint32_t validation_messages_in_process();

// The instance, its optional validation layer and the debug messenger that counts messages.
class Instance {
 public:
  Instance(bool validation, bool sync_validation, bool print_validation,
           const std::vector<std::string>& extra_extensions = {});
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  VkInstance handle() const { return instance_; }
  bool validation_enabled() const { return validation_; }
  ValidationCounts validation_counts() const;
  std::vector<std::string> validation_messages() const;  // the most recent ones, for test failures
  void on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT type, const char* message);

  PFN_vkCmdBeginDebugUtilsLabelEXT cmd_begin_label = nullptr;
  PFN_vkCmdEndDebugUtilsLabelEXT cmd_end_label = nullptr;
  PFN_vkSetDebugUtilsObjectNameEXT set_object_name = nullptr;

 private:
  bool validation_ = false;
  bool print_ = true;
  mutable std::mutex mutex_;
  ValidationCounts counts_;
  std::vector<std::string> messages_;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
};

// Every device the loader sees, from a short-lived instance (for `icvk devices`).
std::vector<DeviceInfo> list_devices(bool validation);

class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_->handle(); }
  VkPhysicalDevice physical_device() const { return info_.handle; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return static_cast<uint32_t>(info_.compute_queue_family); }
  VkCommandPool command_pool() const { return command_pool_.get(); }
  const DeviceInfo& info() const { return info_; }
  const std::vector<DeviceInfo>& all_devices() const { return devices_; }
  bool validation_enabled() const { return instance_->validation_enabled(); }
  ValidationCounts validation_counts() const { return instance_->validation_counts(); }
  std::vector<std::string> validation_messages() const { return instance_->validation_messages(); }

  // A memory type index with all `required` flags, preferring one that also has `preferred`.
  // Throws naming `what` if none exists.
  uint32_t find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred,
                            const char* what) const;
  const VkPhysicalDeviceMemoryProperties& memory_properties() const { return memory_; }
  // Every device-local memory type is also host-visible (lavapipe, integrated GPUs): device-local
  // buffers are then mapped instead of staged.
  bool unified_memory() const { return unified_memory_; }

  // Device-local buffers go through staging copies even on unified memory: lets lavapipe
  // exercise the path discrete GPUs take.
  void set_force_staging(bool on) { force_staging_ = on; }
  bool force_staging() const { return force_staging_; }

  // GPU work still running after its timeout and grace period: nothing it uses can be freed safely,
  // so report_hang calls on_gpu_hang (by default: print `message`) and then ends the process at
  // once with exit code 3, without running destructors. The handler is for logging; it cannot
  // prevent the exit.
  std::function<void(const std::string& message)> on_gpu_hang;
  [[noreturn]] void report_hang(const std::string& message);

  // Device memory allocated through allocate_memory and not yet freed, and the limit it may not
  // pass (0: none; ContextOptions::device_memory_limit).
  uint64_t device_memory_in_use() const { return memory_in_use_.load(); }
  uint64_t device_memory_limit() const { return memory_limit_; }
  void set_device_memory_limit(uint64_t bytes) { memory_limit_ = bytes; }  // for tests
  std::atomic<uint64_t>& device_memory_counter() { return memory_in_use_; }

  // After VK_ERROR_DEVICE_LOST no new work is accepted; objects may still be destroyed.
  void mark_device_lost() { lost_ = true; }
  bool device_lost() const { return lost_; }

  // Extension entry points (null when unavailable: labels are optional, push descriptors not).
  PFN_vkCmdPushDescriptorSetKHR cmd_push_descriptor_set = nullptr;
  PFN_vkCmdBeginDebugUtilsLabelEXT cmd_begin_label = nullptr;
  PFN_vkCmdEndDebugUtilsLabelEXT cmd_end_label = nullptr;
  PFN_vkSetDebugUtilsObjectNameEXT set_object_name = nullptr;
  void name_object(VkObjectType type, uint64_t handle, const std::string& name) const;

 private:
  void create_device(bool swapchain);

  std::unique_ptr<Instance> instance_;
  std::vector<DeviceInfo> devices_;
  DeviceInfo info_;
  VkPhysicalDeviceMemoryProperties memory_{};
  bool unified_memory_ = false;
  bool force_staging_ = false;
  uint64_t memory_limit_ = 0;
  std::atomic<uint64_t> memory_in_use_{0};
  std::atomic<bool> lost_{false};
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  UniqueCommandPool command_pool_;
};

}  // namespace icvk::vk
