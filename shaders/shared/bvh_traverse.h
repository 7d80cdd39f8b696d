// bvh_traverse.h: closest-hit and any-hit traversal of the packed 4-wide BVH (bvh_layout.h) with an
// explicit stack; the same code runs in the kernels and in the CPU oracle (src/accel/cpu_trace.h).
//
// The includer first defines how texels are read:
//   uvec4 bvh_node_texel(uint index);      // texel `index` of the node array
//   uvec4 bvh_triangle_texel(uint index);  // texel `index` of the triangle array
// (GLSL: texelFetch from uniform texel buffers, shaders/lib/scene_bvh.glsl; C++: plain arrays).
//
// Box tests follow Ize, "Robust BVH Ray Traversal", JCGT 2(2), 2013: the exit distance is widened
// by 1 + 2*gamma(3) so rounding never culls a box the ray touches. Dequantized planes are exact
// (origin + q * 2^e with the product exact; the encoder rounds them outward), so with the
// watertight triangle test (triangle.h) no ray slips between triangles or boxes.
//
// Loops are while-while (Aila and Laine, "Understanding the Efficiency of Ray Traversal on GPUs",
// HPG 2009): a ray visits nodes until it reaches a leaf, then tests leaves until the next entry is
// a node. gallivm runs both sides of an `if` for the whole SIMD group even when no lane takes one,
// but skips a loop no lane is in: with one node-or-leaf step per iteration every iteration paid
// for both; this way the leaf code runs only while some lane is at a leaf (closest hit +16 %
// coherent, any hit +25 %, on the 354k-triangle scene). A ray's loop count (triangle loops
// included) stays well under gallivm's 65535-iteration cap per invocation.
#ifndef ICVK_SHARED_BVH_TRAVERSE_H
#define ICVK_SHARED_BVH_TRAVERSE_H
#include "prelude.h"
#include "bvh_layout.h"
#include "ray.h"
#include "triangle.h"
#include "types.h"

ICVK_BEGIN

const float k_box_exit_slack = 1.00000036f;  // 1 + 2*gamma(3), gamma(n) = n*2^-24 / (1 - n*2^-24)
const float k_miss_distance = 3.40282347e38f;

// The planes of one node's children, ready for per-child box tests.
struct NodeView {
  vec3 origin;
  vec3 step;       // grid step per axis (a power of two)
  uvec3 near_q;    // quantized near plane per axis (lo if the ray goes +, hi if -), 4 children
  uvec3 far_q;
  uint first_child;
  uint first_triangle;
  uint meta;
};

INLINE float bvh_grid_step(uint biased_exponent) { return uintBitsToFloat(biased_exponent << 23u); }

INLINE NodeView load_node(uint node, PreparedRay r) {
  uvec4 t0 = bvh_node_texel(k_bvh_node_texels * node);
  uvec4 t1 = bvh_node_texel(k_bvh_node_texels * node + 1u);
  uvec4 t2 = bvh_node_texel(k_bvh_node_texels * node + 2u);
  uvec4 t3 = bvh_node_texel(k_bvh_node_texels * node + 3u);
  NodeView n;
  n.origin = vec3(uintBitsToFloat(t0.x), uintBitsToFloat(t0.y), uintBitsToFloat(t0.z));
  n.step = vec3(bvh_grid_step(t0.w & 0xFFu), bvh_grid_step((t0.w >> 8u) & 0xFFu),
                bvh_grid_step((t0.w >> 16u) & 0xFFu));
  bool nx = r.inv_dir.x < 0.0f;
  bool ny = r.inv_dir.y < 0.0f;
  bool nz = r.inv_dir.z < 0.0f;
  n.near_q = uvec3(nx ? t2.y : t2.x, ny ? t2.w : t2.z, nz ? t3.y : t3.x);
  n.far_q = uvec3(nx ? t2.x : t2.y, ny ? t2.z : t2.w, nz ? t3.x : t3.y);
  n.first_child = t1.x;
  n.first_triangle = t1.y;
  n.meta = t1.z;
  return n;
}

// Entry distance of child k, or k_miss_distance when the ray misses it within (tmin, t_max] or
// the slot is empty; `entry` is its stack entry.
INLINE float child_entry_distance(NodeView n, uint k, PreparedRay r, float t_max, OUT(uint) entry) {
  vec3 near_plane = n.origin + vec3(float(bvh_byte(n.near_q.x, k)), float(bvh_byte(n.near_q.y, k)),
                                    float(bvh_byte(n.near_q.z, k))) * n.step;
  vec3 far_plane = n.origin + vec3(float(bvh_byte(n.far_q.x, k)), float(bvh_byte(n.far_q.y, k)),
                                   float(bvh_byte(n.far_q.z, k))) * n.step;
  vec3 t_near = (near_plane - r.origin) * r.inv_dir;
  vec3 t_far = (far_plane - r.origin) * r.inv_dir;
  float enter = max(max(t_near.x, t_near.y), max(t_near.z, r.tmin));
  float leave = min(min(t_far.x, t_far.y), min(t_far.z, t_max)) * k_box_exit_slack;
  uint meta = bvh_byte(n.meta, k);
  uint kind = meta >> 5u;
  uint offset = meta & 31u;
  entry = kind == k_bvh_kind_inner ? n.first_child + offset : bvh_leaf_entry(n.first_triangle + offset, max(kind, 1u));
  return (kind != k_bvh_kind_empty && enter <= leave) ? enter : k_miss_distance;
}

// Orders (ta, ea) before (tb, eb) when ta is farther: entries are pushed far first, popped near first.
INLINE void order_far_first(INOUT(float) ta, INOUT(uint) ea, INOUT(float) tb, INOUT(uint) eb) {
  bool swap = ta < tb;
  float t = swap ? ta : tb;
  uint e = swap ? ea : eb;
  ta = swap ? tb : ta;
  ea = swap ? eb : ea;
  tb = t;
  eb = e;
}

