#include "render/gpu_bvh_buffers.h"

#include <span>

namespace icvk {

GpuBvhBuffers::GpuBvhBuffers(vk::Context& ctx, const GpuBvh& bvh)
    : nodes(ctx, VK_FORMAT_R32G32B32A32_UINT, bvh.nodes.size(), "bvh nodes"),
      triangles(ctx, VK_FORMAT_R32G32B32A32_UINT, bvh.triangles.size(), "bvh triangles") {
  nodes.buffer().upload(ctx, std::span<const glm::uvec4>(bvh.nodes));
  triangles.buffer().upload(ctx, std::span<const glm::uvec4>(bvh.triangles));
}

}  // namespace icvk
