// ic_render.h: the irradiance-cache render (method ic) after the primary pass: the direct pass,
// the two-pass cache build (host/ic/cache_builder.h), the final splat and the resolve. The steps
// after the direct pass are the method's CacheSteps (render/cache_steps.h), which the preview
// runs one level at a time.
#pragma once
#include "render/cache_steps.h"

namespace icvk {

void render_ic(vk::Context& ctx, vk::PipelineLibrary& pipelines, const SceneTables& tables, const gpu::FrameUniforms& frame,
               RenderBuffers& buffers, const RenderOptions& options, uint64_t invocations, vk::TimingTable& timings,
               RenderAccumulators& acc, RenderResult& r, const RenderProgress& progress,
               const CacheProgress& cache_progress);

std::unique_ptr<CacheSteps> make_ic_steps(vk::Context& ctx, vk::PipelineLibrary& pipelines, const SceneTables& tables,
                                          const gpu::FrameUniforms& frame, RenderBuffers& buffers,
                                          const RenderOptions& options, vk::TimingTable& timings);

}  // namespace icvk
