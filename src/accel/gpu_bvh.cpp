// gpu_bvh.cpp: collapse the binary SAH tree into 4-wide nodes, quantize child boxes conservatively,
// and pack nodes and triangles in the texel layout of shaders/shared/bvh_layout.h.
#include "accel/gpu_bvh.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "accel/aabb.h"
#include "shared/bvh_layout.h"

namespace icvk {
namespace {

using gpu::k_bvh_kind_inner;
using gpu::k_bvh_max_leaf_triangles;
using gpu::k_bvh_width;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The up to 4 binary-tree nodes that become one wide node's children: starting from the two
// children, the inner child of largest area is replaced by its own two until there are 4
// (the usual greedy collapse; order is kept, so siblings stay spatially adjacent).
std::vector<uint32_t> wide_children(const Bvh2& bvh, uint32_t node) {
  const Bvh2Node& n = bvh.nodes[node];
  std::vector<uint32_t> kids = {n.child[0], n.child[1]};
  while (kids.size() < k_bvh_width) {
    int best = -1;
    float best_area = -1.0f;
    for (size_t i = 0; i < kids.size(); ++i) {
      const Bvh2Node& c = bvh.nodes[kids[i]];
      if (!c.is_leaf() && c.bounds.half_area() > best_area) {
        best_area = c.bounds.half_area();
        best = static_cast<int>(i);
      }
    }
    if (best < 0) break;
    const Bvh2Node& c = bvh.nodes[kids[static_cast<size_t>(best)]];
    uint32_t a = c.child[0];
    uint32_t b = c.child[1];
    kids[static_cast<size_t>(best)] = a;
    kids.insert(kids.begin() + best + 1, b);
  }
  return kids;
}

float plane(float origin, uint32_t q, float step) {
  // What the kernels compute: q * step is exact, so one rounding, with or without fma.
  return origin + static_cast<float>(q) * step;
}

// Grid step 2^(e-127) and per-child quantized [lo, hi] along one axis such that every dequantized
// box contains the exact one.
struct AxisQuantization {
  uint32_t biased_exponent = 0;
  uint32_t lo[4] = {0, 0, 0, 0};
  uint32_t hi[4] = {0, 0, 0, 0};
};

AxisQuantization quantize_axis(float origin, float node_hi, const std::vector<Aabb>& boxes, int axis) {
  AxisQuantization out;
  double extent = static_cast<double>(node_hi) - static_cast<double>(origin);
  int e = 1;  // smallest normal step
  if (extent > 0.0) {
    int exp2 = 0;
    std::frexp(extent / 255.0, &exp2);  // extent/255 = m * 2^exp2, m in [0.5, 1)
    e = std::max(1, exp2 + 127);
  }
  for (;; ++e) {
    if (e > 254) throw std::runtime_error("BVH packing: a node box is too large to quantize");
    float step = std::bit_cast<float>(static_cast<uint32_t>(e) << 23);
    bool fits = true;
    for (size_t k = 0; k < boxes.size() && fits; ++k) {
      float lo = boxes[k].lo[axis];
      float hi = boxes[k].hi[axis];
      const double o = static_cast<double>(origin);
      const double s = static_cast<double>(step);
      double ql = std::floor((static_cast<double>(lo) - o) / s);
      uint32_t qlo = static_cast<uint32_t>(std::clamp(ql, 0.0, 255.0));
      while (qlo > 0 && plane(origin, qlo, step) > lo) --qlo;
      double qh = std::ceil((static_cast<double>(hi) - o) / s);
      uint32_t qhi = static_cast<uint32_t>(std::clamp(qh, 0.0, 256.0));
      while (qhi <= 255 && plane(origin, qhi, step) < hi) ++qhi;
      if (qhi > 255 || plane(origin, qlo, step) > lo) {
        fits = false;
        break;
      }
      out.lo[k] = qlo;
      out.hi[k] = qhi;
    }
    if (fits) {
      out.biased_exponent = static_cast<uint32_t>(e);
      return out;
    }
  }
}

uint32_t pack_bytes(const uint32_t b[4]) { return b[0] | (b[1] << 8) | (b[2] << 16) | (b[3] << 24); }

glm::uvec4 triangle_texel(glm::vec3 v, uint32_t w) {
  return {std::bit_cast<uint32_t>(v.x), std::bit_cast<uint32_t>(v.y), std::bit_cast<uint32_t>(v.z), w};
}

}  // namespace

GpuBvh build_gpu_bvh(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& material_ids,
                     const BvhBuildSettings& settings_in) {
  const size_t triangle_count = material_ids.size();
  if (positions.size() != 3 * triangle_count)
    throw std::invalid_argument("build_gpu_bvh: 3 positions per triangle expected");
  if (triangle_count == 0) throw std::invalid_argument("build_gpu_bvh: no triangles");
  if (triangle_count >= gpu::k_bvh_max_triangles)
    throw std::runtime_error("scene has " + std::to_string(triangle_count) + " triangles; the BVH packing holds at most " +
                             std::to_string(gpu::k_bvh_max_triangles - 1));

  BvhBuildSettings settings = settings_in;
  settings.max_leaf_size = std::min(settings.max_leaf_size, k_bvh_max_leaf_triangles);

  GpuBvh out;
  auto t0 = std::chrono::steady_clock::now();
  std::vector<Aabb> prim_bounds(triangle_count);
  for (size_t t = 0; t < triangle_count; ++t)
    for (int v = 0; v < 3; ++v) prim_bounds[t].grow(positions[3 * t + static_cast<size_t>(v)]);
  Bvh2 bvh = build_bvh2(prim_bounds, settings);
  out.stats.build_ms = ms_since(t0);
  out.stats.bvh2_nodes = static_cast<uint32_t>(bvh.nodes.size());
  out.stats.sah_cost = sah_cost(bvh, settings);

  auto t1 = std::chrono::steady_clock::now();
  out.triangles.reserve(3 * triangle_count);
  auto emit_leaf = [&](const Bvh2Node& leaf) {
    for (uint32_t i = 0; i < leaf.prim_count; ++i) {
      uint32_t t = bvh.prim_indices[leaf.first_prim + i];
      out.triangles.push_back(triangle_texel(positions[3 * size_t{t}], t));
      out.triangles.push_back(triangle_texel(positions[3 * size_t{t} + 1], material_ids[t]));
      out.triangles.push_back(triangle_texel(positions[3 * size_t{t} + 2], 0u));
    }
  };

  // A root that is itself a leaf becomes one wide node with a single leaf child.
  struct Pending {
    uint32_t bvh2_node;
    uint32_t wide_node;
    uint32_t depth;
    uint32_t stack_before;  // entries pending below this node when it is popped
  };
  std::vector<Pending> work = {{0u, 0u, 1u, 0u}};
  uint32_t node_count = 1;
  out.nodes.resize(gpu::k_bvh_node_texels);
  while (!work.empty()) {
    Pending p = work.back();
    work.pop_back();
    std::vector<uint32_t> kids =
        bvh.nodes[p.bvh2_node].is_leaf() ? std::vector<uint32_t>{p.bvh2_node} : wide_children(bvh, p.bvh2_node);
    std::vector<Aabb> boxes;
    Aabb node_box;
    for (uint32_t k : kids) {
      boxes.push_back(bvh.nodes[k].bounds);
      node_box.grow(bvh.nodes[k].bounds);
    }
    uint32_t first_child = node_count;
    uint32_t first_triangle = static_cast<uint32_t>(out.triangles.size() / gpu::k_bvh_triangle_texels);
    uint32_t meta[4] = {0, 0, 0, 0};
    uint32_t inner = 0;
    uint32_t leaf_offset = 0;
    std::vector<Pending> children;
    for (size_t k = 0; k < kids.size(); ++k) {
      const Bvh2Node& c = bvh.nodes[kids[k]];
      if (c.is_leaf()) {
        if (c.prim_count > k_bvh_max_leaf_triangles || leaf_offset > 31)
          throw std::logic_error("BVH packing: leaf does not fit the meta byte");
        meta[k] = (c.prim_count << 5) | leaf_offset;
        leaf_offset += c.prim_count;
        emit_leaf(c);
        ++out.stats.leaves;
      } else {
        meta[k] = (k_bvh_kind_inner << 5) | inner;
        children.push_back({kids[k], first_child + inner, p.depth + 1,
                            p.stack_before + static_cast<uint32_t>(kids.size()) - 1});
        ++inner;
      }
    }
    node_count += inner;
    out.nodes.resize(size_t{node_count} * gpu::k_bvh_node_texels);
    out.stats.max_depth = std::max(out.stats.max_depth, p.depth);
    out.stats.max_stack = std::max(out.stats.max_stack, p.stack_before + static_cast<uint32_t>(kids.size()));

    AxisQuantization q[3];
    for (int axis = 0; axis < 3; ++axis) q[axis] = quantize_axis(node_box.lo[axis], node_box.hi[axis], boxes, axis);
    glm::uvec4* texels = &out.nodes[size_t{p.wide_node} * gpu::k_bvh_node_texels];
    texels[0] = {std::bit_cast<uint32_t>(node_box.lo.x), std::bit_cast<uint32_t>(node_box.lo.y),
                 std::bit_cast<uint32_t>(node_box.lo.z),
                 q[0].biased_exponent | (q[1].biased_exponent << 8) | (q[2].biased_exponent << 16)};
    texels[1] = {first_child, first_triangle, pack_bytes(meta), 0u};
    texels[2] = {pack_bytes(q[0].lo), pack_bytes(q[0].hi), pack_bytes(q[1].lo), pack_bytes(q[1].hi)};
    texels[3] = {pack_bytes(q[2].lo), pack_bytes(q[2].hi), 0u, 0u};
    // Children are packed depth-first, first child on top, for locality along typical paths.
    for (auto it = children.rbegin(); it != children.rend(); ++it) work.push_back(*it);
  }
  if (out.stats.max_stack > gpu::k_bvh_stack_size)
    throw std::runtime_error("scene's BVH needs a traversal stack of " + std::to_string(out.stats.max_stack) +
                             " entries; the kernels have " + std::to_string(gpu::k_bvh_stack_size));
  out.stats.nodes = node_count;
  out.stats.pack_ms = ms_since(t1);
  return out;
}

Aabb packed_child_box(const GpuBvh& bvh, uint32_t node, uint32_t k) {
  const glm::uvec4* t = &bvh.nodes[size_t{node} * gpu::k_bvh_node_texels];
  Aabb box;
  for (int axis = 0; axis < 3; ++axis) {
    float origin = std::bit_cast<float>(t[0][axis]);
    float step = std::bit_cast<float>(((t[0].w >> (8 * axis)) & 0xFFu) << 23);
    uint32_t lo_word = axis < 2 ? t[2][2 * axis] : t[3].x;
    uint32_t hi_word = axis < 2 ? t[2][2 * axis + 1] : t[3].y;
    box.lo[axis] = plane(origin, gpu::bvh_byte(lo_word, k), step);
    box.hi[axis] = plane(origin, gpu::bvh_byte(hi_word, k), step);
  }
  return box;
}

}  // namespace icvk
