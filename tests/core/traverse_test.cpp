// The packed BVH and the shared traversal on the CPU, against brute force over every triangle.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>
#include <vector>

#include "accel/aabb.h"
#include "accel/cpu_trace.h"
#include "accel/gpu_bvh.h"
#include "support/traversal_scenes.h"
#include "shared/frame.h"
#include "shared/sampling.h"

namespace icvk {
namespace {

using namespace icvk::gpu;

using Soup = test::TriangleSoup;
using test::random_soup;

// A closed, finely tessellated grid of shared-edge triangles: rays must never pass between them.
Soup tessellated_square(uint32_t n) {
  Soup s;
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = 0; j < n; ++j) {
      float x0 = static_cast<float>(i) / static_cast<float>(n), x1 = static_cast<float>(i + 1) / static_cast<float>(n);
      float y0 = static_cast<float>(j) / static_cast<float>(n), y1 = static_cast<float>(j + 1) / static_cast<float>(n);
      glm::vec3 a(x0, y0, 0.0f), b(x1, y0, 0.0f), c(x1, y1, 0.0f), d(x0, y1, 0.0f);
      s.positions.insert(s.positions.end(), {a, b, c, a, c, d});
      s.materials.insert(s.materials.end(), {0u, 0u});
    }
  return s;
}

RayHit brute_force(const GpuBvh& bvh, PreparedRay r, float tmax) {
  RayHit best{tmax, k_no_hit, 0.0f, 0.0f};
  uint32_t n = static_cast<uint32_t>(bvh.triangles.size() / 3);
  for (uint32_t i = 0; i < n; ++i) {
    float t, b1, b2;
    if (intersect_triangle(r, triangle_vertex(bvh.triangles[3 * i]), triangle_vertex(bvh.triangles[3 * i + 1]),
                           triangle_vertex(bvh.triangles[3 * i + 2]), best.t, t, b1, b2) &&
        (t < best.t || i < best.prim))
      best = {t, i, b1, b2};
  }
  return best;
}

void expect_matches_brute_force(const Soup& s, glm::vec3 lo, glm::vec3 hi, uint32_t rays, uint32_t seed) {
  GpuBvh bvh = build_gpu_bvh(s.positions, s.materials);
  CpuSceneBinding bind(bvh);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  uint32_t hits = 0;
  for (uint32_t k = 0; k < rays; ++k) {
    glm::vec3 o = lo + (hi - lo) * glm::vec3(u(rng), u(rng), u(rng));
    glm::vec3 d = glm::normalize(glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f));
    if (k % 7 == 0) d = glm::vec3(0.0f, 0.0f, (k % 2) ? 1.0f : -1.0f);  // axis-aligned: 1/0 components
    PreparedRay r = prepare_ray(o, d, 0.0f);
    RayHit expect = brute_force(bvh, r, 1e30f);
    RayHit got;
    trace_closest(r, 1e30f, got);
    ASSERT_EQ(got.prim, expect.prim) << "ray " << k;
    if (expect.prim != k_no_hit) {
      ++hits;
      EXPECT_EQ(got.t, expect.t);
      EXPECT_EQ(got.b1, expect.b1);
      EXPECT_TRUE(trace_any(r, 1e30f));
      EXPECT_FALSE(trace_any(r, expect.t * 0.999f) && brute_force(bvh, r, expect.t * 0.999f).prim == k_no_hit);
    } else {
      EXPECT_FALSE(trace_any(r, 1e30f));
    }
  }
  EXPECT_GT(hits, rays / 10);
}

TEST(Traverse, MatchesBruteForceOnRandomTriangles) {
  Soup s = random_soup(3000, 1.0f, glm::vec3(0.0f), 1);
  expect_matches_brute_force(s, glm::vec3(-0.2f), glm::vec3(1.2f), 4000, 2);
}

TEST(Traverse, MatchesBruteForceFarFromTheOriginAndAtSmallScale) {
  Soup far = random_soup(2000, 10.0f, glm::vec3(1e5f, -1e5f, 1e5f), 3);
  expect_matches_brute_force(far, glm::vec3(1e5f, -1e5f, 1e5f), glm::vec3(1e5f + 10.0f, -1e5f + 10.0f, 1e5f + 10.0f), 2000, 4);
  Soup tiny = random_soup(2000, 1e-3f, glm::vec3(0.0f), 5);
  expect_matches_brute_force(tiny, glm::vec3(0.0f), glm::vec3(1e-3f), 2000, 6);
}

TEST(Traverse, SingleTriangleSceneWorks) {
  Soup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  s.materials = {3};
  GpuBvh bvh = build_gpu_bvh(s.positions, s.materials);
  CpuSceneBinding bind(bvh);
  RayHit h;
  ASSERT_TRUE(trace_closest(prepare_ray({0.25f, 0.25f, 1.0f}, {0, 0, -1}, 0.0f), 10.0f, h));
  EXPECT_FLOAT_EQ(h.t, 1.0f);
  EXPECT_EQ(bvh.triangles[3 * h.prim + 1].w, 3u);  // material id
  EXPECT_FALSE(trace_closest(prepare_ray({0.75f, 0.75f, 1.0f}, {0, 0, -1}, 0.0f), 10.0f, h));
}

