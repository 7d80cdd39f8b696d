#include "view/view_layout.h"

#include <algorithm>
#include <cmath>

namespace icvk::view {

std::optional<PanelMode> parse_panel_mode(const std::string& s) {
  if (s == "over") return PanelMode::Over;
  if (s == "dock") return PanelMode::Dock;
  if (s == "off") return PanelMode::Off;
  return std::nullopt;
}

const char* panel_mode_name(PanelMode m) {
  switch (m) {
    case PanelMode::Over: return "over";
    case PanelMode::Dock: return "dock";
    case PanelMode::Off: return "off";
  }
  return "?";
}

ViewLayout view_layout(Size2 framebuffer, bool docked, float content_scale) {
  ViewLayout l;
  l.image = framebuffer;
  if (!docked || framebuffer.width < 2) return l;
  const float scale = std::isfinite(content_scale) && content_scale > 0.0f ? content_scale : 1.0f;
  const auto wanted = static_cast<uint32_t>(std::lround(static_cast<double>(k_dock_column_px) * static_cast<double>(scale)));
  l.column_width = std::min(wanted, framebuffer.width / 2);
  l.image.width = framebuffer.width - l.column_width;
  l.column_x = l.image.width;
  return l;
}

Size2 copy_extent(Size2 image, Size2 target) {
  return {std::min(image.width, target.width), std::min(image.height, target.height)};
}

std::optional<Size2> SizeDebounce::update(Size2 wanted, Clock::time_point now) {
  if (!(wanted == wanted_)) {
    wanted_ = wanted;
    since_ = now;
  }
  if (wanted_ == current_ || wanted_.empty() || now - since_ < stable_) return std::nullopt;
  return wanted_;
}

}  // namespace icvk::view
