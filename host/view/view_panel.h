// view_panel.h: the preview's panel (Dear ImGui, GLFW and Vulkan backends), over the image or
// docked in a column beside it: the render settings it lets one change, and the figures of the
// current image (status, per-pass GPU times, record counts, frame times).
#pragma once
#include <vulkan/vulkan.h>

#include <string>

#include "view/pixel_inspector.h"
#include "view/progressive_renderer.h"
#include "view/view_image.h"
#include "view/view_layout.h"

struct GLFWwindow;

namespace icvk::view {

class Presenter;

// What the panel edits (and the keyboard: exposure, view mode).
struct PanelControls {
  RenderMethod method = RenderMethod::PathTrace;
  IcMetric metric = IcMetric::Ward;
  float accuracy = 0.4f;
  float error = 3e-4f;  // the Hessian metric's eps
  bool gradients = true;
  bool neighbor_clamp = false;
  int max_depth = 8;  // bounces of the render (the cache's gather paths follow max depth - 1)
  ViewMode mode = ViewMode::Final;
  int overlay_level = 0;  // the record overlay: 0 every level, k level k - 1 alone
  float exposure = 0.0f;
  bool visible = true;
  bool docked = false;  // in its own column (view_layout.h), not over the image
};

struct PanelFigures {
  double frame_ms = 0.0, frame_ms_mean = 0.0;
  std::string status, device, note;
  const ViewSnapshot* snapshot = nullptr;  // the image shown (may be null)
  uint32_t records_before = 0;             // records the view started from (ic)
  Size2 image;                             // the render's size
  ViewLayout layout;                       // where the docked column is, in framebuffer pixels
  Size2 framebuffer;
  ViewProgress progress;                   // the running job: stage, levels, samples, slice times
  const PixelRecords* pixel = nullptr;     // the records at the clicked pixel (null: none clicked)
};

class Panel {
 public:
  Panel(GLFWwindow* window, vk::Context& ctx, const Presenter& presenter);
  ~Panel();
  Panel(const Panel&) = delete;
  Panel& operator=(const Panel&) = delete;

  // Scales the font and the style's sizes for a display's content scale (1: none); at the start
  // and whenever the window moves to a display of another scale.
  void set_scale(float content_scale);
  // Builds this frame's widgets. Returns true when a render setting changed (not mode, exposure
  // or docking, which changes the layout instead).
  bool build(PanelControls& c, const PanelFigures& f);
  // Records the panel's draws (inside the presenter's render pass).
  void draw(VkCommandBuffer cmd);
  bool wants_mouse() const;
  bool wants_keyboard() const;

 private:
  vk::Context& ctx_;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  bool drawn_ = false;
  bool was_docked_ = false;  // to put the window back where it floated when it leaves the column
  float scale_ = 1.0f;
};

}  // namespace icvk::view
