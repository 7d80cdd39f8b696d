// gpu_bvh.h: the scene's triangles and BVH packed as texels (shaders/shared/bvh_layout.h), ready
// to upload as uniform texel buffers and to traverse on the CPU (src/accel/cpu_trace.h).
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "accel/bvh_build.h"

namespace icvk {

struct GpuBvhStats {
  uint32_t bvh2_nodes = 0;
  uint32_t nodes = 0;            // 4-wide nodes
  uint32_t leaves = 0;
  uint32_t max_depth = 0;        // of the 4-wide tree, root = 1
  uint32_t max_stack = 0;        // worst-case traversal stack entries (<= k_bvh_stack_size)
  float sah_cost = 0.0f;         // of the binary tree
  double build_ms = 0.0;         // binary build
  double pack_ms = 0.0;          // collapse, quantization and packing
};

struct GpuBvh {
  std::vector<glm::uvec4> nodes;      // k_bvh_node_texels per node, root first
  std::vector<glm::uvec4> triangles;  // k_bvh_triangle_texels per triangle, in leaf order
  GpuBvhStats stats;
};

// Builds over a triangle soup (positions: 3 per triangle, none degenerate) with per-triangle
// material ids. Throws std::runtime_error if the scene is too large for the packing (2^29
// triangles) or its tree would overflow the traversal stack.
GpuBvh build_gpu_bvh(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& material_ids,
                     const BvhBuildSettings& settings = {});

// The exact box a packed node gives child `k` (dequantized as the kernels do), for tests.
struct Aabb;
Aabb packed_child_box(const GpuBvh& bvh, uint32_t node, uint32_t k);

}  // namespace icvk
