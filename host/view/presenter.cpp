#include "view/presenter.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "vk/check.h"
#include "vk/image.h"

namespace icvk::view {
namespace {

void barrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkPipelineStageFlags dst, const VkImageMemoryBarrier& b) {
  vkCmdPipelineBarrier(cmd, src, dst, 0, 0, nullptr, 0, nullptr, 1, &b);
}

}  // namespace

Presenter::Presenter(vk::Context& ctx, VkSurfaceKHR surface, Size2 framebuffer)
    : ctx_(ctx), surface_(surface), wanted_(framebuffer) {
  try {
    VkBool32 supported = VK_FALSE;
    VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physical_device(), ctx.queue_family(), surface, &supported));
    if (!supported)
      throw std::runtime_error("queue family " + std::to_string(ctx.queue_family()) + " of " + ctx.info().name +
                               " cannot present to this window");
    uint32_t n = 0;
    VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical_device(), surface, &n, nullptr));
    std::vector<VkSurfaceFormatKHR> formats(n);
    VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical_device(), surface, &n, formats.data()));
    // UNORM, not SRGB: the pixels are already sRGB-encoded, byte for byte what write_png writes.
    for (const VkSurfaceFormatKHR& f : formats) {
      if (f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) {
        format_ = f.format;
        color_space_ = f.colorSpace;
        break;
      }
    }
    if (format_ == VK_FORMAT_UNDEFINED)
      throw std::runtime_error("the window offers no B8G8R8A8_UNORM or R8G8B8A8_UNORM swapchain format");
    VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(ctx.physical_device(), surface, &n, nullptr));
    std::vector<VkPresentModeKHR> modes(n);
    VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(ctx.physical_device(), surface, &n, modes.data()));
    // Mailbox where offered: presenting never blocks the frame loop; FIFO (always there) otherwise.
    if (std::find(modes.begin(), modes.end(), VK_PRESENT_MODE_MAILBOX_KHR) != modes.end())
      present_mode_ = VK_PRESENT_MODE_MAILBOX_KHR;

    VkAttachmentDescription color{};
    color.format = format_;
    color.samples = VK_SAMPLE_COUNT_1_BIT;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;  // the copied image, drawn over
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    color.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass{};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = 1;
    subpass.pColorAttachments = &ref;
    VkSubpassDependency dep{};
    dep.srcSubpass = VK_SUBPASS_EXTERNAL;
    dep.dstSubpass = 0;
    dep.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dep.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rp.attachmentCount = 1;
    rp.pAttachments = &color;
    rp.subpassCount = 1;
    rp.pSubpasses = &subpass;
    rp.dependencyCount = 1;
    rp.pDependencies = &dep;
    VK_CHECK(vkCreateRenderPass(ctx.device(), &rp, nullptr, &render_pass_));

    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VK_CHECK(vkCreateSemaphore(ctx.device(), &si, nullptr, &acquired_));
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    VK_CHECK(vkCreateFence(ctx.device(), &fi, nullptr, &fence_));
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = ctx.command_pool();
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &ai, &cmd_));
    if (!create_swapchain()) stale_ = true;  // minimized at the start: made on the first frame that can
  } catch (...) {
    release();
    throw;
  }
}

Presenter::~Presenter() { release(); }

void Presenter::release() {
  VkDevice d = ctx_.device();
  if (d) vkDeviceWaitIdle(d);
  destroy_swapchain();
  if (cmd_) vkFreeCommandBuffers(d, ctx_.command_pool(), 1, &cmd_);
  if (fence_) vkDestroyFence(d, fence_, nullptr);
  if (acquired_) vkDestroySemaphore(d, acquired_, nullptr);
  if (render_pass_) vkDestroyRenderPass(d, render_pass_, nullptr);
  if (surface_) vkDestroySurfaceKHR(ctx_.instance(), surface_, nullptr);
  cmd_ = VK_NULL_HANDLE, fence_ = VK_NULL_HANDLE, acquired_ = VK_NULL_HANDLE, render_pass_ = VK_NULL_HANDLE;
  surface_ = VK_NULL_HANDLE;
}

