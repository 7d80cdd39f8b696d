// render_passes.h: the pieces every GPU render is made of, shared by the path tracer and direct
// renders (host/methods/renderer.cpp) and the irradiance-cache render (host/ic/ic_render.cpp): the scene and
// per-pixel buffers, the feature-specialized pipelines, and the progressive sample loop.
#pragma once
#include <span>
#include <string>
#include <vector>

#include "render/gpu_bvh_buffers.h"
#include "render/render_output.h"
#include "render/render_types.h"
#include "render/scene_tables.h"
#include "vk/buffer.h"
#include "vk/context.h"
#include "vk/commands.h"
#include "vk/pipeline.h"
#include "vk/timing.h"

namespace icvk {

// Every render kernel binds the same thirteen descriptors (shaders/shared/layout.h), whether it
// reads them or not: one binding list serves the primary, path-tracing and direct passes.
extern const std::vector<VkDescriptorType> k_render_bindings;
// The media kernels (passes/pathtrace_media.comp) bind those and three more: the media, the
// volume AOV's sums and the media data (density grids).
extern const std::vector<VkDescriptorType> k_media_render_bindings;

// The scene and per-render buffers on the GPU.
struct RenderBuffers {
  GpuBvhBuffers bvh;
  vk::TexelBuffer normals;
  vk::Buffer materials, lights, frame;
  // position_depth, normal_material, geometry_cone, albedo_emission, surface (UV: a pixel-sized
  // buffer only in scenes with textures, else one texel that no kernel reads)
  vk::Buffer gbuffer[5];
  vk::Buffer accum_color, accum_direct;
  // The media (GpuMedium[]) and the volume AOV's sums: pixel-sized only in a scene with media.
  bool has_media = false;
  vk::Buffer media, accum_volume, media_data;

  RenderBuffers(vk::Context& ctx, const SceneTables& t, const gpu::FrameUniforms& f, size_t pixels);
  std::vector<vk::Binding> bindings() const;
  // What a sample kernel binds: bindings(), and in a scene with media the media kernels' two more.
  std::vector<vk::Binding> sample_bindings() const;
};

// A pixel-sized vec4 storage buffer.
vk::Buffer image_buffer(vk::Context& ctx, size_t pixels, const char* name);

// Throws a clear error when a per-pixel vec4 buffer of this image would exceed the device's
// storage-buffer range.
void check_image_fits(const vk::Context& ctx, uint32_t width, uint32_t height);

// Every switch a kernel folds at pipeline creation, made in one place: the scene's features
// (k_feature_*: code for what the scene has, nothing else) and, for the cache kernels, the cache
// switches within `ic_mask` (k_ic_*_switches, shared/ic_common.h) and the metric. Pipelines are
// keyed by these constants (vk::PipelineLibrary), so each combination compiles once per process.
struct KernelSwitches {
  uint32_t features = 0;
  uint32_t ic_flags = 0;
  uint32_t ic_mask = 0;  // 0: not a cache kernel
  uint32_t ic_metric = 0;
};
std::vector<vk::SpecConstant> switch_constants(const KernelSwitches& s);

// The kernel `shader` specialized for the scene's features (k_feature_* mask) plus `extra` constants.
const vk::ComputePipeline& render_pipeline(vk::PipelineLibrary& pipelines, const char* shader, uint32_t features,
                                           const std::vector<VkDescriptorType>& bindings = k_render_bindings,
                                           uint32_t push_size = sizeof(gpu::SamplePush),
                                           const std::vector<vk::SpecConstant>& extra = {},
                                           uint32_t local_size_x = ICVK_DEFAULT_LOCAL_SIZE_X);
// The same with the cache switches too (a cache kernel: `switches.ic_mask` non-zero).
const vk::ComputePipeline& render_pipeline(vk::PipelineLibrary& pipelines, const char* shader, const KernelSwitches& switches,
                                           const std::vector<VkDescriptorType>& bindings, uint32_t push_size,
                                           const std::vector<vk::SpecConstant>& extra, uint32_t local_size_x);

// The pipelines of `pipelines` dispatched so far, and those dispatched since `before` as the
// render statistics list them (kernel, constants, first-dispatch cost).
std::vector<const vk::ComputePipeline*> dispatched_pipelines(const vk::PipelineLibrary& pipelines);
std::vector<CompiledPipeline> compiled_since(const vk::PipelineLibrary& pipelines,
                                             const std::vector<const vk::ComputePipeline*>& before);

// Appends the timing table's total for `name` to `passes`.
void add_pass_time(std::vector<PassTime>& passes, const vk::TimingTable& timings, const std::string& name,
                   uint32_t dispatches);

// The primary pass: fills the G-buffer. Returns the wall time spent beyond the GPU time (pipeline
// compilation at the first dispatch, on lavapipe).
double run_primary_pass(vk::Context& ctx, vk::PipelineLibrary& pipelines, const SceneTables& tables,
                        std::span<const vk::Binding> bindings, uint64_t invocations, vk::TimingTable& timings);

// Samples a submission of the sample passes sums in float before the host adds it in double (the
// headless render's groups; the preview adds its one-sample slices in the same groups).
uint32_t samples_per_batch(const RenderOptions& options, size_t pixels);

// Adds options.spp samples of `pass` (kernel `shader`) into acc.color/acc.direct, a submission of
// several one-sample dispatches at a time. Returns the samples done (fewer when progress said stop).
// sample_flags go to the kernel as SamplePush.flags (the direct pass's k_sample_glossy_indirect).
uint32_t accumulate_samples(vk::Context& ctx, const vk::ComputePipeline& sampler, const char* pass, RenderBuffers& buffers,
                            std::span<const vk::Binding> bindings, const RenderOptions& options, uint64_t invocations,
                            vk::TimingTable& timings, RenderAccumulators& acc, RenderResult& r,
                            const RenderProgress& progress, uint32_t sample_flags = 0);

// Downloads the G-buffer into acc.
void download_gbuffer(vk::Context& ctx, const RenderBuffers& buffers, size_t pixels, RenderAccumulators& acc);

}  // namespace icvk
