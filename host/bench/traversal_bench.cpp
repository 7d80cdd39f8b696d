#include "bench/traversal_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "accel/cpu_trace.h"
#include "accel/gpu_bvh.h"
#include "render/frame_setup.h"
#include "render/gpu_bvh_buffers.h"
#include "render/ray_tracer.h"
#include "shared/camera.h"
#include "shared/frame.h"
#include "shared/rng.h"
#include "shared/sampling.h"

namespace icvk {
namespace {

using gpu::RayDesc;
using gpu::RayHit;

// Camera rays through the centres of a grid of about `count` pixels with the scene's aspect.
std::vector<RayDesc> camera_rays(const Scene& scene, uint32_t count) {
  float aspect = static_cast<float>(scene.camera.width) / static_cast<float>(scene.camera.height);
  uint32_t h = std::max(1u, static_cast<uint32_t>(std::sqrt(static_cast<float>(count) / aspect)));
  uint32_t w = std::max(1u, count / h);
  gpu::FrameUniforms f = camera_uniforms(scene, w, h);
  std::vector<RayDesc> rays;
  rays.reserve(size_t{w} * h);
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x)
      rays.push_back({f.cam_position, 0.0f,
                      gpu::camera_direction(f, static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f), 1e30f});
  return rays;
}

// From each primary hit, a cosine-weighted direction about the geometric normal facing the camera,
// cycling over the hits until there are `count` rays.
std::vector<RayDesc> hemisphere_rays(const GpuBvh& bvh, const std::vector<RayDesc>& primary, const std::vector<RayHit>& hits,
                                     uint32_t count) {
  std::vector<RayDesc> rays;
  std::vector<size_t> hit_index;
  for (size_t i = 0; i < hits.size(); ++i)
    if (hits[i].prim != gpu::k_no_hit) hit_index.push_back(i);
  if (hit_index.empty()) return rays;
  rays.reserve(count);
  for (uint32_t k = 0; k < count; ++k) {
    size_t i = hit_index[k % hit_index.size()];
    const RayHit& h = hits[i];
    glm::vec3 v0 = gpu::triangle_vertex(bvh.triangles[3 * size_t{h.prim}]);
    glm::vec3 v1 = gpu::triangle_vertex(bvh.triangles[3 * size_t{h.prim} + 1]);
    glm::vec3 v2 = gpu::triangle_vertex(bvh.triangles[3 * size_t{h.prim} + 2]);
    glm::vec3 n = glm::normalize(glm::cross(v1 - v0, v2 - v0));
    if (glm::dot(n, primary[i].dir) > 0.0f) n = -n;
    glm::vec3 p = v0 + h.b1 * (v1 - v0) + h.b2 * (v2 - v0);
    glm::vec3 t, b;
    gpu::frame_from_normal(n, t, b);
    glm::vec3 d = gpu::frame_to_world(gpu::sample_cosine_hemisphere(gpu::rng_2d(k, 0, 0, 1234)), t, b, n);
    rays.push_back({gpu::offset_ray_origin(p, n), 0.0f, d, 1e30f});
  }
  return rays;
}

double cpu_trace_ms(const GpuBvh& bvh, const std::vector<RayDesc>& rays, bool any_hit, uint64_t& hits_out) {
  unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<uint64_t> hits(threads, 0);
  auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < threads; ++w)
    pool.emplace_back([&, w] {
      CpuSceneBinding bind(bvh);
      size_t begin = rays.size() * w / threads, end = rays.size() * (w + 1) / threads;
      for (size_t i = begin; i < end; ++i) {
        gpu::PreparedRay r = gpu::prepare_ray(rays[i].origin, rays[i].dir, rays[i].tmin);
        if (any_hit) {
          hits[w] += gpu::trace_any(r, rays[i].tmax) ? 1 : 0;
        } else {
          RayHit h;
          hits[w] += gpu::trace_closest(r, rays[i].tmax, h) ? 1 : 0;
        }
      }
    });
  for (std::thread& t : pool) t.join();
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  hits_out = 0;
  for (uint64_t h : hits) hits_out += h;
  return ms;
}

