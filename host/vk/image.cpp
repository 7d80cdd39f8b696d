#include "vk/image.h"

#include <stdexcept>

#include "vk/buffer.h"
#include "vk/check.h"
#include "vk/commands.h"
#include "vk/context.h"

namespace icvk::vk {

VkImageMemoryBarrier color_image_barrier(VkImage image, VkImageLayout from, VkImageLayout to, VkAccessFlags src,
                                         VkAccessFlags dst) {
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcAccessMask = src;
  b.dstAccessMask = dst;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  return b;
}

StorageImage::StorageImage(Context& ctx, uint32_t width, uint32_t height, VkFormat format, std::string name)
    : name_(std::move(name)), width_(width), height_(height), format_(format) {
  VkImageFormatProperties limits{};
  VkResult support = vkGetPhysicalDeviceImageFormatProperties(
      ctx.physical_device(), format, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL,
      VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, 0, &limits);
  if (support != VK_SUCCESS)
    throw std::runtime_error("storage image '" + name_ + "': format " + std::to_string(format) + " is not supported on " +
                             ctx.info().name);
  if (width == 0 || height == 0 || width > limits.maxExtent.width || height > limits.maxExtent.height)
    throw std::invalid_argument("storage image '" + name_ + "': size " + std::to_string(width) + "x" + std::to_string(height) +
                                " outside 1.." + std::to_string(limits.maxExtent.width) + " x 1.." +
                                std::to_string(limits.maxExtent.height));

  VkDevice dev = ctx.device();
  VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ci.imageType = VK_IMAGE_TYPE_2D;
  ci.format = format;
  ci.extent = {width, height, 1};
  ci.mipLevels = 1;
  ci.arrayLayers = 1;
  ci.samples = VK_SAMPLE_COUNT_1_BIT;
  ci.tiling = VK_IMAGE_TILING_OPTIMAL;
  ci.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  ci.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage img = VK_NULL_HANDLE;
  VK_CHECK(vkCreateImage(dev, &ci, nullptr, &img));
  image_ = UniqueImage(dev, img);

  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(dev, img, &req);
  Allocation a = allocate_memory(ctx, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0,
                                 "image '" + name_ + "' (" + std::to_string(width) + "x" + std::to_string(height) + ")");
  memory_ = std::move(a.memory);
  charge_ = std::move(a.charge);
  VK_CHECK(vkBindImageMemory(dev, img, memory_.get(), 0));
  ctx.name_object(VK_OBJECT_TYPE_IMAGE, reinterpret_cast<uint64_t>(img), name_);

  VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vi.image = img;
  vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
  vi.format = format;
  vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkImageView v = VK_NULL_HANDLE;
  VK_CHECK(vkCreateImageView(dev, &vi, nullptr, &v));
  view_ = UniqueImageView(dev, v);

  CommandBatch batch(ctx, "init image " + name_);
  batch.image_to_general(*this);
  batch.submit_and_wait();
}

std::vector<uint8_t> StorageImage::download(Context& ctx) const {
  VkDeviceSize bytes = VkDeviceSize(width_) * height_ * texel_size(format_);
  Buffer staging(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback, name_ + " (readback)");
  CommandBatch batch(ctx, "download " + name_);
  batch.copy_image_to_buffer(*this, staging);
  batch.submit_and_wait();
  std::vector<uint8_t> out(bytes);
  staging.download(ctx, out.data(), bytes);
  return out;
}

}  // namespace icvk::vk
