#include "methods/renderer.h"

#include <chrono>

#include "methods/render_methods.h"
#include "render/frame_setup.h"
#include "shared/pixel_tiles.h"
#include "render/render_passes.h"
#include "util/fault.h"

namespace icvk {

RenderResult render_gpu(vk::Context& ctx, vk::PipelineLibrary& pipelines, const Scene& scene, const RenderOptions& options,
                        const RenderProgress& progress, const CacheProgress& cache_progress) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<const vk::ComputePipeline*> dispatched_before = dispatched_pipelines(pipelines);
  const MethodInfo& method = method_info(options.method);
  fault_phase("bvh");
  const SceneTables tables = build_scene_tables(scene);
  check_renders_media(method, tables.feature_mask, scene.source.filename().string());
  RenderResult r;
  if (progress && !progress(0, 0)) {  // a Ctrl-C while the BVH was built: no pass runs
    r.interrupted = true;
    return r;
  }
  const gpu::FrameUniforms frame = frame_uniforms(scene, tables, options);
  const uint32_t w = options.width, h = options.height;
  const size_t pixels = size_t{w} * h;
  const uint64_t invocations = gpu::tiled_invocations(w, h);
  check_image_fits(ctx, w, h);

  RenderBuffers buffers(ctx, tables, frame, pixels);
  const std::vector<vk::Binding> bindings = buffers.bindings();
  vk::TimingTable timings;
  r.compile_ms += run_primary_pass(ctx, pipelines, tables, bindings, invocations, timings);
  add_pass_time(r.passes, timings, "primary", 1);

  RenderAccumulators acc;
  if (method.render_cache) {
    method.render_cache(ctx, pipelines, tables, frame, buffers, options, invocations, timings, acc, r, progress,
                        cache_progress);
  } else {
    const SampleKernel kernel = sample_kernel(method, tables.feature_mask, scene.source.filename().string());
    const vk::ComputePipeline& sampler = render_pipeline(pipelines, kernel.kernel, tables.feature_mask, *kernel.bindings);
    const uint32_t samples = accumulate_samples(ctx, sampler, method.pass, buffers, buffers.sample_bindings(), options,
                                                invocations, timings, acc, r, progress);
    download_gbuffer(ctx, buffers, pixels, acc);
    finish_images(acc, w, h, samples, r);
    if (options.variance) finish_variance(acc, samples, r);
    add_pass_time(r.passes, timings, method.pass, samples);
  }
  r.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  r.device = ctx.info().name;
  r.textures = tables.textures;
  r.compiled = compiled_since(pipelines, dispatched_before);
  r.gpu_idle_ms = timings.idle_ms();
  return r;
}

}  // namespace icvk