bool Presenter::create_swapchain() {
  VkSurfaceCapabilitiesKHR caps{};
  VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx_.physical_device(), surface_, &caps));
  const VkImageUsageFlags usage =
      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  if ((caps.supportedUsageFlags & usage) != usage)
    throw std::runtime_error("the window's swapchain images cannot be copied to and from (transfer usage missing)");
  VkExtent2D extent = caps.currentExtent;
  if (extent.width == UINT32_MAX) extent = {wanted_.width, wanted_.height};
  extent.width = std::clamp(extent.width, caps.minImageExtent.width, caps.maxImageExtent.width);
  extent.height = std::clamp(extent.height, caps.minImageExtent.height, caps.maxImageExtent.height);
  if (extent.width == 0 || extent.height == 0) return false;  // minimized: no swapchain can be made
  extent_ = extent;
  min_images_ = std::max(2u, caps.minImageCount);
  uint32_t count = caps.minImageCount + 1;
  if (caps.maxImageCount > 0) count = std::min(count, caps.maxImageCount);
  VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  ci.surface = surface_;
  ci.minImageCount = count;
  ci.imageFormat = format_;
  ci.imageColorSpace = color_space_;
  ci.imageExtent = extent_;
  ci.imageArrayLayers = 1;
  ci.imageUsage = usage;
  ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  ci.preTransform = caps.currentTransform;
  ci.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                          ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                          : static_cast<VkCompositeAlphaFlagBitsKHR>(caps.supportedCompositeAlpha & -caps.supportedCompositeAlpha);
  ci.presentMode = present_mode_;
  ci.clipped = VK_TRUE;
  VK_CHECK(vkCreateSwapchainKHR(ctx_.device(), &ci, nullptr, &swapchain_));
  uint32_t n = 0;
  VK_CHECK(vkGetSwapchainImagesKHR(ctx_.device(), swapchain_, &n, nullptr));
  images_.resize(n);
  VK_CHECK(vkGetSwapchainImagesKHR(ctx_.device(), swapchain_, &n, images_.data()));
  for (VkImage image : images_) {
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = format_;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView view = VK_NULL_HANDLE;
    VK_CHECK(vkCreateImageView(ctx_.device(), &vi, nullptr, &view));
    views_.push_back(view);
    VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fb.renderPass = render_pass_;
    fb.attachmentCount = 1;
    fb.pAttachments = &view;
    fb.width = extent_.width;
    fb.height = extent_.height;
    fb.layers = 1;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    VK_CHECK(vkCreateFramebuffer(ctx_.device(), &fb, nullptr, &framebuffer));
    framebuffers_.push_back(framebuffer);
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore s = VK_NULL_HANDLE;
    VK_CHECK(vkCreateSemaphore(ctx_.device(), &si, nullptr, &s));
    rendered_.push_back(s);
  }
  readback_ = vk::Buffer(ctx_, VkDeviceSize{extent_.width} * extent_.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                         vk::MemoryUse::Readback, "view screenshot");
  return true;
}

bool Presenter::recreate_swapchain() {
  // Nothing of the old swapchain may be in use: the one frame in flight is waited for, and the
  // presentation engine is done with its images once the queue is idle.
  VK_CHECK(vkDeviceWaitIdle(ctx_.device()));
  destroy_swapchain();
  const bool made = create_swapchain();
  stale_ = !made;
  if (made) ++recreations_;
  return made;
}

void Presenter::resize(Size2 framebuffer) {
  if (framebuffer.empty() || framebuffer == wanted_) return;
  wanted_ = framebuffer;
  stale_ = true;
}

void Presenter::destroy_swapchain() {
  VkDevice d = ctx_.device();
  for (VkSemaphore s : rendered_) vkDestroySemaphore(d, s, nullptr);
  for (VkFramebuffer f : framebuffers_) vkDestroyFramebuffer(d, f, nullptr);
  for (VkImageView v : views_) vkDestroyImageView(d, v, nullptr);
  rendered_.clear(), framebuffers_.clear(), views_.clear(), images_.clear();
  if (swapchain_) vkDestroySwapchainKHR(d, swapchain_, nullptr);
  swapchain_ = VK_NULL_HANDLE;
}

