// bvh_build.h: a binned-SAH binary BVH over primitive bounds, built on the CPU with threads.
// host/ and src/accel/bvh4 collapse it into the wide, packed layout the kernels traverse.
#pragma once
#include <cstdint>
#include <vector>

#include "accel/aabb.h"

namespace icvk {

struct BvhBuildSettings {
  uint32_t bins = 32;              // SAH bins per axis
  uint32_t max_leaf_size = 4;      // a node with more primitives is always split
  float traversal_cost = 1.0f;     // SAH cost of visiting an inner node, relative to...
  float intersection_cost = 1.0f;  // ...one primitive test
  uint32_t threads = 0;            // 0: std::thread::hardware_concurrency()
};

// Node 0 is the root. An inner node has prim_count == 0 and two children; a leaf has
// prim_count >= 1 primitives: prim_indices[first_prim .. first_prim + prim_count).
struct Bvh2Node {
  Aabb bounds;
  uint32_t child[2] = {0, 0};
  uint32_t first_prim = 0;
  uint32_t prim_count = 0;

  bool is_leaf() const { return prim_count > 0; }
};

struct Bvh2 {
  std::vector<Bvh2Node> nodes;
  std::vector<uint32_t> prim_indices;  // a permutation of 0 .. primitive count - 1
};

// Builds over `prim_bounds` (one box per primitive; none empty). The result does not depend on
// the thread count: the same input gives the same tree. An empty input gives an empty Bvh2.
Bvh2 build_bvh2(const std::vector<Aabb>& prim_bounds, const BvhBuildSettings& settings = {});

// The tree's SAH cost (traversal_cost per inner node visit, intersection_cost per primitive,
// weighted by surface area relative to the root), for tests and build statistics.
float sah_cost(const Bvh2& bvh, const BvhBuildSettings& settings = {});

}  // namespace icvk
