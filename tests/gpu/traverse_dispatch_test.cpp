// GPU traversal (trace_rays kernel) against the CPU oracle running the same shared code.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "accel/cpu_trace.h"
#include "accel/gpu_bvh.h"
#include "render/gpu_bvh_buffers.h"
#include "render/ray_tracer.h"
#include "support/gpu_env.h"
#include "support/traversal_scenes.h"
#include "render/frame_setup.h"
#include "scene/scene_loader.h"
#include "shared/camera.h"
#include "util/asset_paths.h"

namespace icvk::test {
namespace {

using namespace icvk::gpu;

class TraverseDispatch : public GpuTest {};

void expect_gpu_matches_cpu(const TriangleSoup& soup, const std::vector<RayDesc>& rays) {
  GpuEnv& env = gpu_env();
  GpuBvh bvh = build_gpu_bvh(soup.positions, soup.materials);
  GpuBvhBuffers buffers(*env.ctx, bvh);
  RayTracer tracer(*env.ctx, *env.pipelines, buffers);
  std::vector<RayHit> gpu_closest = tracer.trace(rays, false);
  std::vector<RayHit> gpu_any = tracer.trace(rays, true);
  CpuSceneBinding bind(bvh);
  size_t hits = 0, mismatches = 0, any_mismatches = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    PreparedRay r = prepare_ray(rays[i].origin, rays[i].dir, rays[i].tmin);
    RayHit cpu;
    trace_closest(r, rays[i].tmax, cpu);
    bool cpu_any = trace_any(r, rays[i].tmax);
    if (cpu.prim != k_no_hit) ++hits;
    if (gpu_closest[i].prim != cpu.prim) {
      // Ties within float rounding of another triangle are the only acceptable difference.
      ++mismatches;
      continue;
    }
    if (cpu.prim != k_no_hit) {
      EXPECT_NEAR(gpu_closest[i].t, cpu.t, 1e-5f * cpu.t) << "ray " << i;
      EXPECT_NEAR(gpu_closest[i].b1, cpu.b1, 1e-4f) << "ray " << i;
    }
    if ((gpu_any[i].prim != k_no_hit) != cpu_any) ++any_mismatches;
    // Any-hit agrees with closest-hit.
    EXPECT_EQ(gpu_any[i].prim != k_no_hit, gpu_closest[i].prim != k_no_hit) << "ray " << i;
  }
  EXPECT_GT(hits, rays.size() / 4);
  // Differences in rounding (the GPU may fuse multiply-adds outside the triangle test) can flip a
  // ray that grazes an edge between two triangles: allow a few per 100k, no more.
  EXPECT_LE(mismatches, rays.size() / 20000 + 1) << "closest-hit primitive differs";
  EXPECT_LE(any_mismatches, rays.size() / 20000 + 1) << "any-hit differs";
}

TEST_F(TraverseDispatch, RandomSoupMatchesCpu) {
  TriangleSoup soup = random_soup(20000, 1.0f, glm::vec3(0.0f), 11);
  expect_gpu_matches_cpu(soup, random_rays(100000, glm::vec3(-0.1f), glm::vec3(1.1f), 12));
}

TEST_F(TraverseDispatch, FarFromOriginMatchesCpu) {
  TriangleSoup soup = random_soup(5000, 10.0f, glm::vec3(1e5f, 0.0f, -1e5f), 13);
  expect_gpu_matches_cpu(soup, random_rays(20000, glm::vec3(1e5f, 0.0f, -1e5f), glm::vec3(1e5f + 10.0f, 10.0f, -1e5f + 10.0f), 14));
}

// Half camera rays through jittered pixels (coherent), half from random points inside the scene's
// bounds in random directions (incoherent).
void expect_scene_matches_cpu(const Scene& scene) {
  TriangleSoup soup{scene.positions, scene.material_ids};
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& p : scene.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const glm::vec3 margin = 0.01f * (hi - lo);
  std::vector<RayDesc> rays = random_rays(50000, lo + margin, hi - margin, 21);
  const FrameUniforms f = camera_uniforms(scene, 250, 200);
  for (uint32_t k = 0; k < 50000; ++k) {
    const float jitter = 0.5f + 0.4f * std::sin(static_cast<float>(k));
    rays.push_back({f.cam_position, 0.0f, camera_direction(f, static_cast<float>(k % 250) + jitter, static_cast<float>(k / 250) + 0.5f), 1e30f});
  }
  expect_gpu_matches_cpu(soup, rays);
}

TEST_F(TraverseDispatch, CornellBoxMatchesCpu) { expect_scene_matches_cpu(load_scene(resolve_scene_path("cornell-box"))); }

TEST_F(TraverseDispatch, LargeBenchSceneMatchesCpu) { expect_scene_matches_cpu(load_scene(ICVK_BENCH_SCENE)); }

}  // namespace
}  // namespace icvk::test
