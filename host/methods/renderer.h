// renderer.h: renders a scene on the GPU with any method of the method table
// (methods/render_methods.h): the primary pass (G-buffer: albedo, normal, depth AOVs), then either
// a per-pixel sample method (the path tracer or the direct pass, one sample per pixel per dispatch)
// or a cache method's render, with every pass timed by GPU timestamps. Only the passes and code
// paths the scene needs run (SceneFeatures select specialization constants).
#pragma once
#include "render/render_types.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace icvk {

RenderResult render_gpu(vk::Context& ctx, vk::PipelineLibrary& pipelines, const Scene& scene, const RenderOptions& options,
                        const RenderProgress& progress = {}, const CacheProgress& cache_progress = {});

}  // namespace icvk
