// ic_bench.h: `icvk bench ic`: what the irradiance cache's accuracy costs in time. For a few
// accuracies: records, time per pass, total time, and the relative RMSE of the indirect
// irradiance against a converged reference; and the path tracer's time to reach the same error.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "render/render_types.h"
#include "scene/scene.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace icvk {

struct IcBenchSettings {
  std::vector<float> accuracies = {0.6f, 0.5f, 0.4f, 0.3f};
  uint32_t width = 512, height = 512;
  IcSettings cache;            // everything but the accuracy
  uint32_t reference_spacing = 8;   // the reference is computed at every 8th pixel in x and y
  uint32_t reference_seeds = 6;     // independent records per reference site, averaged
  uint32_t reference_rays = 1600;   // strata per reference record (the most a record holds)
  uint32_t pt_spp = 16;             // per run; the path tracer's variance comes from two runs
  uint32_t centre_seeds = 32;       // single gather paths per site for the pixel-centre path tracer
  uint32_t worst = 0;               // how many of the worst sites each row lists
  bool quiet = false;
};

// A reference site and what the cache gave there (luminance of E).
struct IcBenchSite {
  uint32_t x = 0, y = 0;
  double reference = 0, cache = 0;
};

struct IcBenchRow {
  float accuracy = 0;
  uint32_t records = 0;
  double rays_per_record = 0;
  std::vector<PassTime> passes;       // GPU ms
  std::vector<PassTime> host_passes;  // CPU ms
  double cache_ms = 0;   // G-buffer + every cache pass (GPU) + the host steps: the indirect light's cost
  double wall_ms = 0;    // the whole render call, direct pass (1 spp) and transfers included
  double cache_wall_ms = 0;  // wall time of the cache alone (build, splat, resolve)
  double cache_gpu_ms = 0;   // the GPU time of its passes: the rest is what the GPU waited for
  double rel_rmse = 0;   // of the indirect irradiance (luminance), reference noise removed
  double pt_ms = 0;      // the path tracer's time to the same relative RMSE
  uint32_t fallback_pixels = 0;
  double worst_share = 0;  // share of the squared error in the worst 1 % of sites
  double rel_rmse_99 = 0;  // rel_rmse over the other 99 % of sites
  double record_error_median = 0;  // the relative error the records state (IcRecord::rel_error)
  std::vector<IcBenchSite> worst_sites;  // IcBenchSettings::worst of them, the largest squared error first
};

struct IcBenchResult {
  std::string device;
  double reference_mean = 0;       // mean indirect irradiance (luminance) at the reference sites
  double reference_rel_noise = 0;  // the reference's own relative RMSE
  uint32_t reference_sites = 0;
  double pt_ms_per_spp = 0;
  double pt_rel_rmse_1spp = 0;     // relative RMSE of one path-traced sample per pixel (the render's)
  double pt_centre_rel_rmse_1spp = 0;  // the same for one path from the pixel's G-buffer point: the PT
                                       // time to an error (PT ms) is computed from this, the smaller
  std::vector<IcBenchRow> rows;
};

IcBenchResult bench_ic(vk::Context& ctx, vk::PipelineLibrary& pipelines, const Scene& scene, const IcBenchSettings& s);

}  // namespace icvk
