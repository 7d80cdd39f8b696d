// view_window.h: the GLFW window of `icvk view`: display detection, the window (resizable; the
// render follows its framebuffer size, view_app.cpp), its Vulkan surface, and the input of each frame.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "view/view_layout.h"

struct GLFWwindow;

namespace icvk::view {

// There is no display to open a window on; what() says why.
class NoDisplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Input since the previous frame.
struct FrameInput {
  double mouse_dx = 0.0, mouse_dy = 0.0;  // cursor motion in window coordinates (not framebuffer pixels)
  bool left = false, right = false;        // buttons held
  double scroll = 0.0;                     // wheel steps
  // A left click without a drag (press and release within a few pixels), at the release's cursor
  // position in window coordinates: the pixel inspector's.
  bool clicked = false;
  double click_x = 0.0, click_y = 0.0;
  std::vector<int> keys_pressed;           // GLFW_KEY_* pressed (or repeated) this frame
  bool shift = false;
  bool w = false, a = false, s = false, d = false, q = false, e = false;  // held
};

class Window {
 public:
  // `width` x `height` in window coordinates (on a HiDPI display the framebuffer may be larger).
  // Throws NoDisplayError when there is no DISPLAY or WAYLAND_DISPLAY, or GLFW cannot open one.
  Window(uint32_t width, uint32_t height, const std::string& title);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* handle() const { return window_; }
  // The instance extensions a surface on this display needs.
  std::vector<std::string> instance_extensions() const;
  VkSurfaceKHR create_surface(VkInstance instance) const;
  bool should_close() const;
  void request_close();
  // Polls events (waiting at most `timeout_s` for one) and returns the input since the last call.
  FrameInput poll(double timeout_s);

  // In pixels, what a swapchain and the render use; 0x0 while minimized.
  Size2 framebuffer_size() const;
  // In window coordinates, what set_size() asks for.
  Size2 size() const;
  // Asks the window system for a new size (window coordinates); it arrives with later events.
  void set_size(Size2 s);
  // The display's scale of the window's content (1 on a standard display, 2 on a typical HiDPI
  // one): the panel's font and spacing follow it. Updated by GLFW's callback.
  float content_scale() const { return content_scale_; }

  // Called by the GLFW callbacks.
  void on_key(int key, int action);
  void on_scroll(double dy);
  void on_content_scale(float x, float y);

 private:
  GLFWwindow* window_ = nullptr;
  double last_x_ = 0.0, last_y_ = 0.0;
  bool have_cursor_ = false;
  bool left_down_ = false;  // the left button at the last poll, and where it went down
  double press_x_ = 0.0, press_y_ = 0.0;
  float content_scale_ = 1.0f;
  FrameInput pending_;
};

}  // namespace icvk::view
