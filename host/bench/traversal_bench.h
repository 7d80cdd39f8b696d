// traversal_bench.h: `icvk bench traversal`: Mrays/s of the GPU traversal for coherent (camera)
// and incoherent (cosine-hemisphere from primary hits) rays, beside the CPU traversal of the same
// BVH on the same rays.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace icvk {

struct TraversalBenchRow {
  std::string scene;
  uint64_t triangles = 0;
  std::string rays_kind;  // "coherent" or "incoherent"
  std::string query;      // "closest" or "any"
  uint64_t rays = 0;
  uint64_t hits = 0;
  double gpu_ms = 0.0;    // best of the timed repetitions, from GPU timestamps
  double cpu_ms = 0.0;    // wall time of the CPU traversal on all hardware threads
  double nodes_per_ray = 0.0;      // work per ray, counted by the CPU traversal (same BVH, same
  double triangles_per_ray = 0.0;  // code) on up to 65536 of the rays, spread over the set
  double gpu_mrays() const { return gpu_ms > 0.0 ? static_cast<double>(rays) / (gpu_ms * 1e3) : 0.0; }
  double cpu_mrays() const { return cpu_ms > 0.0 ? static_cast<double>(rays) / (cpu_ms * 1e3) : 0.0; }
};

struct TraversalBenchSettings {
  uint32_t rays = 1u << 20;
  uint32_t repeat = 3;
  bool cpu = true;
  bool any_hit = true;
};

struct TraversalBenchScene {
  Scene scene;
  double build_ms = 0.0;
  uint32_t nodes = 0;
  uint32_t max_depth = 0;
  uint32_t max_stack = 0;
};

std::vector<TraversalBenchRow> bench_traversal(vk::Context& ctx, vk::PipelineLibrary& pipelines, const Scene& scene,
                                               const TraversalBenchSettings& settings, bool quiet);

}  // namespace icvk
