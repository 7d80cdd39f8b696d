// view_window.h: the GLFW window of `icvk view`: display detection, the window (not resizable: it
// is the render's size, pixel for pixel), its Vulkan surface, and the input of each frame.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

struct GLFWwindow;

namespace icvk::view {

// There is no display to open a window on; what() says why.
class NoDisplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Input since the previous frame.
struct FrameInput {
  double mouse_dx = 0.0, mouse_dy = 0.0;  // cursor motion in pixels
  bool left = false, right = false;        // buttons held
  double scroll = 0.0;                     // wheel steps
  std::vector<int> keys_pressed;           // GLFW_KEY_* pressed (or repeated) this frame
  bool shift = false;
  bool w = false, a = false, s = false, d = false, q = false, e = false;  // held
};

class Window {
 public:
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

  // Called by the GLFW callbacks.
  void on_key(int key, int action);
  void on_scroll(double dy);

 private:
  GLFWwindow* window_ = nullptr;
  double last_x_ = 0.0, last_y_ = 0.0;
  bool have_cursor_ = false;
  FrameInput pending_;
};

}  // namespace icvk::view