INLINE uint leaf_first_triangle(uint entry) { return entry & (k_bvh_max_triangles - 1u); }
INLINE uint leaf_triangle_count(uint entry) { return ((entry >> 29u) & 3u) + 1u; }

// Closest hit in (r.tmin, t_max]; hit.prim is the hit triangle's index in the BVH's leaf order
// (its texels start at 3 * prim; texel 0.w holds the scene's own triangle index). Equal distances go to the lower index, so the result
// does not depend on traversal order. Returns false (hit.prim = k_no_hit) on a miss.
INLINE bool trace_closest(PreparedRay r, float t_max, OUT(RayHit) hit) {
  hit.t = t_max;
  hit.prim = k_no_hit;
  hit.b1 = 0.0f;
  hit.b2 = 0.0f;
  uint stack[k_bvh_stack_size];
  uint sp = 0u;
  uint entry = 0u;
  bool more = true;
  while (more) {
    // Nodes until this ray reaches a leaf or runs out; the nearest child is kept in `entry`.
    while (more && (entry & k_bvh_entry_leaf) == 0u) {
      NodeView n = load_node(entry, r);
      uvec4 e;
      vec4 t;
      t.x = child_entry_distance(n, 0u, r, hit.t, e.x);
      t.y = child_entry_distance(n, 1u, r, hit.t, e.y);
      t.z = child_entry_distance(n, 2u, r, hit.t, e.z);
      t.w = child_entry_distance(n, 3u, r, hit.t, e.w);
      order_far_first(t.x, e.x, t.y, e.y);
      order_far_first(t.z, e.z, t.w, e.w);
      order_far_first(t.x, e.x, t.z, e.z);
      order_far_first(t.y, e.y, t.w, e.w);
      order_far_first(t.y, e.y, t.z, e.z);
      stack[sp] = e.x;
      sp += t.x < k_miss_distance ? 1u : 0u;
      stack[sp] = e.y;
      sp += t.y < k_miss_distance ? 1u : 0u;
      stack[sp] = e.z;
      sp += t.z < k_miss_distance ? 1u : 0u;
      if (t.w < k_miss_distance) {
        entry = e.w;
      } else {
        more = sp > 0u;
        if (more) {
          sp -= 1u;
          entry = stack[sp];
        }
      }
    }
    // Then leaves, until the next entry is a node.
    while (more && (entry & k_bvh_entry_leaf) != 0u) {
      uint first = leaf_first_triangle(entry);
      uint count = leaf_triangle_count(entry);
      for (uint i = 0u; i < count; ++i) {
        uint base = k_bvh_triangle_texels * (first + i);
        uvec4 a = bvh_triangle_texel(base);
        uvec4 b = bvh_triangle_texel(base + 1u);
        uvec4 c = bvh_triangle_texel(base + 2u);
        float t;
        float b1;
        float b2;
        bool found = intersect_triangle(r, triangle_vertex(a), triangle_vertex(b), triangle_vertex(c), hit.t, t, b1, b2);
        if (found && (t < hit.t || first + i < hit.prim)) {
          hit.t = t;
          hit.prim = first + i;
          hit.b1 = b1;
          hit.b2 = b2;
        }
      }
      more = sp > 0u;
      if (more) {
        sp -= 1u;
        entry = stack[sp];
      }
    }
  }
  return hit.prim != k_no_hit;
}

// True when anything lies in (r.tmin, t_max): shadow rays.
INLINE bool trace_any(PreparedRay r, float t_max) {
  // One spare entry: the four child writes are unconditional, and with c real children hit the
  // write for an empty slot lands at depth + c, which the builder only bounds by the stack size.
  uint stack[k_bvh_stack_size + 1u];
  uint sp = 0u;
  uint entry = 0u;
  bool more = true;
  while (more) {
    while (more && (entry & k_bvh_entry_leaf) == 0u) {
      NodeView n = load_node(entry, r);
      uint e0;
      uint e1;
      uint e2;
      uint e3;
      float t0 = child_entry_distance(n, 0u, r, t_max, e0);
      float t1 = child_entry_distance(n, 1u, r, t_max, e1);
      float t2 = child_entry_distance(n, 2u, r, t_max, e2);
      float t3 = child_entry_distance(n, 3u, r, t_max, e3);
      stack[sp] = e0;
      sp += t0 < k_miss_distance ? 1u : 0u;
      stack[sp] = e1;
      sp += t1 < k_miss_distance ? 1u : 0u;
      stack[sp] = e2;
      sp += t2 < k_miss_distance ? 1u : 0u;
      stack[sp] = e3;
      sp += t3 < k_miss_distance ? 1u : 0u;
      more = sp > 0u;
      if (more) {
        sp -= 1u;
        entry = stack[sp];
      }
    }
    while (more && (entry & k_bvh_entry_leaf) != 0u) {
      uint first = leaf_first_triangle(entry);
      uint count = leaf_triangle_count(entry);
      for (uint i = 0u; i < count; ++i) {
        uint base = k_bvh_triangle_texels * (first + i);
        float t;
        float b1;
        float b2;
        if (intersect_triangle(r, triangle_vertex(bvh_triangle_texel(base)), triangle_vertex(bvh_triangle_texel(base + 1u)),
                               triangle_vertex(bvh_triangle_texel(base + 2u)), t_max, t, b1, b2) &&
            t < t_max)
          return true;
      }
      more = sp > 0u;
      if (more) {
        sp -= 1u;
        entry = stack[sp];
      }
    }
  }
  return false;
}

ICVK_END
#endif
