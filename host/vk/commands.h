#pragma once
// CommandBatch: records GPU work into one command buffer, submits it once, and waits on a fence
// with a timeout. Work is grouped into named passes; each pass carries a debug label and a pair
// of GPU timestamps, and the measured times go into a TimingTable. Synchronisation is explicit:
// the caller inserts barrier() between passes that depend on each other.
#include <vulkan/vulkan.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "vk/handle.h"

namespace icvk::vk {

class Buffer;
class Context;
class ComputePipeline;
class StorageImage;
class TexelBuffer;
class TimingTable;

// One descriptor for a dispatch, in binding order.
struct Binding {
  VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  VkDescriptorBufferInfo buffer{};
  VkDeviceSize buffer_range = 0;  // the bytes `buffer` spans, VK_WHOLE_SIZE resolved
  VkBufferView texel_view = VK_NULL_HANDLE;
  VkDescriptorImageInfo image{};
  std::string_view name;

  static Binding storage(const Buffer& b, VkDeviceSize offset = 0, VkDeviceSize range = VK_WHOLE_SIZE);
  static Binding uniform(const Buffer& b, VkDeviceSize offset = 0, VkDeviceSize range = VK_WHOLE_SIZE);
  static Binding texel(const TexelBuffer& t);
  static Binding storage_image(const StorageImage& i);
};

// Default fence timeout: $ICVK_GPU_TIMEOUT_S seconds, else 300 s (lavapipe runs long passes).
std::chrono::milliseconds default_gpu_timeout();

class CommandBatch {
 public:
  CommandBatch(Context& ctx, std::string name, TimingTable* timings = nullptr);
  ~CommandBatch();
  CommandBatch(const CommandBatch&) = delete;
  CommandBatch& operator=(const CommandBatch&) = delete;

  VkCommandBuffer cmd() const { return cmd_; }

  // Everything recorded between begin_pass and end_pass is one timed, labelled pass.
  void begin_pass(std::string_view name);
  void end_pass();

  // Binds the pipeline, pushes descriptors and constants, dispatches groups. The bindings
  // must match the pipeline's declared types and the device's limits, and the push block its
  // declared size; a mismatch throws std::invalid_argument before anything is recorded.
  void dispatch(const ComputePipeline& pipeline, std::span<const Binding> bindings, const void* push, uint32_t push_size,
                uint32_t groups_x, uint32_t groups_y = 1, uint32_t groups_z = 1);
  // The usual form: a push-constant struct by value (never a pointer: that would push its bytes).
  template <class Push>
    requires(!std::is_pointer_v<Push>)
  void dispatch(const ComputePipeline& pipeline, std::initializer_list<Binding> bindings, const Push& push,
                uint32_t groups_x, uint32_t groups_y = 1, uint32_t groups_z = 1) {
    dispatch(pipeline, std::span<const Binding>(bindings.begin(), bindings.size()), &push, sizeof(Push), groups_x, groups_y,
             groups_z);
  }
  template <class Push>
    requires(!std::is_pointer_v<Push>)
  void dispatch(const ComputePipeline& pipeline, std::span<const Binding> bindings, const Push& push, uint32_t groups_x,
                uint32_t groups_y = 1, uint32_t groups_z = 1) {
    dispatch(pipeline, bindings, &push, sizeof(Push), groups_x, groups_y, groups_z);
  }
  // The same with the workgroup counts read by the GPU from `args` at `offset` (a
  // VkDispatchIndirectCommand the kernels wrote; the buffer needs VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT).
  template <class Push>
    requires(!std::is_pointer_v<Push>)
  void dispatch_indirect(const ComputePipeline& pipeline, std::span<const Binding> bindings, const Push& push,
                         const Buffer& args, VkDeviceSize offset) {
    bind(pipeline, bindings, &push, sizeof(Push));
    dispatch_indirect_bound(args, offset);
  }
  // Enough workgroups of the pipeline's size to cover `invocations` threads in x (throws past the
  // device's maxComputeWorkGroupCount).
  uint32_t groups_for(const ComputePipeline& pipeline, uint64_t invocations) const;
  // The same as a 2D grid (x * y >= the groups needed, x at most the device's x limit), for
  // dispatches past 65535 workgroups; the kernel flattens it (shaders/lib/invocation.glsl).
  struct GroupGrid {
    uint32_t x = 1, y = 1;
  };
  GroupGrid groups_2d_for(const ComputePipeline& pipeline, uint64_t invocations) const;

  // Every shader and transfer write recorded before is visible to every shader (storage, uniform,
  // texel) and transfer access recorded after. Passes that depend on each other need one between them.
  void barrier();  // also makes kernel-written dispatch arguments visible to dispatch_indirect
  void copy_buffer(const Buffer& src, const Buffer& dst, VkDeviceSize bytes, VkDeviceSize src_offset = 0,
                   VkDeviceSize dst_offset = 0);
  void fill_buffer(const Buffer& dst, uint32_t value);
  void image_to_general(const StorageImage& image);
  void copy_image_to_buffer(const StorageImage& image, const Buffer& dst);

  // Submits and waits. Throws GpuTimeoutError naming the pass that had not finished, or
  // VulkanError (with a clear message for VK_ERROR_DEVICE_LOST). After a timeout the work may
  // still run: resources it uses must outlive the batch (create them before it); the batch's
  // destructor waits a grace period and, if the GPU is still busy, reports a hang to the context.
  void submit_and_wait(std::chrono::milliseconds timeout = default_gpu_timeout());
  // The same, calling `poll` about every `every` while the GPU works (progress, cancellation).
  void submit_and_wait(std::chrono::milliseconds timeout, const std::function<void()>& poll,
                       std::chrono::milliseconds every);

 private:
  struct Pass {
    std::string name;
    uint32_t query = 0;  // start timestamp; end is query + 1
    UniqueEvent done;    // set by the GPU when the pass ends: tells a timeout where work stopped
    std::vector<const ComputePipeline*> first_dispatches;  // pipelines dispatched for the first time here
    double seen_done_ms = -1.0;  // host time (since submit) its event was first seen set
  };
  void bind(const ComputePipeline& pipeline, std::span<const Binding> bindings, const void* push, uint32_t push_size);
  void dispatch_indirect_bound(const Buffer& args, VkDeviceSize offset);
  void watch_passes(double since_submit_ms);
  void attribute_compile_times(const std::vector<double>& gpu_ms);
  void collect_timings();
  std::string stuck_pass_description();

  Context& ctx_;
  std::string name_;
  TimingTable* timings_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  UniqueFence fence_;
  UniqueQueryPool queries_;
  uint32_t query_capacity_ = 0;
  bool timestamps_ = false;
  bool submitted_ = false;
  bool finished_ = false;
  std::vector<Pass> passes_;
  int open_pass_ = -1;
  std::string stuck_;  // where the GPU was when the wait timed out
};

}  // namespace icvk::vk
