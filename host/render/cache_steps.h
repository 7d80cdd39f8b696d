// cache_steps.h: a cache method's render after the primary pass, as steps. The headless render
// runs them in order (host/ic/ic_render.cpp render_ic); the preview interleaves them with its
// slices of the direct pass and shows the image after each level of the build
// (host/view/progressive_renderer.cpp). A method's row in the method table makes them.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "render/render_passes.h"
#include "util/slice_budget.h"

namespace icvk {

class CacheSteps {
 public:
  virtual ~CacheSteps() = default;
  // The per-pixel pass whose mean the cache's light is added to, and its SamplePush flags; null
  // when the records hold all of the light (no per-pixel pass).
  virtual const vk::ComputePipeline* direct_pipeline() const = 0;
  virtual uint32_t direct_flags() const = 0;
  // Cuts the build's and the splat's dispatches to the budget (null: whole submissions).
  virtual void set_slice_budget(SliceBudget* budget) = 0;
  // Called after each finished level of the build; returning false stops it.
  virtual void set_level_hook(std::function<bool(uint32_t levels_done, uint32_t levels)> hook) = 0;
  // Pass 1: the records (from the options' initial records on); false when stopped.
  virtual bool build(RenderResult& r, const CacheProgress& progress) = 0;
  // The records so far (an interrupted build's included): the preview keeps them for the next view.
  virtual CacheRecords records() const = 0;
  // The weights' parameters (the preview's pixel inspector evaluates them on the CPU).
  virtual gpu::IcPush push() const = 0;
  // Pass 2: every pixel's interpolated value from the records so far; false when stopped.
  virtual bool splat(const std::function<bool()>& keep_going = {}) = 0;
  // The image from the last splat: r.color holds the per-pixel pass's mean (finish_images) and
  // becomes the final colour; the cache's layers, counts and overlay are filled in.
  virtual void resolve(const RenderAccumulators& acc, RenderResult& r) = 0;
};

using MakeCacheSteps = std::unique_ptr<CacheSteps> (*)(vk::Context& ctx, vk::PipelineLibrary& pipelines,
                                                       const SceneTables& tables, const gpu::FrameUniforms& frame,
                                                       RenderBuffers& buffers, const RenderOptions& options,
                                                       vk::TimingTable& timings);

}  // namespace icvk
