// material_bench.h: `icvk bench materials`: what glossy materials cost the path tracer. The scene
// as it is and its Lambertian twin (every material diffuse, albedo kept or, for a conductor, its
// F0) are path-traced alike; the figures are GPU time per ray (so that paths of other lengths
// compare), Mrays/s and the first-dispatch (compile) time of each pipeline.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace icvk {

struct MaterialBenchSettings {
  uint32_t width = 256, height = 256;
  uint32_t spp = 16;
  uint32_t repeat = 3;  // timed renders per variant, the fastest kept
  bool quiet = false;
};

struct MaterialBenchRow {
  std::string variant;       // "as given" or "lambertian"
  std::string features;      // feature_names
  uint64_t rays = 0;
  double pathtrace_gpu_ms = 0.0;  // the pathtrace pass's GPU time (timestamps)
  double wall_ms = 0.0;
  double first_dispatch_ms = 0.0; // the pathtrace pipeline's first dispatch, its compile included
  std::string constants;          // its specialization constants
  double ns_per_ray() const { return rays ? 1e6 * pathtrace_gpu_ms / double(rays) : 0.0; }
};

// Every material diffuse: the albedo kept (a conductor takes its F0, a Phong kd + ks), so that the
// twin reflects about as much light and its paths are about as long.
Scene lambertian_twin(const Scene& scene);

std::vector<MaterialBenchRow> bench_materials(vk::Context& ctx, const Scene& scene, const MaterialBenchSettings& s);

}  // namespace icvk
