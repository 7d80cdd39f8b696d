#pragma once
// 2D storage images (kernels write them with imageStore), kept in VK_IMAGE_LAYOUT_GENERAL.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <vector>

#include "vk/handle.h"

namespace icvk::vk {

// A layout transition of a whole single-mip, single-layer colour image, no queue transfer.
VkImageMemoryBarrier color_image_barrier(VkImage image, VkImageLayout from, VkImageLayout to, VkAccessFlags src,
                                         VkAccessFlags dst);

class Context;

class StorageImage {
 public:
  StorageImage() = default;
  StorageImage(Context& ctx, uint32_t width, uint32_t height, VkFormat format, std::string name);

  VkImage handle() const { return image_.get(); }
  VkImageView view() const { return view_.get(); }
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  VkFormat format() const { return format_; }
  const std::string& name() const { return name_; }

  // Reads the whole image back (row-major, tightly packed texels).
  std::vector<uint8_t> download(Context& ctx) const;

 private:
  std::string name_;
  uint32_t width_ = 0, height_ = 0;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  MemoryCharge charge_;
  UniqueMemory memory_;  // destroyed last: after the view and the image bound to it
  UniqueImage image_;
  UniqueImageView view_;
};

}  // namespace icvk::vk
