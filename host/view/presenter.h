// presenter.h: the swapchain of the preview window. Each frame copies the displayed pixels (8-bit,
// already tone-mapped: view_image.h) from a staging buffer into the top-left of the next swapchain
// image (the rest cleared: a docked panel's column, or the margin while a resized window waits for
// its new render), runs the overlay (the ImGui panel) in a render pass that loads them, optionally
// reads the finished image back (screenshots), and presents. The swapchain follows the window: it
// is re-created for a new size (resize()) or when presenting says it is out of date. One frame in
// flight: the frame loop is paced by the renderer's slices and the display, not by queued frames.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <vector>

#include "view/view_layout.h"
#include "vk/buffer.h"
#include "vk/context.h"

namespace icvk::view {

class Presenter {
 public:
  // Takes ownership of `surface`; `framebuffer`: the window's size in pixels. Throws when the
  // device's queue cannot present to it or the surface offers no 8-bit UNORM format that can be
  // copied into.
  Presenter(vk::Context& ctx, VkSurfaceKHR surface, Size2 framebuffer);
  ~Presenter();
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;

  VkRenderPass render_pass() const { return render_pass_; }
  uint32_t image_count() const { return static_cast<uint32_t>(images_.size()); }
  uint32_t min_image_count() const { return min_images_; }
  bool bgra() const { return format_ == VK_FORMAT_B8G8R8A8_UNORM; }
  VkExtent2D extent() const { return extent_; }
  uint32_t recreations() const { return recreations_; }  // swapchains made after the first

  // The window's framebuffer is now `framebuffer` pixels: the next frame re-creates the swapchain.
  // Ignored while empty (minimized).
  void resize(Size2 framebuffer);

  // `pixels`: image.width*image.height*4 bytes in the swapchain's byte order (bgra()), of any size:
  // copied to the top-left, cut to the swapchain's extent. `overlay` records draws inside the
  // render pass. With `readback`, the presented image comes back as RGB, 3 bytes a pixel
  // (extent() sized), or empty when no frame could be presented (the surface was out of date or
  // minimized). Returns the milliseconds the CPU waited for the previous frame's GPU work.
  double frame(const std::vector<uint8_t>& pixels, Size2 image, const std::function<void(VkCommandBuffer)>& overlay,
               std::vector<uint8_t>* readback);

 private:
  // false when the surface is minimized (extent 0x0): there is no swapchain until it is not.
  bool create_swapchain();
  void destroy_swapchain();
  bool recreate_swapchain();
  void release();  // every handle, in reverse order of creation (also after a failed constructor)

  vk::Context& ctx_;
  VkSurfaceKHR surface_;
  Size2 wanted_;       // the window's size, for surfaces that let the swapchain choose (Wayland)
  bool stale_ = false;  // re-create the swapchain before the next frame
  uint32_t recreations_ = 0;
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
