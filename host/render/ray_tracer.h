// ray_tracer.h: traces a batch of rays on the GPU with the trace_rays kernel: the traversal tests'
// and the traversal benchmark's way in (passes trace from their own kernels).
#pragma once
#include <vector>

#include "render/gpu_bvh_buffers.h"
#include "shared/types.h"
#include "vk/pipeline.h"
#include "vk/timing.h"

namespace icvk {

class RayTracer {
 public:
  RayTracer(vk::Context& ctx, vk::PipelineLibrary& pipelines, const GpuBvhBuffers& bvh);

  // Closest hits, or with any_hit occlusion (prim 0 if blocked, k_no_hit if not). The pass is timed
  // into `timings` as "trace closest" / "trace any".
  std::vector<gpu::RayHit> trace(const std::vector<gpu::RayDesc>& rays, bool any_hit, vk::TimingTable* timings = nullptr);

 private:
  vk::Context& ctx_;
  vk::PipelineLibrary& pipelines_;
  const GpuBvhBuffers& bvh_;
};

}  // namespace icvk
