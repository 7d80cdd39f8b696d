// volume_cache.h: --method ic on a scene with participating media (docs/media.md, "Volumetric
// radiance caching"): the path tracer for the light that reaches the camera from surfaces (its camera
// rays' first flights only attenuate), and volumetric radiance records (Jarosz et al. 2008;
// shaders/shared/volume_cache.h) for the light the media scatter towards the camera, built coarse to
// fine at sites along the camera rays and interpolated while marching each camera ray.
#pragma once
#include "render/cache_steps.h"

namespace icvk {

// render_ic (ic/ic_render.h) for scenes with media.
void render_volume_ic(vk::Context& ctx, vk::PipelineLibrary& pipelines, const SceneTables& tables,
                      const gpu::FrameUniforms& frame, RenderBuffers& buffers, const RenderOptions& options,
                      uint64_t invocations, vk::TimingTable& timings, RenderAccumulators& acc, RenderResult& r,
                      const RenderProgress& progress, const CacheProgress& cache_progress);

}  // namespace icvk
