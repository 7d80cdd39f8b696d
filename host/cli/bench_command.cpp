// `icvk bench traversal`: traversal speed on the default benchmark scenes (or the given ones).
// `icvk bench ic`: the irradiance cache against the path tracer. `icvk bench materials`: what
// glossy materials cost the path tracer.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "bench/ic_bench.h"
#include "bench/material_bench.h"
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

int run_bench_ic(const GlobalOptions& options, const BenchIcOptions& bench) {
  const Scene scene = load_scene(resolve_scene_path(bench.scene));
  vk::Context ctx(context_options(options));
  vk::PipelineLibrary pipelines(ctx);
  IcBenchSettings s;
  if (!bench.accuracies.empty()) s.accuracies = bench.accuracies;
  s.width = s.height = bench.size;
  s.cache = ic_settings_from(bench.ic);
  s.worst = bench.worst;
  s.quiet = options.quiet;
  validate(s.cache);
  const IcBenchResult r = bench_ic(ctx, pipelines, scene, s);

  std::printf("scene %s at %ux%u on %s\n", scene.name.c_str(), s.width, s.height, r.device.c_str());
  std::printf("reference: %u sites (one at random in every %u x %u block), %u x %u-ray records each, mean E %.4f, own noise %.2f %%\n",
              r.reference_sites, s.reference_spacing, s.reference_spacing, s.reference_seeds, s.reference_rays, r.reference_mean,
              100.0 * r.reference_rel_noise);
  std::printf("path tracer: %.1f ms per spp; relative RMSE of E at 1 spp %.1f %% (rendered pixels), %.1f %% (pixel centres,\n"
              "  used for PT ms below)\n",
              r.pt_ms_per_spp, 100.0 * r.pt_rel_rmse_1spp, 100.0 * r.pt_centre_rel_rmse_1spp);
  std::printf("%8s %8s %9s %9s %9s %9s %9s %10s %10s %9s %9s %8s\n", "a", "records", "rays/rec", "gbuf ms", "cover ms",
              "record ms", "splat ms", "host ms", "cache ms", "rel RMSE", "PT ms", "speedup");
  nlohmann::json rows = nlohmann::json::array();
  for (const IcBenchRow& row : r.rows) {
    auto gpu = [&](const char* name) {
      const PassTime* p = find_pass(row.passes, name);
      return p ? p->ms : 0.0;
    };
    double host = 0;
    for (const PassTime& p : row.host_passes) host += p.ms;
    const double speedup = row.cache_ms > 0 ? row.pt_ms / row.cache_ms : 0.0;
    std::printf("%8.3f %8u %9.0f %9.1f %9.1f %9.1f %9.1f %10.1f %10.1f %8.2f%% %9.0f %7.1fx\n", double(row.accuracy),
                row.records, row.rays_per_record, gpu("primary"), gpu("ic coverage"), gpu("ic records"),
                gpu("ic splat") + gpu("ic resolve"), host, row.cache_ms, 100.0 * row.rel_rmse, row.pt_ms, speedup);
    for (const IcBenchSite& w : row.worst_sites)
      std::printf("         worst site (%u, %u): reference %.5f, cache %.5f (%+.1f %%)\n", w.x, w.y, w.reference, w.cache,
                  w.reference > 0 ? 100.0 * (w.cache / w.reference - 1.0) : 0.0);
    nlohmann::json passes = nlohmann::json::object();
    for (const PassTime& p : row.passes) passes[p.name] = p.ms;
    for (const PassTime& p : row.host_passes) passes["host " + p.name] = p.ms;
    rows.push_back({{"accuracy", row.accuracy},
                    {"records", row.records},
                    {"rays_per_record", row.rays_per_record},
                    {"pass_ms", passes},
                    {"cache_ms", row.cache_ms},
                    {"wall_ms", row.wall_ms},
                    {"cache_wall_ms", row.cache_wall_ms},
                    {"cache_gpu_ms", row.cache_gpu_ms},
                    {"rel_rmse", row.rel_rmse},
                    {"pt_ms_same_error", row.pt_ms},
                    {"speedup", speedup},
                    {"fallback_pixels", row.fallback_pixels},
                    {"worst_1pct_error_share", row.worst_share},
                    {"rel_rmse_best_99pct", row.rel_rmse_99},
                    {"record_error_median", row.record_error_median}});
    std::printf("         fallback pixels %u; the worst 1 %% of sites hold %.0f %% of the squared error; the other\n"
                "         99 %% have %.2f %% relative RMSE\n",
                row.fallback_pixels, 100.0 * row.worst_share, 100.0 * row.rel_rmse_99);
    std::printf("         the records state a median relative error of %.2f %% (their own noise)\n",
                100.0 * row.record_error_median);
    const double idle = row.cache_wall_ms > 0 ? std::max(0.0, row.cache_wall_ms - row.cache_gpu_ms) : 0.0;
    std::printf("         cache wall %.1f ms, of which GPU passes %.1f ms: the GPU waited %.1f ms (%.0f %%) between them\n",
                row.cache_wall_ms, row.cache_gpu_ms, idle, row.cache_wall_ms > 0 ? 100.0 * idle / row.cache_wall_ms : 0.0);
  }
  std::printf("cache ms = G-buffer + coverage + records + splat + resolve (GPU) + host steps; the direct pass is\n"
              "left out of both sides (the error is of the indirect irradiance). PT ms = spp needed x ms per spp.\n");
  if (!bench.json.empty()) {
    const nlohmann::json out = {{"scene", scene.name},
                                {"device", r.device},
                                {"size", s.width},
                                {"reference", {{"sites", r.reference_sites}, {"mean", r.reference_mean},
                                               {"rel_noise", r.reference_rel_noise}}},
                                {"pt", {{"ms_per_spp", r.pt_ms_per_spp}, {"rel_rmse_1spp", r.pt_rel_rmse_1spp},
                                        {"centre_rel_rmse_1spp", r.pt_centre_rel_rmse_1spp}}},
                                {"rows", rows}};
    std::ofstream f(bench.json);
    if (!(f << out.dump(2) << "\n")) throw std::runtime_error(bench.json + ": cannot write");
  }
  return 0;
}

