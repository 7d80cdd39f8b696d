// bvh_layout.h: the packed 4-wide BVH the kernels and the CPU traversal read, and the triangle
// records its leaves point to. Everything is read as RGBA32UI texels (uniform texel buffers: on
// lavapipe random texel fetches are about 4x faster than SSBO loads, DESIGN.md sec. 5). Written
// by src/accel/gpu_bvh.cpp.
//
// A node is 4 texels (64 bytes) holding up to 4 children whose boxes are quantized to 8 bits per
// plane on a power-of-two grid anchored at the node's own box corner (in the spirit of Ylitie,
// Karras, Laine, "Efficient Incoherent Ray Traversal on GPUs Through Compressed Wide BVHs", HPG
// 2017). Quantized boxes always contain the exact ones (floor/ceil), so no hit is lost:
//   texel 0: origin.x, origin.y, origin.z (float bits), scale exponents ex | ey << 8 | ez << 16
//            (grid step along x is 2^(ex - 127), an exactly representable power of two)
//   texel 1: first child node, first leaf triangle, child meta bytes (child k in bits 8k..8k+7), 0
//   texel 2: lo.x, hi.x, lo.y, hi.y: one byte per child (child k in bits 8k..8k+7)
//   texel 3: lo.z, hi.z, 0, 0
// A child's meta byte is (kind << 5) | offset: kind 0 empty; 1..4 a leaf of that many triangles
// starting at first leaf triangle + offset; 7 an inner node at first child node + offset.
//
// A triangle is 3 texels: v0.xyz + the scene's triangle index, v1.xyz + material id, v2.xyz + 0.
// Triangles are stored in leaf order, so a leaf is a contiguous range.
#ifndef ICVK_SHARED_BVH_LAYOUT_H
#define ICVK_SHARED_BVH_LAYOUT_H
#include "prelude.h"

ICVK_BEGIN

const uint k_bvh_node_texels = 4u;
const uint k_bvh_triangle_texels = 3u;
const uint k_bvh_width = 4u;
const uint k_bvh_max_leaf_triangles = 4u;
const uint k_bvh_kind_empty = 0u;
const uint k_bvh_kind_inner = 7u;

// Traversal stack entries: an inner node index, or (leaf bit | (count - 1) << 29 | first triangle).
const uint k_bvh_entry_leaf = 0x80000000u;
const uint k_bvh_max_triangles = 0x20000000u;  // first triangle must fit in 29 bits
// Entries a traversal may have pending at once. The builder checks each BVH's worst case against
// it and refuses trees that would overflow (see src/accel/gpu_bvh.cpp).
const uint k_bvh_stack_size = 64u;

// "No hit" value of a primitive index.
const uint k_no_hit = 0xFFFFFFFFu;

INLINE uint bvh_byte(uint word, uint k) { return (word >> (8u * k)) & 0xFFu; }

INLINE uint bvh_leaf_entry(uint first_triangle, uint count) {
  return k_bvh_entry_leaf | ((count - 1u) << 29u) | first_triangle;
}

// The position a triangle texel holds in xyz.
INLINE vec3 triangle_vertex(uvec4 texel) {
  return vec3(uintBitsToFloat(texel.x), uintBitsToFloat(texel.y), uintBitsToFloat(texel.z));
}

ICVK_END
#endif
