#include "vk/buffer.h"

#include <stdexcept>

#include "vk/check.h"
#include "vk/commands.h"
#include "vk/context.h"

namespace icvk::vk {
Allocation allocate_memory(Context& ctx, const VkMemoryRequirements& req, VkMemoryPropertyFlags required,
                           VkMemoryPropertyFlags preferred, const std::string& what) {
  const auto mib = [](uint64_t bytes) { return std::to_string((bytes + (1 << 20) - 1) >> 20) + " MiB"; };
  const uint64_t in_use = ctx.device_memory_in_use(), limit = ctx.device_memory_limit();
  if (limit != 0 && in_use + req.size > limit)
    throw VulkanError(VK_ERROR_OUT_OF_DEVICE_MEMORY,
                      "out of GPU memory allocating " + what + " (" + mib(req.size) + ", with " + mib(in_use) +
                          " already in use of the " + mib(limit) +
                          " limit ICVK_DEVICE_MEMORY_LIMIT_MB sets); try a smaller resolution, scene or record budget");
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = ctx.find_memory_type(req.memoryTypeBits, required, preferred, what.c_str());
  VkDeviceMemory m = VK_NULL_HANDLE;
  VkResult r = vkAllocateMemory(ctx.device(), &ai, nullptr, &m);
  if ((r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY) && preferred != 0) {
    // The preferred heap (a small host-visible BAR window, say) is full: any type will do.
    ai.memoryTypeIndex = ctx.find_memory_type(req.memoryTypeBits, required, 0, what.c_str());
    r = vkAllocateMemory(ctx.device(), &ai, nullptr, &m);
  }
  if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY)
    throw VulkanError(r, "out of GPU memory allocating " + what + " (" + mib(req.size) + ", with " + mib(in_use) +
                             " already in use); try a smaller resolution, scene or record budget");
  VK_CHECK(r);
  return {UniqueMemory(ctx.device(), m), ctx.memory_properties().memoryTypes[ai.memoryTypeIndex].propertyFlags,
          MemoryCharge(ctx.device_memory_counter(), req.size)};
}

Buffer::Buffer(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use, std::string name)
    : device_(ctx.device()), name_(std::move(name)), size_(size) {
  if (size == 0) throw std::invalid_argument("buffer '" + name_ + "': size 0");
  VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  ci.size = size;
  ci.usage = usage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer b = VK_NULL_HANDLE;
  VK_CHECK(vkCreateBuffer(device_, &ci, nullptr, &b));
  buffer_ = UniqueBuffer(device_, b);

  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device_, b, &req);
  const VkMemoryPropertyFlags host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  VkMemoryPropertyFlags required = host, preferred = 0;
  switch (use) {
    case MemoryUse::DeviceLocal:
      // Map device-local memory only where all of it is mappable (unified memory): on a discrete GPU
      // the mappable part is a small BAR window, and reading it back from the host is slow.
      required = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
      preferred = ctx.unified_memory() ? host : 0;
      break;
    case MemoryUse::Upload:
      break;
    case MemoryUse::Readback:
      preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
      break;
  }
  Allocation a = allocate_memory(ctx, req, required, preferred, "buffer '" + name_ + "'");
  memory_ = std::move(a.memory);
  charge_ = std::move(a.charge);
  VK_CHECK(vkBindBufferMemory(device_, b, memory_.get(), 0));

  bool staged = use == MemoryUse::DeviceLocal && (ctx.force_staging() || !ctx.unified_memory());
  if ((a.flags & host) == host && !staged) VK_CHECK(vkMapMemory(device_, memory_.get(), 0, VK_WHOLE_SIZE, 0, &mapped_));
  ctx.name_object(VK_OBJECT_TYPE_BUFFER, reinterpret_cast<uint64_t>(b), name_);
}

