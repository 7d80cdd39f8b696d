// gpu_bvh_buffers.h: the packed BVH (src/accel/gpu_bvh.h) uploaded as two RGBA32UI uniform texel
// buffers, bound at ICVK_BINDING_BVH_NODES / ICVK_BINDING_BVH_TRIANGLES by every tracing kernel.
#pragma once
#include "accel/gpu_bvh.h"
#include "vk/buffer.h"
#include "vk/commands.h"

namespace icvk {

struct GpuBvhBuffers {
  vk::TexelBuffer nodes;
  vk::TexelBuffer triangles;

  GpuBvhBuffers(vk::Context& ctx, const GpuBvh& bvh);
  vk::Binding node_binding() const { return vk::Binding::texel(nodes); }
  vk::Binding triangle_binding() const { return vk::Binding::texel(triangles); }
};

}  // namespace icvk
