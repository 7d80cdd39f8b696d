#pragma once
// GPU buffers. One VkDeviceMemory per buffer (no sub-allocator yet: the counts are small).
// On unified memory (every device-local type host-visible: lavapipe, integrated GPUs) buffers
// are mapped and written directly; elsewhere uploads and downloads go through a staging buffer.
#include <vulkan/vulkan.h>

#include <atomic>
#include <cstddef>
#include <cstring>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "vk/handle.h"

namespace icvk::vk {

class Context;

enum class MemoryUse {
  DeviceLocal,  // GPU data; mapped only when the device-local type happens to be host-visible
  Upload,       // host writes, GPU reads (host-visible, coherent)
  Readback,     // GPU writes, host reads (host-visible, coherent, cached when possible)
};

// Device memory for a resource with these requirements: a type with `required` flags,
// preferring `preferred` ones, falling back to `required` alone when the preferred heap is full.
// Out of memory (the driver's, or the context's device_memory_limit) is an error naming `what`,
// its size, and what was already in use.
struct Allocation {
  UniqueMemory memory;
  VkMemoryPropertyFlags flags = 0;
  MemoryCharge charge;  // what `memory` counts against the context's device_memory_limit
};
Allocation allocate_memory(Context& ctx, const VkMemoryRequirements& req, VkMemoryPropertyFlags required,
                           VkMemoryPropertyFlags preferred, const std::string& what);

class Buffer {
 public:
  Buffer() = default;
  Buffer(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use, std::string name);
  Buffer(Buffer&& o) noexcept { *this = std::move(o); }
  Buffer& operator=(Buffer&& o) noexcept;
  ~Buffer();

  VkBuffer handle() const { return buffer_.get(); }
  VkDeviceSize size() const { return size_; }
  const std::string& name() const { return name_; }
  bool mapped() const { return mapped_ != nullptr; }
  void* mapped_data() const { return mapped_; }

  // Copies host data in or out, directly when mapped, else through a staging buffer and a
  // one-shot submission.
  void upload(Context& ctx, const void* data, VkDeviceSize bytes, VkDeviceSize offset = 0);
  void download(Context& ctx, void* data, VkDeviceSize bytes, VkDeviceSize offset = 0) const;

  template <class T> void upload(Context& ctx, std::span<const T> items, VkDeviceSize offset = 0) {
    upload(ctx, items.data(), items.size_bytes(), offset);
  }
  template <class T> std::vector<T> download(Context& ctx, size_t count, VkDeviceSize offset = 0) const {
    std::vector<T> out(count);
    download(ctx, out.data(), count * sizeof(T), offset);
    return out;
  }

 private:
  void check_range(VkDeviceSize bytes, VkDeviceSize offset, const char* op) const;

  VkDevice device_ = VK_NULL_HANDLE;
  std::string name_;
  VkDeviceSize size_ = 0;
  MemoryCharge charge_;
  UniqueMemory memory_;  // declared first: destroyed after the buffer bound to it
  UniqueBuffer buffer_;
  void* mapped_ = nullptr;
};

// A buffer read through a uniform texel buffer view (texelFetch from RGBA32UI/RGBA32F): on
// lavapipe random texel fetches measured about 4x faster than random SSBO loads.
class TexelBuffer {
 public:
  TexelBuffer() = default;
  TexelBuffer(Context& ctx, VkFormat format, VkDeviceSize element_count, std::string name);

  Buffer& buffer() { return buffer_; }
  const Buffer& buffer() const { return buffer_; }
  VkBufferView view() const { return view_.get(); }
  VkFormat format() const { return format_; }
  VkDeviceSize element_count() const { return elements_; }

 private:
  Buffer buffer_;
  UniqueBufferView view_;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  VkDeviceSize elements_ = 0;
};

// Bytes per texel of the formats icvk uses for texel buffers.
uint32_t texel_size(VkFormat format);

}  // namespace icvk::vk
