#include "bench/material_bench.h"

#include <algorithm>
#include <cstdio>

#include "methods/renderer.h"

namespace icvk {

Scene lambertian_twin(const Scene& scene) {
  Scene twin = scene;
  for (Material& m : twin.materials) {
    if (m.type == MaterialType::conductor) m.albedo = m.specular;
    if (m.type == MaterialType::phong) m.albedo = glm::min(m.albedo + m.specular, glm::vec3(1.0f));
    m.type = MaterialType::diffuse;
  }
  return twin;
}

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

MaterialBenchRow measure(vk::Context& ctx, const Scene& scene, const char* variant, const MaterialBenchSettings& s) {
  MaterialBenchRow row;
  row.variant = variant;
  row.features = joined(feature_names(scene_features(scene)));
  RenderOptions o = default_render_options(scene);
  o.method = RenderMethod::PathTrace;
  o.width = s.width;
  o.height = s.height;
  o.spp = s.spp;
  // A fresh pipeline library, so the first render's first dispatch shows this variant's compile
  // (Mesa's on-disk shader cache can still answer it: run with MESA_SHADER_CACHE_DISABLE=true to
  // see the compile itself).
  vk::PipelineLibrary pipelines(ctx);
  for (uint32_t k = 0; k <= s.repeat; ++k) {
    const RenderResult r = render_gpu(ctx, pipelines, scene, o);
    if (k == 0) {
      for (const CompiledPipeline& c : r.compiled) {
        if (c.kernel == "passes/pathtrace") {
          row.first_dispatch_ms = c.first_dispatch_ms;
          row.constants = c.constants;
        }
      }
      continue;  // the first render pays the compiles
    }
    const PassTime* p = find_pass(r.passes, "pathtrace");
    const double gpu = p ? p->ms : r.wall_ms;
    if (k == 1 || gpu < row.pathtrace_gpu_ms) {
      row.pathtrace_gpu_ms = gpu;
      row.wall_ms = r.wall_ms;
      row.rays = r.rays;
    }
    if (!s.quiet) std::fprintf(stderr, "bench materials: %s run %u/%u: %.1f ms\n", variant, k, s.repeat, gpu);
  }
  return row;
}

}  // namespace

std::vector<MaterialBenchRow> bench_materials(vk::Context& ctx, const Scene& scene, const MaterialBenchSettings& s) {
  return {measure(ctx, scene, "as given", s), measure(ctx, lambertian_twin(scene), "lambertian", s)};
}

}  // namespace icvk
