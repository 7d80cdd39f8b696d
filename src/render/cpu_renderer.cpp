#include "render/cpu_renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "render/cpu_shading.h"
#include "render/frame_setup.h"
#include "render/render_output.h"

namespace icvk {
namespace {

// Runs body(pixel) for every pixel on all hardware threads, rows handed out dynamically.
template <class Body>
void parallel_pixels(uint32_t width, uint32_t height, const SceneTables& tables, unsigned threads, Body body) {
  std::atomic<uint32_t> next_row{0};
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < threads; ++w) {
    pool.emplace_back([&] {
      CpuShadingBinding bind(tables);
      for (uint32_t y; (y = next_row.fetch_add(1)) < height;) {
        for (uint32_t x = 0; x < width; ++x) body(x, y);
      }
    });
  }
  for (std::thread& t : pool) t.join();
}

}  // namespace

RenderResult render_cpu(const Scene& scene, const RenderOptions& options, const RenderProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const SceneTables tables = build_scene_tables(scene);
  const gpu::FrameUniforms frame = frame_uniforms(scene, tables, options);
  const uint32_t features = tables.feature_mask;
  const uint32_t w = options.width, h = options.height;
  const size_t n = size_t{w} * h;
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());

  RenderAccumulators acc;
  acc.color.assign(n, glm::dvec4(0.0));
  acc.direct.assign(n, glm::dvec4(0.0));
  const bool media = (features & gpu::k_feature_media) != 0u;
  if (media) acc.volume.assign(n, glm::dvec4(0.0));
  if (media && options.method != RenderMethod::PathTrace) {
    throw std::invalid_argument(scene.source.filename().string() +
                                ": the scene has participating media, which only the path tracer (--method pt) renders yet");
  }
  acc.position_depth.resize(n);
  acc.normal_material.resize(n);
  acc.geometry_cone.resize(n);
  acc.albedo_emission.resize(n);
  acc.surface.resize(n);

  parallel_pixels(w, h, tables, threads, [&](uint32_t x, uint32_t y) {
    const size_t i = size_t{y} * w + x;
    const gpu::GBufferTexel g = gpu::primary_gbuffer(frame, features, x, y);
    acc.position_depth[i] = g.position_depth;
    acc.normal_material[i] = g.normal_material;
    acc.geometry_cone[i] = g.geometry_cone;
    acc.albedo_emission[i] = g.albedo_emission;
    acc.surface[i] = g.surface;
  });

  RenderResult r;
  uint32_t samples = 0;
  uint64_t rays = n;
  // Samples in order, each added to the running sums as the kernels do (one sample per pass).
  for (; samples < options.spp; ++samples) {
    std::atomic<uint64_t> pass_rays{0};
    parallel_pixels(w, h, tables, threads, [&](uint32_t x, uint32_t y) {
      const size_t i = size_t{y} * w + x;
      gpu::GBufferTexel g{acc.position_depth[i], acc.normal_material[i], acc.geometry_cone[i], acc.albedo_emission[i],
                          acc.surface[i]};
      const gpu::PathSample s = options.method == RenderMethod::Direct
                                    ? gpu::direct_sample(frame, features, 0u, x, y, samples, g)
                                    : gpu::path_trace_sample(frame, features, x, y, samples);
      acc.color[i] += glm::dvec4(glm::dvec3(s.color), static_cast<double>(s.rays));
      acc.direct[i] += glm::dvec4(glm::dvec3(s.direct), 0.0);
      if (media) acc.volume[i] += glm::dvec4(glm::dvec3(s.volume), 0.0);
      pass_rays.fetch_add(s.rays, std::memory_order_relaxed);
    });
    rays += pass_rays.load();
    if (progress && !progress(samples + 1, rays)) {
      r.interrupted = samples + 1 < options.spp;
      ++samples;
      break;
    }
  }
  finish_images(acc, w, h, samples, r);
  r.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  r.device = "cpu (" + std::to_string(threads) + " threads)";
  r.textures = tables.textures;
  return r;
}

}  // namespace icvk