Buffer& Buffer::operator=(Buffer&& o) noexcept {
  if (this != &o) {
    if (mapped_ && memory_) vkUnmapMemory(device_, memory_.get());
    device_ = o.device_;
    name_ = std::move(o.name_);
    size_ = std::exchange(o.size_, 0);
    buffer_ = std::move(o.buffer_);
    memory_ = std::move(o.memory_);
    charge_ = std::move(o.charge_);
    mapped_ = std::exchange(o.mapped_, nullptr);
  }
  return *this;
}

Buffer::~Buffer() {
  if (mapped_ && memory_) vkUnmapMemory(device_, memory_.get());
}

void Buffer::check_range(VkDeviceSize bytes, VkDeviceSize offset, const char* op) const {
  if (offset > size_ || bytes > size_ - offset)
    throw std::out_of_range(std::string(op) + " of " + std::to_string(bytes) + " bytes at offset " + std::to_string(offset) +
                            " exceeds buffer '" + name_ + "' (" + std::to_string(size_) + " bytes)");
}

void Buffer::upload(Context& ctx, const void* data, VkDeviceSize bytes, VkDeviceSize offset) {
  check_range(bytes, offset, "upload");
  if (bytes == 0) return;
  if (mapped_) {
    std::memcpy(static_cast<char*>(mapped_) + offset, data, bytes);
    return;
  }
  Buffer staging(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload, name_ + " (staging)");
  staging.upload(ctx, data, bytes);
  CommandBatch batch(ctx, "upload " + name_);
  batch.copy_buffer(staging, *this, bytes, 0, offset);
  batch.submit_and_wait();
}

void Buffer::download(Context& ctx, void* data, VkDeviceSize bytes, VkDeviceSize offset) const {
  check_range(bytes, offset, "download");
  if (bytes == 0) return;
  if (mapped_) {
    std::memcpy(data, static_cast<const char*>(mapped_) + offset, bytes);
    return;
  }
  Buffer staging(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback, name_ + " (readback)");
  CommandBatch batch(ctx, "download " + name_);
  batch.copy_buffer(*this, staging, bytes, offset, 0);
  batch.submit_and_wait();
  staging.download(ctx, data, bytes);
}

uint32_t texel_size(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R32G32B32A32_UINT:
    case VK_FORMAT_R32G32B32A32_SFLOAT:
    case VK_FORMAT_R32G32B32A32_SINT: return 16;
    case VK_FORMAT_R32G32_UINT:
    case VK_FORMAT_R32G32_SFLOAT: return 8;
    case VK_FORMAT_R32_UINT:
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_R8G8B8A8_UNORM: return 4;
    default: throw std::invalid_argument("texel_size: unsupported texel buffer format " + std::to_string(format));
  }
}

TexelBuffer::TexelBuffer(Context& ctx, VkFormat format, VkDeviceSize element_count, std::string name)
    : format_(format), elements_(element_count) {
  if (element_count == 0) throw std::invalid_argument("texel buffer '" + name + "': 0 elements");
  if (element_count > ctx.info().max_texel_buffer_elements)
    throw std::runtime_error("texel buffer '" + name + "' needs " + std::to_string(element_count) + " elements; " +
                             ctx.info().name + " allows " + std::to_string(ctx.info().max_texel_buffer_elements));
  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(ctx.physical_device(), format, &fp);
  if (!(fp.bufferFeatures & VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT))
    throw std::runtime_error("texel buffer '" + name + "': format not usable as a uniform texel buffer on " + ctx.info().name);
  buffer_ = Buffer(ctx, element_count * texel_size(format), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, MemoryUse::DeviceLocal,
                   std::move(name));
  VkBufferViewCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
  ci.buffer = buffer_.handle();
  ci.format = format;
  ci.offset = 0;
  ci.range = VK_WHOLE_SIZE;
  VkBufferView v = VK_NULL_HANDLE;
  VK_CHECK(vkCreateBufferView(ctx.device(), &ci, nullptr, &v));
  view_ = UniqueBufferView(ctx.device(), v);
}

}  // namespace icvk::vk
