// sample_slicer.h: the preview's per-pixel samples (the path tracer, the cache's direct pass). One
// sample at a time, each cut into slices of the image that fit the frame budget (SamplePush::
// invocation_first), so that a camera move waits for one slice at most. The host adds the samples
// in float in the headless render's groups (samples_per_batch: accumulate_samples sums that many
// per submission in float on the GPU, then in double), so the finished image has its bits.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "render/render_passes.h"
#include "util/slice_budget.h"

namespace icvk::view {

class SampleSlicer {
 public:
  SampleSlicer(vk::Context& ctx, RenderBuffers& buffers, const vk::ComputePipeline& kernel, const char* pass,
               uint32_t sample_flags, const RenderOptions& options, vk::TimingTable& timings, SliceBudget& budget);

  // Adds the next sample, slice by slice. Returns false, adding nothing, when keep_going said stop
  // between two slices.
  bool add_sample(const std::function<bool()>& keep_going);
  uint32_t samples() const { return samples_; }
  uint32_t spp() const { return spp_; }
  bool done() const { return samples_ >= spp_; }
  // acc.color and acc.direct = the sums so far (the finished groups and the group in progress).
  void shown(RenderAccumulators& acc) const;
  const char* pass() const { return pass_; }

 private:
  vk::Context& ctx_;
  RenderBuffers& buffers_;
  const vk::ComputePipeline& kernel_;
  const char* pass_;
  uint32_t flags_, spp_, group_;
  size_t pixels_;
  uint64_t invocations_;
  vk::TimingTable& timings_;
  SliceBudget& budget_;
  uint32_t samples_ = 0, in_group_ = 0;
  std::vector<glm::dvec4> color_, direct_;            // finished groups, in double
  std::vector<glm::vec4> group_color_, group_direct_;  // the group in progress, in float
};

}  // namespace icvk::view
