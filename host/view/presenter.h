// presenter.h: the swapchain of the preview window. Each frame copies the displayed pixels (8-bit,
// already tone-mapped: view_image.h) from a staging buffer into the next swapchain image, runs
// the overlay (the ImGui panel) in a render pass that loads them, optionally reads the finished
// image back (screenshots), and presents. One frame in flight: the frame loop is paced by the
// renderer's slices and the display, not by queued frames.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <vector>

#include "vk/buffer.h"
#include "vk/context.h"

namespace icvk::view {

class Presenter {
 public:
  // Takes ownership of `surface`. Throws when the device's queue cannot present to it or the
  // surface offers no 8-bit UNORM format that can be copied into.
  Presenter(vk::Context& ctx, VkSurfaceKHR surface, uint32_t width, uint32_t height);
  ~Presenter();
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;

  VkRenderPass render_pass() const { return render_pass_; }
  uint32_t image_count() const { return static_cast<uint32_t>(images_.size()); }
  uint32_t min_image_count() const { return min_images_; }
  bool bgra() const { return format_ == VK_FORMAT_B8G8R8A8_UNORM; }
  VkExtent2D extent() const { return extent_; }

  // `pixels`: width*height*4 bytes in the swapchain's byte order (bgra()). `overlay` records draws
  // inside the render pass. With `readback`, the presented image comes back as RGB, 3 bytes a pixel
  // (extent() sized). Returns the milliseconds the CPU waited for the previous frame's GPU work.
  double frame(const std::vector<uint8_t>& pixels, const std::function<void(VkCommandBuffer)>& overlay,
               std::vector<uint8_t>* readback);

 private:
  void create_swapchain();
  void destroy_swapchain();
  void release();  // every handle, in reverse order of creation (also after a failed constructor)

  vk::Context& ctx_;
  VkSurfaceKHR surface_;
  uint32_t width_, height_;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  VkColorSpaceKHR color_space_ = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
  VkPresentModeKHR present_mode_ = VK_PRESENT_MODE_FIFO_KHR;
  uint32_t min_images_ = 2;
  VkExtent2D extent_{};
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkRenderPass render_pass_ = VK_NULL_HANDLE;
  std::vector<VkImage> images_;
  std::vector<VkImageView> views_;
  std::vector<VkFramebuffer> framebuffers_;
  std::vector<VkSemaphore> rendered_;  // per swapchain image: presentation waits on it
  VkSemaphore acquired_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  vk::Buffer staging_, readback_;
};

}  // namespace icvk::view