double Presenter::frame(const std::vector<uint8_t>& pixels, Size2 image_size,
                        const std::function<void(VkCommandBuffer)>& overlay, std::vector<uint8_t>* readback) {
  if (pixels.size() != size_t{image_size.width} * image_size.height * 4)
    throw std::logic_error("Presenter::frame: the pixels are not " + std::to_string(image_size.width) + "x" +
                           std::to_string(image_size.height) + "x4 bytes");
  if (readback) readback->clear();
  VkDevice d = ctx_.device();
  const auto t0 = std::chrono::steady_clock::now();
  VK_CHECK(vkWaitForFences(d, 1, &fence_, VK_TRUE, UINT64_MAX));
  const double waited = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // Re-created here, after the wait and before the acquire: never between a frame's submission
  // and its readback, which reads the buffer that frame copied into.
  if ((stale_ || !swapchain_) && !recreate_swapchain()) return waited;  // minimized: nothing to draw into
  uint32_t index = 0;
  VkResult r = vkAcquireNextImageKHR(d, swapchain_, UINT64_MAX, acquired_, VK_NULL_HANDLE, &index);
  if (r == VK_ERROR_OUT_OF_DATE_KHR) {
    // The window changed since the swapchain was made: once more with one of the new size (an
    // unsignalled semaphore may be reused).
    if (!recreate_swapchain()) return waited;
    r = vkAcquireNextImageKHR(d, swapchain_, UINT64_MAX, acquired_, VK_NULL_HANDLE, &index);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) {
      stale_ = true;
      return waited;  // this frame is skipped; the next one tries again
    }
  }
  if (r == VK_SUBOPTIMAL_KHR) stale_ = true;  // still presentable: this frame draws, the next re-creates
  else VK_CHECK(r);
  VK_CHECK(vkResetFences(d, 1, &fence_));
  // The previous frame is done with the staging buffer (the fence), so it may be replaced.
  if (staging_.size() != pixels.size())
    staging_ = vk::Buffer(ctx_, pixels.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUse::Upload, "view staging");
  std::memcpy(staging_.mapped_data(), pixels.data(), pixels.size());

  VK_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd_, &bi));
  VkImage image = images_[index];
  barrier(cmd_, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
          vk::color_image_barrier(image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0, VK_ACCESS_TRANSFER_WRITE_BIT));
  // Where the image does not cover the window (a docked panel's column, a resize whose render is
  // not there yet), the rest is black.
  const Size2 fits = copy_extent(image_size, {extent_.width, extent_.height});
  const bool exact = fits.width == extent_.width && fits.height == extent_.height;
  if (!exact) {
    const VkClearColorValue black{{0.0f, 0.0f, 0.0f, 1.0f}};
    const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdClearColorImage(cmd_, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &black, 1, &range);
    barrier(cmd_, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
            vk::color_image_barrier(image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                          VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_TRANSFER_WRITE_BIT));
  }
  VkBufferImageCopy copy{};
  copy.bufferRowLength = image_size.width;  // rows of the whole image, of which the first fits.width are copied
  copy.bufferImageHeight = image_size.height;
  copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  copy.imageExtent = {fits.width, fits.height, 1};
  if (!fits.empty())
    vkCmdCopyBufferToImage(cmd_, staging_.handle(), image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
  barrier(cmd_, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
          vk::color_image_barrier(image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                        VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT));

  VkRenderPassBeginInfo rb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rb.renderPass = render_pass_;
  rb.framebuffer = framebuffers_[index];
  rb.renderArea.extent = extent_;
  vkCmdBeginRenderPass(cmd_, &rb, VK_SUBPASS_CONTENTS_INLINE);
  if (overlay) overlay(cmd_);
  vkCmdEndRenderPass(cmd_);

  if (readback) {
    barrier(cmd_, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
            vk::color_image_barrier(image, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                          VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT));
    VkBufferImageCopy back{};
    back.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    back.imageExtent = {extent_.width, extent_.height, 1};
    vkCmdCopyImageToBuffer(cmd_, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.handle(), 1, &back);
    barrier(cmd_, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT,
            vk::color_image_barrier(image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                          VK_ACCESS_TRANSFER_READ_BIT, 0));
    VkBufferMemoryBarrier host{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER};
    host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    host.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    host.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    host.buffer = readback_.handle();
    host.size = VK_WHOLE_SIZE;
    vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &host, 0,
                         nullptr);
  }
  VK_CHECK(vkEndCommandBuffer(cmd_));

  const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_TRANSFER_BIT;
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.waitSemaphoreCount = 1;
  submit.pWaitSemaphores = &acquired_;
  submit.pWaitDstStageMask = &wait_stage;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd_;
  submit.signalSemaphoreCount = 1;
  submit.pSignalSemaphores = &rendered_[index];
  VK_CHECK(vkQueueSubmit(ctx_.queue(), 1, &submit, fence_));

  VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  present.waitSemaphoreCount = 1;
  present.pWaitSemaphores = &rendered_[index];
  present.swapchainCount = 1;
  present.pSwapchains = &swapchain_;
  present.pImageIndices = &index;
  r = vkQueuePresentKHR(ctx_.queue(), &present);
  // Out of date: re-created at the start of the next frame, after this one's readback.
  if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) stale_ = true;
  else VK_CHECK(r);

  if (readback) {
    VK_CHECK(vkWaitForFences(d, 1, &fence_, VK_TRUE, UINT64_MAX));
    const size_t px = size_t{extent_.width} * extent_.height;
    if (!readback_.mapped()) throw std::runtime_error("the screenshot buffer is not host-visible");
    const auto* src = static_cast<const uint8_t*>(readback_.mapped_data());
    readback->resize(3 * px);
    const bool swap = bgra();
    for (size_t i = 0; i < px; ++i) {
      (*readback)[3 * i + 0] = src[4 * i + (swap ? 2 : 0)];
      (*readback)[3 * i + 1] = src[4 * i + 1];
      (*readback)[3 * i + 2] = src[4 * i + (swap ? 0 : 2)];
    }
  }
  return waited;
}

}  // namespace icvk::view
