// `icvk bench traversal`: traversal speed on the default benchmark scenes (or the given ones).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "bench/traversal_bench.h"
#include "commands.h"
#include "scene/scene_loader.h"
#include "util/asset_paths.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace icvk::cli {

int run_bench_traversal(const GlobalOptions& options, const BenchOptions& bench) {
  std::vector<std::filesystem::path> scenes;
  for (const std::string& s : bench.scenes) scenes.push_back(resolve_scene_path(s));
  if (scenes.empty()) scenes = {resolve_scene_path("cornell-box"), resolve_scene_path("bench-large")};

  vk::Context ctx(context_options(options));
  vk::PipelineLibrary pipelines(ctx);
  TraversalBenchSettings settings;
  settings.rays = bench.rays;
  settings.repeat = bench.repeat;
  settings.cpu = !bench.no_cpu;

  nlohmann::json out;
  out["device"] = ctx.info().name;
  out["driver"] = ctx.info().driver_name + " " + ctx.info().driver_info;
  out["rows"] = nlohmann::json::array();
  std::printf("%-14s %9s %-10s %-7s %9s %12s %12s %10s %10s\n", "scene", "triangles", "rays", "query", "count",
              "GPU Mrays/s", "CPU Mrays/s", "nodes/ray", "tris/ray");
  for (const std::filesystem::path& path : scenes) {
    Scene scene = load_scene(path);
    for (const TraversalBenchRow& r : bench_traversal(ctx, pipelines, scene, settings, options.quiet)) {
      std::printf("%-14s %9llu %-10s %-7s %9llu %12.2f %12.2f %10.1f %10.1f\n", r.scene.c_str(),
                  static_cast<unsigned long long>(r.triangles), r.rays_kind.c_str(), r.query.c_str(),
                  static_cast<unsigned long long>(r.rays), r.gpu_mrays(), r.cpu_mrays(), r.nodes_per_ray,
                  r.triangles_per_ray);
      out["rows"].push_back({{"scene", r.scene},
                             {"triangles", r.triangles},
                             {"rays_kind", r.rays_kind},
                             {"query", r.query},
                             {"rays", r.rays},
                             {"hits", r.hits},
                             {"gpu_ms", r.gpu_ms},
                             {"gpu_mrays_per_s", r.gpu_mrays()},
                             {"cpu_ms", r.cpu_ms},
                             {"cpu_mrays_per_s", r.cpu_mrays()},
                             {"nodes_per_ray", r.nodes_per_ray},
                             {"triangles_per_ray", r.triangles_per_ray}});
    }
  }
  if (!bench.json.empty()) {
    std::ofstream f(bench.json);
    if (!(f << out.dump(2) << "\n")) throw std::runtime_error(bench.json + ": cannot write");
  }
  return 0;
}

}  // namespace icvk::cli
