#include "render/ray_tracer.h"

#include <stdexcept>

#include "render/pass_shaders.h"
#include "shared/layout.h"

namespace icvk {

RayTracer::RayTracer(vk::Context& ctx, vk::PipelineLibrary& pipelines, const GpuBvhBuffers& bvh)
    : ctx_(ctx), pipelines_(pipelines), bvh_(bvh) {}

std::vector<gpu::RayHit> RayTracer::trace(const std::vector<gpu::RayDesc>& rays, bool any_hit, vk::TimingTable* timings) {
  if (rays.empty()) return {};
  vk::PipelineDesc desc;
  desc.shader = &pass_shader("passes/trace_rays");
  desc.bindings = {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                   VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
  desc.push_constant_size = sizeof(uint32_t);
  desc.constants = {{ICVK_SPEC_TRACE_ANY_HIT, any_hit ? 1u : 0u}};
  const vk::ComputePipeline& pipeline = pipelines_.get(desc);

  vk::Buffer ray_buffer(ctx_, rays.size() * sizeof(gpu::RayDesc), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                        vk::MemoryUse::DeviceLocal, "rays");
  ray_buffer.upload(ctx_, std::span<const gpu::RayDesc>(rays));
  vk::Buffer hit_buffer(ctx_, rays.size() * sizeof(gpu::RayHit), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                        vk::MemoryUse::DeviceLocal, "hits");
  uint32_t count = static_cast<uint32_t>(rays.size());
  vk::CommandBatch batch(ctx_, "trace rays", timings);
  batch.begin_pass(any_hit ? "trace any" : "trace closest");
  const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(pipeline, count);
  batch.dispatch(pipeline,
                 {bvh_.node_binding(), bvh_.triangle_binding(), vk::Binding::storage(ray_buffer),
                  vk::Binding::storage(hit_buffer)},
                 count, grid.x, grid.y);
  batch.end_pass();
  batch.submit_and_wait();
  return hit_buffer.download<gpu::RayHit>(ctx_, rays.size());
}

}  // namespace icvk
