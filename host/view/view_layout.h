// view_layout.h: where the image and the panel go in the window, and when a new size becomes the
// render's. Pure arithmetic (no GLFW, no Vulkan) so that the tests can check it on the CPU.
#pragma once
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace icvk::view {

struct Size2 {
  uint32_t width = 0, height = 0;
  bool operator==(const Size2&) const = default;
  bool empty() const { return width == 0 || height == 0; }
};

// over: the panel floats over the image (the image is the whole window); dock: it has its own column
// at the right and the image the rest; off: no panel.
enum class PanelMode { Over, Dock, Off };
// "over", "dock" or "off"; std::nullopt for anything else.
std::optional<PanelMode> parse_panel_mode(const std::string& s);
const char* panel_mode_name(PanelMode m);

// The docked column's width in framebuffer pixels at content scale 1.
constexpr uint32_t k_dock_column_px = 320;

struct ViewLayout {
  Size2 image;                           // the render's size, copied to the framebuffer's top-left
  uint32_t column_x = 0, column_width = 0;  // the docked panel's column (width 0: none)
};

// `framebuffer` in pixels (not empty); `docked`: the panel is shown and docked. The column is
// k_dock_column_px * content_scale wide but never more than half the window, so the image keeps at
// least half of it.
ViewLayout view_layout(Size2 framebuffer, bool docked, float content_scale);

// The part of an image of size `image` that fits a target of size `target` when copied to its
// top-left corner: never out of bounds of either.
Size2 copy_extent(Size2 image, Size2 target);

// Waits for a size to stay the same for `stable` before it is taken, so that dragging a window's
// corner makes one new renderer at the end, not one per intermediate size.
class SizeDebounce {
 public:
  using Clock = std::chrono::steady_clock;
  SizeDebounce(Size2 current, Clock::duration stable) : current_(current), wanted_(current), stable_(stable) {}
  // Tells the size wanted now; returns it when it differs from the current one and has not changed
  // for `stable` (the caller then makes it current with taken()).
  std::optional<Size2> update(Size2 wanted, Clock::time_point now);
  void taken(Size2 s) { current_ = s; }
  Size2 current() const { return current_; }
  bool settled() const { return wanted_ == current_; }

 private:
  Size2 current_, wanted_;
  Clock::time_point since_{};
  Clock::duration stable_;
};

}  // namespace icvk::view