TEST(Traverse, NoRayLeaksThroughSharedEdges) {
  // Rays aimed exactly at grid vertices and edges of a tessellated square.
  const uint32_t n = 64;
  Soup s = tessellated_square(n);
  GpuBvh bvh = build_gpu_bvh(s.positions, s.materials);
  CpuSceneBinding bind(bvh);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  uint32_t misses = 0;
  for (uint32_t i = 1; i < n; ++i)
    for (uint32_t j = 1; j < n; ++j) {
      glm::vec3 target(static_cast<float>(i) / static_cast<float>(n), static_cast<float>(j) / static_cast<float>(n), 0.0f);
      glm::vec3 o = target + glm::vec3(u(rng), u(rng), 1.0f + u(rng) * 0.5f);
      RayHit h;
      if (!trace_closest(prepare_ray(o, target - o, 0.0f), 10.0f, h)) ++misses;
      if (!trace_any(prepare_ray(o, target - o, 0.0f), 10.0f)) ++misses;
    }
  EXPECT_EQ(misses, 0u);
}

// Offset origins (ray.h offset_ray_origin) never re-hit their own surface, and never cross it: a
// thin slab (two faces 1e-4 apart, at scales from 1e-2 to 1e4 and far from the origin) blocks a
// ray that leaves one face towards the other side, and a ray leaving outward misses its own face.
TEST(Traverse, OffsetOriginsNeitherSelfHitNorTunnel) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  uint32_t self_hits = 0, tunnels = 0, rays = 0;
  for (float scale : {1e-2f, 1.0f, 1e2f, 1e4f}) {
    for (glm::vec3 offset : {glm::vec3(0.0f), glm::vec3(3e3f, -1e4f, 7e3f)}) {
      // A tilted slab: top face (normal n) and bottom face 1e-4 * scale below, both wide.
      const glm::vec3 n = glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f));
      glm::vec3 t, b;
      frame_from_normal(n, t, b);
      const glm::vec3 c = offset, below = c - 1e-4f * scale * n;
      const float r = 10.0f * scale;
      const glm::vec3 quad[4] = {-t - b, t - b, t + b, -t + b};
      Soup s;
      for (const glm::vec3 base : {c, below}) {
        const bool top = base == c;
        glm::vec3 q[4];
        for (int k = 0; k < 4; ++k) q[k] = base + r * quad[k];
        if (top) s.positions.insert(s.positions.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
        else s.positions.insert(s.positions.end(), {q[0], q[2], q[1], q[0], q[3], q[2]});
        s.materials.insert(s.materials.end(), {0u, 0u});
      }
      GpuBvh bvh = build_gpu_bvh(s.positions, s.materials);
      CpuSceneBinding bind(bvh);
      for (int i = 0; i < 2000; ++i) {
        // A point on the top face, from the barycentrics as the shading code computes it.
        const glm::vec3 p = c + r * ((2.0f * u(rng) - 1.0f) * 0.5f * t + (2.0f * u(rng) - 1.0f) * 0.5f * b);
        const glm::vec3 up_dir = frame_to_world(sample_cosine_hemisphere(glm::vec2(u(rng), u(rng))), t, b, n);
        const glm::vec3 origin = offset_ray_origin(p, n);
        RayHit h;
        ++rays;
        if (trace_closest(prepare_ray(origin, up_dir, 0.0f), 1e30f, h)) ++self_hits;
        // Towards a point under the slab: the top face itself must block it.
        const glm::vec3 target = p - 5.0f * scale * n + scale * (u(rng) - 0.5f) * t;
        if (!trace_any(prepare_ray(origin, target - origin, 0.0f), 1.0f)) ++tunnels;
      }
    }
  }
  EXPECT_EQ(self_hits, 0u) << "of " << rays;
  EXPECT_EQ(tunnels, 0u) << "of " << rays;
}

TEST(Traverse, PackedBoxesContainTheirTriangles) {
  Soup s = random_soup(5000, 3.0f, glm::vec3(-2.0f, 7.0f, 1e3f), 9);
  GpuBvh bvh = build_gpu_bvh(s.positions, s.materials);
  EXPECT_LE(bvh.stats.max_stack, k_bvh_stack_size);
  uint32_t checked = 0;
  for (uint32_t node = 0; node < bvh.stats.nodes; ++node) {
    const glm::uvec4* t = &bvh.nodes[size_t{node} * k_bvh_node_texels];
    for (uint32_t k = 0; k < 4; ++k) {
      uint32_t meta = bvh_byte(t[1].z, k);
      uint32_t kind = meta >> 5;
      if (kind == k_bvh_kind_empty || kind == k_bvh_kind_inner) continue;
      Aabb box = packed_child_box(bvh, node, k);
      for (uint32_t i = 0; i < kind; ++i)
        for (uint32_t v = 0; v < 3; ++v) {
          glm::vec3 p = triangle_vertex(bvh.triangles[3 * (t[1].y + (meta & 31u) + i) + v]);
          for (int a = 0; a < 3; ++a) {
            EXPECT_LE(box.lo[a], p[a]);
            EXPECT_GE(box.hi[a], p[a]);
          }
          ++checked;
        }
    }
  }
  EXPECT_EQ(checked, 3u * 5000u);
}

}  // namespace
}  // namespace icvk
