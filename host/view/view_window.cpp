#include "view/view_window.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "vk/check.h"

namespace icvk::view {
namespace {

std::string g_glfw_error;  // the last message of GLFW's error callback, for NoDisplayError

void on_glfw_error(int, const char* message) { g_glfw_error = message ? message : "unknown GLFW error"; }

Window* owner(GLFWwindow* w) { return static_cast<Window*>(glfwGetWindowUserPointer(w)); }

bool env_set(const char* name) {
  const char* v = std::getenv(name);
  return v && *v;
}

}  // namespace

Window::Window(uint32_t width, uint32_t height, const std::string& title) {
  // Checked first: without a display GLFW would only say that it failed to initialize.
  if (!env_set("DISPLAY") && !env_set("WAYLAND_DISPLAY"))
    throw NoDisplayError("neither DISPLAY nor WAYLAND_DISPLAY is set");
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) throw NoDisplayError("GLFW could not open the display: " + g_glfw_error);
  if (!glfwVulkanSupported()) {
    glfwTerminate();
    throw std::runtime_error("GLFW finds no Vulkan loader that can present to this display");
  }
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  window_ = glfwCreateWindow(static_cast<int>(width), static_cast<int>(height), title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw NoDisplayError("GLFW could not create a window: " + g_glfw_error);
  }
  glfwSetWindowUserPointer(window_, this);
  // Installed before the ImGui backend, which chains to them.
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int) { owner(w)->on_key(key, action); });
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) { owner(w)->on_scroll(dy); });
  // Not one the ImGui backend installs: ours alone.
  glfwSetWindowContentScaleCallback(window_,
                                    [](GLFWwindow* w, float x, float y) { owner(w)->on_content_scale(x, y); });
  float x = 1.0f, y = 1.0f;
  glfwGetWindowContentScale(window_, &x, &y);
  on_content_scale(x, y);
}

Window::~Window() {
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

std::vector<std::string> Window::instance_extensions() const {
  uint32_t n = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&n);
  if (!names) throw std::runtime_error("GLFW lists no Vulkan surface extensions for this display: " + g_glfw_error);
  return std::vector<std::string>(names, names + n);
}

VkSurfaceKHR Window::create_surface(VkInstance instance) const {
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  VK_CHECK(glfwCreateWindowSurface(instance, window_, nullptr, &surface));
  return surface;
}

bool Window::should_close() const { return glfwWindowShouldClose(window_) != 0; }

void Window::request_close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }

void Window::on_key(int key, int action) {
  if (action == GLFW_PRESS || action == GLFW_REPEAT) pending_.keys_pressed.push_back(key);
}

void Window::on_scroll(double dy) { pending_.scroll += dy; }

void Window::on_content_scale(float x, float y) {
  // The larger axis: text must stay readable in both directions.
  const float s = std::max(x, y);
  content_scale_ = s > 0.0f ? s : 1.0f;
}

Size2 Window::framebuffer_size() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return {static_cast<uint32_t>(std::max(w, 0)), static_cast<uint32_t>(std::max(h, 0))};
}

Size2 Window::size() const {
  int w = 0, h = 0;
  glfwGetWindowSize(window_, &w, &h);
  return {static_cast<uint32_t>(std::max(w, 0)), static_cast<uint32_t>(std::max(h, 0))};
}

void Window::set_size(Size2 s) { glfwSetWindowSize(window_, static_cast<int>(s.width), static_cast<int>(s.height)); }

FrameInput Window::poll(double timeout_s) {
  if (timeout_s > 0.0) glfwWaitEventsTimeout(timeout_s);
  else glfwPollEvents();
  FrameInput in = std::move(pending_);
  pending_ = FrameInput{};
  double x = 0.0, y = 0.0;
  glfwGetCursorPos(window_, &x, &y);
  if (have_cursor_) {
    in.mouse_dx = x - last_x_;
    in.mouse_dy = y - last_y_;
  }
  last_x_ = x, last_y_ = y, have_cursor_ = true;
  in.left = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  // A click: the left button released within 3 pixels of where it went down.
  if (in.left && !left_down_) press_x_ = x, press_y_ = y;
  if (!in.left && left_down_ && std::abs(x - press_x_) <= 3.0 && std::abs(y - press_y_) <= 3.0) {
    in.clicked = true;
    in.click_x = x, in.click_y = y;
  }
  left_down_ = in.left;
  in.right = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
  auto held = [&](int k) { return glfwGetKey(window_, k) == GLFW_PRESS; };
  in.shift = held(GLFW_KEY_LEFT_SHIFT) || held(GLFW_KEY_RIGHT_SHIFT);
  in.w = held(GLFW_KEY_W), in.a = held(GLFW_KEY_A), in.s = held(GLFW_KEY_S), in.d = held(GLFW_KEY_D);
  in.q = held(GLFW_KEY_Q), in.e = held(GLFW_KEY_E);
  return in;
}

}  // namespace icvk::view
