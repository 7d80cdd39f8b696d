#include "render/render_passes.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "render/pass_shaders.h"
#include "shared/features.h"
#include "shared/layout.h"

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
constexpr uint32_t k_min_variance_batches = 16;
constexpr uint32_t k_target_check_samples = 8;

}  // namespace

std::vector<vk::SpecConstant> switch_constants(const KernelSwitches& s) {
  // The scene's features: a kernel carries code only for what the scene has (no sky sampling
  // without a sky, no light list without emitters).
  std::vector<vk::SpecConstant> c = {{ICVK_SPEC_HAS_SKY, (s.features & gpu::k_feature_sky) ? 1u : 0u},
                                     {ICVK_SPEC_HAS_LIGHTS, (s.features & gpu::k_feature_lights) ? 1u : 0u},
                                     {ICVK_SPEC_HAS_NORMALS, (s.features & gpu::k_feature_normals) ? 1u : 0u}};
  // Glossy lobes only where the scene has them: a diffuse scene's pipelines are what they were.
  for (const auto& [id, bit] : {std::pair{ICVK_SPEC_HAS_CONDUCTOR, gpu::k_feature_conductor},
                                std::pair{ICVK_SPEC_HAS_PLASTIC, gpu::k_feature_plastic},
                                std::pair{ICVK_SPEC_HAS_PHONG, gpu::k_feature_phong},
                                std::pair{ICVK_SPEC_HAS_TEXTURES, gpu::k_feature_textures},
                                std::pair{ICVK_SPEC_HAS_NORMAL_MAPS, gpu::k_feature_normal_maps},
                                std::pair{ICVK_SPEC_HAS_MEDIA_GRID, gpu::k_feature_media_grid}}) {
    if ((s.features & bit) != 0u) c.push_back({static_cast<uint32_t>(id), 1u});
  }
  // The cache switches the kernel branches on (lib/ic_switches.glsl).
  if (s.ic_mask != 0u) {
    c.push_back({ICVK_SPEC_IC_FLAGS, s.ic_flags & s.ic_mask});
    c.push_back({ICVK_SPEC_IC_METRIC, s.ic_metric});
  }
  return c;
}

const std::vector<VkDescriptorType> k_render_bindings = {
    VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
    VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,       VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,       VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,       VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,       VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};

const std::vector<VkDescriptorType> k_media_render_bindings = [] {
  std::vector<VkDescriptorType> b = k_render_bindings;
  b.push_back(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);  // ICVK_BINDING_MEDIA
  b.push_back(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);  // ICVK_BINDING_ACCUM_VOLUME
  b.push_back(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);  // ICVK_BINDING_MEDIA_DATA
  return b;
}();