int run_bench_materials(const GlobalOptions& options, const BenchMaterialsOptions& bench) {
  const Scene scene = load_scene(resolve_scene_path(bench.scene));
  vk::Context ctx(context_options(options));
  MaterialBenchSettings s;
  s.width = s.height = bench.size;
  s.spp = bench.spp;
  s.repeat = bench.repeat;
  s.quiet = options.quiet;
  const std::vector<MaterialBenchRow> rows = bench_materials(ctx, scene, s);
  std::printf("scene %s at %ux%u, %u spp, path tracer, on %s\n", scene.name.c_str(), s.width, s.height, s.spp,
              ctx.info().name.c_str());
  std::printf("%-11s %10s %12s %10s %9s %14s  %s\n", "variant", "Mrays", "GPU ms", "ns/ray", "Mrays/s", "1st dispatch ms",
              "features / constants");
  nlohmann::json out = nlohmann::json::array();
  for (const MaterialBenchRow& r : rows) {
    std::printf("%-11s %10.2f %12.1f %10.1f %9.2f %14.1f  %s / %s\n", r.variant.c_str(), double(r.rays) / 1e6,
                r.pathtrace_gpu_ms, r.ns_per_ray(), r.ns_per_ray() > 0 ? 1e3 / r.ns_per_ray() : 0.0, r.first_dispatch_ms,
                r.features.c_str(), r.constants.c_str());
    out.push_back({{"variant", r.variant}, {"features", r.features}, {"rays", r.rays},
                   {"pathtrace_gpu_ms", r.pathtrace_gpu_ms}, {"wall_ms", r.wall_ms}, {"ns_per_ray", r.ns_per_ray()},
                   {"first_dispatch_ms", r.first_dispatch_ms}, {"constants", r.constants}});
  }
  const double ratio = rows[1].ns_per_ray() > 0 ? rows[0].ns_per_ray() / rows[1].ns_per_ray() : 0.0;
  std::printf("glossy / lambertian time per ray: %.2fx (the target is at most 1.3x)\n", ratio);
  if (!bench.json.empty()) {
    std::ofstream f(bench.json);
    const nlohmann::json doc = {{"scene", scene.name}, {"device", ctx.info().name}, {"size", s.width},
                                {"spp", s.spp}, {"rows", out}, {"ratio", ratio}};
    if (!(f << doc.dump(2) << "\n")) throw std::runtime_error(bench.json + ": cannot write");
  }
  return 0;
}

}  // namespace icvk::cli
