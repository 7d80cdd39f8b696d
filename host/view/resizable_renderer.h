// resizable_renderer.h: the preview's renderer across window sizes. A ProgressiveRenderer renders
// one image size for its whole life (its device's G-buffer and accumulators are that size), so a
// new size means a new renderer, seeded with the old one's records (world-space, so valid at any
// size). The new size is taken only once it has been stable for a while (SizeDebounce): a drag of
// the window's corner makes one renderer, not one per intermediate size. Job ids count across
// renderers, so an image of the old renderer is never taken for one of the new.
#pragma once
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "view/progressive_renderer.h"
#include "view/view_layout.h"

namespace icvk::view {

// An image and the id of the job it belongs to (the ResizableRenderer's numbering).
struct ShownImage {
  std::shared_ptr<const ViewSnapshot> snapshot;
  uint64_t job = 0;
};

// One re-creation, for the statistics.
struct RendererChange {
  Size2 size;
  double ms = 0.0;        // making the new renderer (device, pipelines, tables) and dropping the old
  uint32_t kept_records = 0;  // the records handed over
};

class ResizableRenderer {
 public:
  using Clock = std::chrono::steady_clock;
  // How long a size must stay the same before it becomes the render's (about ten frames at 60 fps).
  static constexpr Clock::duration k_settle = std::chrono::milliseconds(150);

  ResizableRenderer(const vk::ContextOptions& options, const Scene& scene, Size2 size);

  // The size wanted now (the layout's image). Returns true when the renderer was re-created for
  // it: the caller submits its current job again (the new renderer has none).
  bool want(Size2 size, Clock::time_point now);
  // The size of the renderer's images, which jobs must have.
  Size2 size() const { return debounce_.current(); }
  // The wanted size is the renderer's (no re-creation pending).
  bool settled() const { return debounce_.settled(); }

  uint64_t submit(const ViewJob& job);
  ShownImage snapshot() const;
  ProgressiveRenderer& current() { return *renderer_; }
  const std::vector<RendererChange>& changes() const { return changes_; }

 private:
  const vk::ContextOptions& options_;
  const Scene& scene_;
  std::unique_ptr<ProgressiveRenderer> renderer_;
  SizeDebounce debounce_;
  uint64_t job_base_ = 0;  // jobs of the renderers before this one
  uint64_t last_job_ = 0;  // this renderer's last generation
  std::vector<RendererChange> changes_;
};

}  // namespace icvk::view
