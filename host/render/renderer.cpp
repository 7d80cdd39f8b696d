#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>

#include "render/frame_setup.h"
#include "render/gpu_bvh_buffers.h"
#include "render/pass_shaders.h"
#include "render/render_output.h"
#include "render/scene_tables.h"
#include "shared/features.h"
#include "shared/layout.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/timing.h"

namespace icvk {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Samples per submission: about 2^20 pixel-samples (a second or two on lavapipe, far below the
// fence timeout), at most 64. The GPU sums a submission's samples in float and the host adds the
// sums in double, so the split into submissions changes the rounding: it depends only on the
// image size, never on timing, or the same seed would not give the same image.
constexpr uint64_t k_pixel_samples_per_batch = uint64_t{1} << 20;
constexpr uint32_t k_max_samples_per_batch = 64;

// Every render kernel binds the same twelve descriptors (shaders/shared/layout.h), whether it
// reads them or not: one binding list serves the primary, path-tracing and direct passes.
const std::vector<VkDescriptorType> k_render_bindings = {
    VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
    VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,       VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,       VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,       VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,       VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};

// The scene and per-render buffers on the GPU.
struct RenderBuffers {
  GpuBvhBuffers bvh;
  vk::TexelBuffer normals;
  vk::Buffer materials, lights, frame;
  vk::Buffer gbuffer[4];  // position_depth, normal_material, geometry_cone, albedo_emission
  vk::Buffer accum_color, accum_direct;

  RenderBuffers(vk::Context& ctx, const SceneTables& t, const gpu::FrameUniforms& f, size_t pixels)
      : bvh(ctx, t.bvh),
        normals(ctx, VK_FORMAT_R32G32B32A32_UINT, t.shading_normals.size(), "shading normals"),
        materials(ctx, t.materials.size() * sizeof(gpu::GpuMaterial), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                  vk::MemoryUse::DeviceLocal, "materials"),
        lights(ctx, t.lights.size() * sizeof(gpu::GpuLight), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
               vk::MemoryUse::DeviceLocal, "lights"),
        frame(ctx, sizeof(gpu::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, vk::MemoryUse::DeviceLocal,
              "frame uniforms"),
        gbuffer{image(ctx, pixels, "gbuffer position"), image(ctx, pixels, "gbuffer normal"),
                image(ctx, pixels, "gbuffer geometry"), image(ctx, pixels, "gbuffer albedo")},
        accum_color(image(ctx, pixels, "accumulated colour")),
        accum_direct(image(ctx, pixels, "accumulated direct")) {
    normals.buffer().upload(ctx, std::span<const glm::uvec4>(t.shading_normals));
    materials.upload(ctx, std::span<const gpu::GpuMaterial>(t.materials));
    lights.upload(ctx, std::span<const gpu::GpuLight>(t.lights));
    frame.upload(ctx, &f, sizeof f);
  }

  static vk::Buffer image(vk::Context& ctx, size_t pixels, const char* name) {
    return vk::Buffer(ctx, pixels * sizeof(glm::vec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal,
                      name);
  }

  std::vector<vk::Binding> bindings() const {
    return {bvh.node_binding(),
            bvh.triangle_binding(),
            vk::Binding::texel(normals),
            vk::Binding::storage(materials),
            vk::Binding::storage(lights),
            vk::Binding::uniform(frame),
            vk::Binding::storage(gbuffer[0]),
            vk::Binding::storage(gbuffer[1]),
            vk::Binding::storage(gbuffer[2]),
            vk::Binding::storage(gbuffer[3]),
            vk::Binding::storage(accum_color),
            vk::Binding::storage(accum_direct)};
  }
};

// The scene's features as specialization constants: a kernel carries code only for what the
// scene has (no sky sampling without a sky, no light list without emitters).
std::vector<vk::SpecConstant> feature_constants(uint32_t mask) {
  return {{ICVK_SPEC_HAS_SKY, (mask & gpu::k_feature_sky) ? 1u : 0u},
          {ICVK_SPEC_HAS_LIGHTS, (mask & gpu::k_feature_lights) ? 1u : 0u},
          {ICVK_SPEC_HAS_NORMALS, (mask & gpu::k_feature_normals) ? 1u : 0u}};
}

const vk::ComputePipeline& render_pipeline(vk::PipelineLibrary& pipelines, const char* shader, uint32_t features) {
  vk::PipelineDesc desc;
  desc.shader = &pass_shader(shader);
  desc.bindings = k_render_bindings;
  desc.push_constant_size = sizeof(gpu::SamplePush);
  desc.constants = feature_constants(features);
  return pipelines.get(desc);
}

void add_pass_time(std::vector<PassTime>& passes, const vk::TimingTable& timings, const std::string& name,
                   uint32_t dispatches) {
  PassTime p;
  p.name = name;
  p.dispatches = dispatches;
  if (const vk::PassTiming* t = timings.find(name)) p.ms = t->total_ms;
  passes.push_back(p);
}

}  // namespace

RenderResult render_gpu(vk::Context& ctx, vk::PipelineLibrary& pipelines, const Scene& scene, const RenderOptions& options,
                        const RenderProgress& progress) {
  const Clock::time_point start = Clock::now();
  const SceneTables tables = build_scene_tables(scene);
  const gpu::FrameUniforms frame = frame_uniforms(scene, tables, options);
  const uint32_t w = options.width, h = options.height;
  const size_t pixels = size_t{w} * h;
  // Whole 8x8 tiles (shared/path_tracer.h tiled_pixel): invocations past the image return at once.
  const uint64_t invocations = uint64_t{(w + 7) / 8} * ((h + 7) / 8) * 64;

  // Every per-pixel buffer is bound whole as a storage buffer: say so plainly when one is too big.
  const uint64_t image_bytes = uint64_t{pixels} * sizeof(glm::vec4);
  const uint64_t limit = ctx.info().max_storage_buffer_range;
  if (image_bytes > limit) {
    throw std::runtime_error("resolution " + std::to_string(w) + "x" + std::to_string(h) + " needs " +
                             std::to_string((image_bytes + (1u << 20) - 1) >> 20) + " MiB per image buffer, more than the " +
                             std::to_string(limit >> 20) + " MiB a storage buffer may span on " + ctx.info().name +
                             " (at most " + std::to_string(limit / sizeof(glm::vec4)) + " pixels)");
  }
  RenderBuffers buffers(ctx, tables, frame, pixels);
  const std::vector<vk::Binding> bindings = buffers.bindings();
  const vk::ComputePipeline& primary = render_pipeline(pipelines, "passes/primary", tables.feature_mask);
  const bool direct = options.method == RenderMethod::Direct;
  const char* sample_pass = direct ? "direct" : "pathtrace";
  const vk::ComputePipeline& sampler =
      render_pipeline(pipelines, direct ? "passes/direct" : "passes/pathtrace", tables.feature_mask);

  RenderResult r;
  vk::TimingTable timings;
  {
    // The G-buffer. Its wall time beyond the GPU time is mostly the first-dispatch pipeline
    // compilation (lavapipe compiles there, not at pipeline creation).
    const Clock::time_point t0 = Clock::now();
    vk::CommandBatch batch(ctx, "render setup", &timings);
    batch.begin_pass("primary");
    gpu::SamplePush push{};
    const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(primary, invocations);
    batch.dispatch(primary, std::span<const vk::Binding>(bindings), push, grid.x, grid.y);
    batch.end_pass();
    batch.submit_and_wait();
    r.compile_ms += std::max(0.0, ms_since(t0) - timings.total_ms());
  }

  // Each batch sums at most k_max_samples_per_batch samples in float on the GPU; the host adds the
  // batch sums in double.
  RenderAccumulators acc;
  acc.color.assign(pixels, glm::dvec4(0.0));
  acc.direct.assign(pixels, glm::dvec4(0.0));
  const uint32_t per_batch =
      options.samples_per_submission > 0
          ? std::min(options.samples_per_submission, k_max_samples_per_batch)
          : static_cast<uint32_t>(std::clamp<uint64_t>(k_pixel_samples_per_batch / pixels, 1, k_max_samples_per_batch));
  uint32_t samples = 0, batches = 0;
  while (samples < options.spp) {
    const uint32_t count = std::min(per_batch, options.spp - samples);
    const double gpu_before = timings.total_ms();
    const Clock::time_point t0 = Clock::now();
    {
      vk::CommandBatch batch(ctx, "render samples", &timings);
      batch.fill_buffer(buffers.accum_color, 0u);
      batch.fill_buffer(buffers.accum_direct, 0u);
      batch.barrier();
      batch.begin_pass(sample_pass);
      const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(sampler, invocations);
      for (uint32_t k = 0; k < count; ++k) {
        // One sample per dispatch: a pixel's sum is read and written by one invocation per
        // dispatch, and dispatches are ordered by the barrier, so sums are deterministic.
        if (k > 0) batch.barrier();
        gpu::SamplePush push{samples + k, 1u, 0u, 0u};
        batch.dispatch(sampler, std::span<const vk::Binding>(bindings), push, grid.x, grid.y);
      }
      batch.end_pass();
      batch.submit_and_wait();
    }
    add_sums(acc.color, buffers.accum_color.download<glm::vec4>(ctx, pixels));
    add_sums(acc.direct, buffers.accum_direct.download<glm::vec4>(ctx, pixels));
    const double batch_wall_ms = ms_since(t0);
    const double batch_gpu_ms = timings.total_ms() - gpu_before;
    if (batches == 0) r.compile_ms += std::max(0.0, batch_wall_ms - batch_gpu_ms);
    ++batches;
    samples += count;
    if (progress) {
      if (!progress(samples, rays_traced(acc.color)) && samples < options.spp) {
        r.interrupted = true;
        break;
      }
    }
  }

  acc.position_depth = buffers.gbuffer[0].download<glm::vec4>(ctx, pixels);
  acc.normal_material = buffers.gbuffer[1].download<glm::vec4>(ctx, pixels);
  acc.geometry_cone = buffers.gbuffer[2].download<glm::vec4>(ctx, pixels);
  acc.albedo_emission = buffers.gbuffer[3].download<glm::vec4>(ctx, pixels);
  finish_images(acc, w, h, samples, r);

  add_pass_time(r.passes, timings, "primary", 1);
  add_pass_time(r.passes, timings, sample_pass, samples);
  r.wall_ms = ms_since(start);
  r.device = ctx.info().name;
  return r;
}

}  // namespace icvk