vk::Buffer image_buffer(vk::Context& ctx, size_t pixels, const char* name) {
  return vk::Buffer(ctx, pixels * sizeof(glm::vec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, name);
}

RenderBuffers::RenderBuffers(vk::Context& ctx, const SceneTables& t, const gpu::FrameUniforms& f, size_t pixels)
    : bvh(ctx, t.bvh),
      normals(ctx, VK_FORMAT_R32G32B32A32_UINT, t.shading_normals.size(), "shading normals"),
      materials(ctx, t.materials.size() * sizeof(gpu::GpuMaterial), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                vk::MemoryUse::DeviceLocal, "materials"),
      lights(ctx, t.lights.size() * sizeof(gpu::GpuLight), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal,
             "lights"),
      frame(ctx, sizeof(gpu::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, vk::MemoryUse::DeviceLocal,
            "frame uniforms"),
      gbuffer{image_buffer(ctx, pixels, "gbuffer position"), image_buffer(ctx, pixels, "gbuffer normal"),
              image_buffer(ctx, pixels, "gbuffer geometry"), image_buffer(ctx, pixels, "gbuffer albedo"),
              image_buffer(ctx, (t.feature_mask & gpu::k_feature_textures) ? pixels : 1, "gbuffer surface")},
      accum_color(image_buffer(ctx, pixels, "accumulated colour")),
      accum_direct(image_buffer(ctx, pixels, "accumulated direct")),
      has_media((t.feature_mask & gpu::k_feature_media) != 0u),
      media(ctx, t.media.size() * sizeof(gpu::GpuMedium), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal,
            "media"),
      accum_volume(image_buffer(ctx, has_media ? pixels : 1, "accumulated volume")),
      media_data(ctx, t.media_data.size() * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal,
                 "media data") {
  normals.buffer().upload(ctx, std::span<const glm::uvec4>(t.shading_normals));
  media.upload(ctx, std::span<const gpu::GpuMedium>(t.media));
  media_data.upload(ctx, std::span<const float>(t.media_data));
  materials.upload(ctx, std::span<const gpu::GpuMaterial>(t.materials));
  lights.upload(ctx, std::span<const gpu::GpuLight>(t.lights));
  frame.upload(ctx, &f, sizeof f);
}

std::vector<vk::Binding> RenderBuffers::bindings() const {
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
          vk::Binding::storage(gbuffer[4]),
          vk::Binding::storage(accum_color),
          vk::Binding::storage(accum_direct)};
}

std::vector<vk::Binding> RenderBuffers::sample_bindings() const {
  std::vector<vk::Binding> b = bindings();
  if (has_media) {
    b.push_back(vk::Binding::storage(media));
    b.push_back(vk::Binding::storage(accum_volume));
    b.push_back(vk::Binding::storage(media_data));
  }
  return b;
}

void check_image_fits(const vk::Context& ctx, uint32_t w, uint32_t h) {
  // Every per-pixel buffer is bound whole as a storage buffer: say so plainly when one is too big.
  const uint64_t image_bytes = uint64_t{w} * h * sizeof(glm::vec4);
  const uint64_t limit = ctx.info().max_storage_buffer_range;
  if (image_bytes > limit) {
    throw std::runtime_error("resolution " + std::to_string(w) + "x" + std::to_string(h) + " needs " +
                             std::to_string((image_bytes + (1u << 20) - 1) >> 20) + " MiB per image buffer, more than the " +
                             std::to_string(limit >> 20) + " MiB a storage buffer may span on " + ctx.info().name +
                             " (at most " + std::to_string(limit / sizeof(glm::vec4)) + " pixels)");
  }
}

const vk::ComputePipeline& render_pipeline(vk::PipelineLibrary& pipelines, const char* shader, uint32_t features,
                                           const std::vector<VkDescriptorType>& bindings, uint32_t push_size,
                                           const std::vector<vk::SpecConstant>& extra, uint32_t local_size_x) {
  return render_pipeline(pipelines, shader, KernelSwitches{features}, bindings, push_size, extra, local_size_x);
}

const vk::ComputePipeline& render_pipeline(vk::PipelineLibrary& pipelines, const char* shader, const KernelSwitches& switches,
                                           const std::vector<VkDescriptorType>& bindings, uint32_t push_size,
                                           const std::vector<vk::SpecConstant>& extra, uint32_t local_size_x) {
  vk::PipelineDesc desc;
  desc.shader = &pass_shader(shader);
  desc.bindings = bindings;
  desc.push_constant_size = push_size;
  desc.local_size_x = local_size_x;
  desc.constants = switch_constants(switches);
  desc.constants.insert(desc.constants.end(), extra.begin(), extra.end());
  return pipelines.get(desc);
}

std::vector<const vk::ComputePipeline*> dispatched_pipelines(const vk::PipelineLibrary& pipelines) {
  std::vector<const vk::ComputePipeline*> out;
  for (const vk::ComputePipeline* p : pipelines.all())
    if (p->dispatched()) out.push_back(p);
  return out;
}

std::vector<CompiledPipeline> compiled_since(const vk::PipelineLibrary& pipelines,
                                             const std::vector<const vk::ComputePipeline*>& before) {
  std::vector<CompiledPipeline> out;
  for (const vk::ComputePipeline* p : dispatched_pipelines(pipelines))
    if (std::find(before.begin(), before.end(), p) == before.end())
      out.push_back({p->name(), p->constants(), p->first_dispatch_ms()});
  return out;
}

void add_pass_time(std::vector<PassTime>& passes, const vk::TimingTable& timings, const std::string& name,
                   uint32_t dispatches) {
  PassTime p;
  p.name = name;
  p.dispatches = dispatches;
  if (const vk::PassTiming* t = timings.find(name)) p.ms = t->total_ms;
  passes.push_back(p);
}

double run_primary_pass(vk::Context& ctx, vk::PipelineLibrary& pipelines, const SceneTables& tables,
                        std::span<const vk::Binding> bindings, uint64_t invocations, vk::TimingTable& timings) {
  const vk::ComputePipeline& primary = render_pipeline(pipelines, "passes/primary", tables.feature_mask);
  // Its wall time beyond the GPU time is mostly the first-dispatch pipeline compilation
  // (lavapipe compiles there, not at pipeline creation).
  const Clock::time_point t0 = Clock::now();
  const double gpu_before = timings.total_ms();
  vk::CommandBatch batch(ctx, "render setup", &timings);
  batch.begin_pass("primary");
  gpu::SamplePush push{};
  const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(primary, invocations);
  batch.dispatch(primary, bindings, push, grid.x, grid.y);
  batch.end_pass();
  batch.submit_and_wait();
  return std::max(0.0, ms_since(t0) - (timings.total_ms() - gpu_before));
}

uint32_t samples_per_batch(const RenderOptions& options, size_t pixels) {
  if (options.samples_per_submission > 0) return std::min(options.samples_per_submission, k_max_samples_per_batch);
  return static_cast<uint32_t>(std::clamp<uint64_t>(k_pixel_samples_per_batch / pixels, 1, k_max_samples_per_batch));
}

uint32_t accumulate_samples(vk::Context& ctx, const vk::ComputePipeline& sampler, const char* pass, RenderBuffers& buffers,
                            std::span<const vk::Binding> bindings, const RenderOptions& options, uint64_t invocations,
                            vk::TimingTable& timings, RenderAccumulators& acc, RenderResult& r,
                            const RenderProgress& progress, uint32_t sample_flags) {
  const size_t pixels = size_t{options.width} * options.height;
  acc.color.assign(pixels, glm::dvec4(0.0));
  acc.direct.assign(pixels, glm::dvec4(0.0));
  // The volume AOV: only the media kernel (which binds it) writes it.
  const bool volume = bindings.size() == k_media_render_bindings.size() && buffers.has_media;
  if (volume) acc.volume.assign(pixels, glm::dvec4(0.0));
  // Each batch sums at most k_max_samples_per_batch samples in float on the GPU; the host adds the
  // batch sums in double.
  const uint32_t per_batch = samples_per_batch(options, pixels);
  uint32_t per_submission = per_batch;
  // Variance from batch means needs batches: at least k_min_variance_batches of them.
  if (options.variance) per_submission = std::max(1u, std::min(per_batch, options.spp / k_min_variance_batches));
  // Towards a target error, small submissions: the check runs after each, from the 16th on.
  if (options.target_rel_error > 0) per_submission = std::min(per_submission, k_target_check_samples);
  uint32_t samples = 0, batches = 0;
  while (samples < options.spp) {
    const uint32_t count = std::min(per_submission, options.spp - samples);
    const double gpu_before = timings.total_ms();
    const Clock::time_point t0 = Clock::now();
    {
      vk::CommandBatch batch(ctx, "render samples", &timings);
      batch.fill_buffer(buffers.accum_color, 0u);
      batch.fill_buffer(buffers.accum_direct, 0u);
      if (volume) batch.fill_buffer(buffers.accum_volume, 0u);
      batch.barrier();
      batch.begin_pass(pass);
      const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(sampler, invocations);
      for (uint32_t k = 0; k < count; ++k) {
        // One sample per dispatch: a pixel's sum is read and written by one invocation per
        // dispatch, and dispatches are ordered by the barrier, so sums are deterministic.
        if (k > 0) batch.barrier();
        gpu::SamplePush push{samples + k, 1u, sample_flags, 0u};
        batch.dispatch(sampler, bindings, push, grid.x, grid.y);
      }
      batch.end_pass();
      batch.submit_and_wait();
    }
    const std::vector<glm::vec4> color_batch = buffers.accum_color.download<glm::vec4>(ctx, pixels);
    const std::vector<glm::vec4> direct_batch = buffers.accum_direct.download<glm::vec4>(ctx, pixels);
    add_sums(acc.color, color_batch);
    add_sums(acc.direct, direct_batch);
    if (volume) add_sums(acc.volume, buffers.accum_volume.download<glm::vec4>(ctx, pixels));
    if (options.variance) add_batch_moments(acc, color_batch, direct_batch, count);
    if (batches == 0) r.compile_ms += std::max(0.0, ms_since(t0) - (timings.total_ms() - gpu_before));
    ++batches;
    samples += count;
    if (progress && !progress(samples, rays_traced(acc.color)) && samples < options.spp) {
      r.interrupted = true;
      break;
    }
    if (options.target_rel_error > 0 && batches >= k_min_variance_batches &&
        image_rel_std_error(acc, samples) <= options.target_rel_error)
      break;
  }
  return samples;
}

void download_gbuffer(vk::Context& ctx, const RenderBuffers& buffers, size_t pixels, RenderAccumulators& acc) {
  acc.position_depth = buffers.gbuffer[0].download<glm::vec4>(ctx, pixels);
  acc.normal_material = buffers.gbuffer[1].download<glm::vec4>(ctx, pixels);
  acc.geometry_cone = buffers.gbuffer[2].download<glm::vec4>(ctx, pixels);
  acc.albedo_emission = buffers.gbuffer[3].download<glm::vec4>(ctx, pixels);
}

}  // namespace icvk