// Nodes visited and triangles tested per ray, on (up to) 65536 rays spread evenly over the set
// (camera rays come in image order: a prefix would be the top of the image only).
void count_work(const GpuBvh& bvh, const std::vector<RayDesc>& rays, bool any_hit, TraversalBenchRow& row) {
  const size_t stride = std::max<size_t>(1, rays.size() / 65536);
  size_t n = 0;
  CpuSceneBinding bind(bvh);
  const CpuTexelCounts before = t_cpu_counts;
  for (size_t i = 0; i < rays.size(); i += stride, ++n) {
    gpu::PreparedRay r = gpu::prepare_ray(rays[i].origin, rays[i].dir, rays[i].tmin);
    RayHit h;
    if (any_hit) {
      (void)gpu::trace_any(r, rays[i].tmax);
    } else {
      (void)gpu::trace_closest(r, rays[i].tmax, h);
    }
  }
  const double nodes = static_cast<double>(t_cpu_counts.node_texels - before.node_texels);
  const double triangles = static_cast<double>(t_cpu_counts.triangle_texels - before.triangle_texels);
  row.nodes_per_ray = nodes / (gpu::k_bvh_node_texels * static_cast<double>(n));
  row.triangles_per_ray = triangles / (gpu::k_bvh_triangle_texels * static_cast<double>(n));
}

}  // namespace

std::vector<TraversalBenchRow> bench_traversal(vk::Context& ctx, vk::PipelineLibrary& pipelines, const Scene& scene,
                                               const TraversalBenchSettings& settings, bool quiet) {
  GpuBvh bvh = build_gpu_bvh(scene.positions, scene.material_ids);
  if (!quiet)
    std::fprintf(stderr, "%s: %zu triangles, BVH built in %.0f ms + packed in %.0f ms: %u nodes, depth %u, stack %u\n",
                 scene.name.c_str(), scene.triangle_count(), bvh.stats.build_ms, bvh.stats.pack_ms, bvh.stats.nodes,
                 bvh.stats.max_depth, bvh.stats.max_stack);
  GpuBvhBuffers buffers(ctx, bvh);
  RayTracer tracer(ctx, pipelines, buffers);

  std::vector<RayDesc> coherent = camera_rays(scene, settings.rays);
  std::vector<RayHit> primary_hits = tracer.trace(coherent, false);  // also compiles the pipeline
  std::vector<RayDesc> incoherent = hemisphere_rays(bvh, coherent, primary_hits, settings.rays);

  std::vector<TraversalBenchRow> rows;
  for (int kind = 0; kind < 2; ++kind) {
    const std::vector<RayDesc>& rays = kind == 0 ? coherent : incoherent;
    if (rays.empty()) continue;
    for (int any = 0; any < (settings.any_hit ? 2 : 1); ++any) {
      TraversalBenchRow row;
      row.scene = scene.name;
      row.triangles = scene.triangle_count();
      row.rays_kind = kind == 0 ? "coherent" : "incoherent";
      row.query = any ? "any" : "closest";
      row.rays = rays.size();
      tracer.trace(rays, any != 0);  // warm-up: first dispatch compiles
      row.gpu_ms = 1e30;
      for (uint32_t r = 0; r < std::max(1u, settings.repeat); ++r) {
        vk::TimingTable timings;
        std::vector<RayHit> hits = tracer.trace(rays, any != 0, &timings);
        row.gpu_ms = std::min(row.gpu_ms, timings.total_ms());
        row.hits = static_cast<uint64_t>(std::count_if(hits.begin(), hits.end(), [](const RayHit& h) {
          return h.prim != gpu::k_no_hit;
        }));
      }
      if (settings.cpu) {
        uint64_t cpu_hits = 0;
        row.cpu_ms = cpu_trace_ms(bvh, rays, any != 0, cpu_hits);
      }
      count_work(bvh, rays, any != 0, row);
      if (!quiet)
        std::fprintf(stderr, "  %-10s %-7s %8llu rays: GPU %7.2f Mrays/s (%.1f ms)  CPU %6.2f Mrays/s\n",
                     row.rays_kind.c_str(), row.query.c_str(), static_cast<unsigned long long>(row.rays), row.gpu_mrays(),
                     row.gpu_ms, row.cpu_mrays());
      rows.push_back(row);
    }
  }
  return rows;
}

}  // namespace icvk
