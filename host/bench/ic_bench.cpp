#include "bench/ic_bench.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "ic/cache_builder.h"
#include "render/frame_setup.h"
#include "methods/renderer.h"
#include "scene/scene_loader.h"
#include "shared/pixel_tiles.h"
#include "shared/bvh_layout.h"
#include "shared/ic_common.h"
#include "shared/lights.h"
#include "shared/rng.h"
#include "study/reference.h"
#include "util/hash.h"
#include "util/paths.h"
#include "util/progress.h"
#include "util/version.h"

namespace icvk {
namespace {

double lum(const glm::dvec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

// The converged indirect irradiance at every `spacing`-th pixel: `seeds` independent records of
// the largest stratification, with no fix-ups, averaged; and the variance of that mean.
struct Reference {
  std::vector<uint32_t> sites;
  std::vector<double> mean;      // luminance
  std::vector<double> variance;  // of the mean
};

std::filesystem::path reference_file(const Scene& scene, const RenderOptions& o, const IcBenchSettings& s) {
  std::ostringstream key;
  key << version() << "|" << scene_render_key(scene, o) << "|" << s.reference_spacing << "|" << s.reference_seeds
      << "|" << s.reference_rays << "|stratified";
  const uint64_t k = fnv1a(key.str().data(), key.str().size());
  char name[64];
  std::snprintf(name, sizeof name, "ic-reference-%016llx.bin", static_cast<unsigned long long>(k));
  return user_cache_dir() / name;
}

bool load_reference(const std::filesystem::path& path, Reference& ref) {
  std::ifstream f(path, std::ios::binary);
  uint64_t n = 0;
  if (!f.read(reinterpret_cast<char*>(&n), sizeof n) || n > (1u << 26)) return false;
  ref.sites.resize(n);
  ref.mean.resize(n);
  ref.variance.resize(n);
  f.read(reinterpret_cast<char*>(ref.sites.data()), std::streamsize(n * sizeof(uint32_t)));
  f.read(reinterpret_cast<char*>(ref.mean.data()), std::streamsize(n * sizeof(double)));
  f.read(reinterpret_cast<char*>(ref.variance.data()), std::streamsize(n * sizeof(double)));
  return bool(f);
}

void save_reference(const std::filesystem::path& path, const Reference& ref) {
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  const std::filesystem::path tmp = path.string() + ".tmp";
  std::ofstream f(tmp, std::ios::binary);
  const uint64_t n = ref.sites.size();
  f.write(reinterpret_cast<const char*>(&n), sizeof n);
  f.write(reinterpret_cast<const char*>(ref.sites.data()), std::streamsize(n * sizeof(uint32_t)));
  f.write(reinterpret_cast<const char*>(ref.mean.data()), std::streamsize(n * sizeof(double)));
  f.write(reinterpret_cast<const char*>(ref.variance.data()), std::streamsize(n * sizeof(double)));
  f.close();
  if (f) std::filesystem::rename(tmp, path, ec);
}

// `seeds` records of `rays` strata (1: a single cosine-sampled path, which is what a path tracer
// that sampled the pixel centre would trace) at every `spacing`-th pixel, or at `given` sites.
Reference sample_sites(vk::Context& ctx, vk::PipelineLibrary& pipelines, const Scene& scene, const RenderOptions& o,
                       uint32_t spacing, uint32_t seeds, uint32_t rays, const std::vector<uint32_t>* given, bool quiet,
                       const char* label) {
  const SceneTables tables = build_scene_tables(scene);
  gpu::FrameUniforms frame = frame_uniforms(scene, tables, o);
  const size_t pixels = size_t{o.width} * o.height;
  const uint64_t invocations = gpu::tiled_invocations(o.width, o.height);
  RenderBuffers buffers(ctx, tables, frame, pixels);
  vk::TimingTable timings;
  run_primary_pass(ctx, pipelines, tables, buffers.bindings(), invocations, timings);
  RenderAccumulators g;
  download_gbuffer(ctx, buffers, pixels, g);
  IcSettings raw;
  raw.rays = std::max<uint32_t>(rays, 6);
  raw.gradient_limit = raw.gradient_cap = raw.world_clamp = raw.screen_clamp = raw.neighbor_clamp = false;
  gpu::IcPush push = ic_push(raw, 2.0f * tables.scene_radius, o.max_depth);
  if (rays == 1) push.strata_m = push.strata_n = 1;
  Reference ref;
  uint32_t candidates = 0;
  // One pixel drawn at random in each spacing x spacing block (stratified): an unbiased sample of
  // the image's per-pixel error. A regular grid is not: it would sit on a coarse level's record
  // sites (where the cache returns that record's raw value) or run along a one-pixel-high feature
  // for its whole length, and weigh those pixels many times more than they occur.
  (void)candidates;
  if (given) {
    ref.sites = *given;
  } else {
    for (uint32_t by = 0; by < o.height; by += spacing) {
      for (uint32_t bx = 0; bx < o.width; bx += spacing) {
        const glm::uvec4 h = gpu::rng_hash(by * o.width + bx, 0u, 0u, 0x1cbe7c11u);
        const uint32_t x = bx + h.x % spacing, y = by + h.y % spacing;
        if (x >= o.width || y >= o.height) continue;
        const uint32_t i = y * o.width + x;
        const glm::vec4 a = g.albedo_emission[i];
        if (glm::floatBitsToUint(g.normal_material[i].w) == gpu::k_no_hit || gpu::reflects_nothing(glm::vec3(a)))
          continue;
        ref.sites.push_back(i);
      }
    }
  }
  std::vector<std::vector<double>> values(seeds);
  Progress progress(label, seeds, "seeds", quiet);
  for (uint32_t k = 0; k < seeds; ++k) {
    frame.seed = 0x9e3779b9u * (k + 1);
    buffers.frame.upload(ctx, &frame, sizeof frame);
    CacheBuilder builder(ctx, pipelines, tables, frame, buffers, raw, push, timings);
    for (const gpu::IcRecord& r : builder.compute_records(ref.sites, 0)) values[k].push_back(lum(glm::dvec3(r.irradiance)));
    progress.update(k + 1);
  }
  progress.finish();
  const size_t n = ref.sites.size();
  ref.mean.assign(n, 0.0);
  ref.variance.assign(n, 0.0);
  const double count = seeds;
  for (size_t i = 0; i < n; ++i) {
    double sum = 0, sum2 = 0;
    for (uint32_t k = 0; k < seeds; ++k) {
      sum += values[k][i];
      sum2 += values[k][i] * values[k][i];
    }
    ref.mean[i] = sum / count;
    ref.variance[i] = count > 1 ? std::max(0.0, (sum2 - sum * sum / count) / (count - 1)) / count : 0.0;
  }
  return ref;
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / double(v.size());
}

double pass_ms(const std::vector<PassTime>& passes, const std::string& name) {
  const PassTime* p = find_pass(passes, name);
  return p ? p->ms : 0.0;
}

// Indirect irradiance (luminance) at a pixel from an indirect-radiance image: pi L / albedo per
// channel (channels without albedo reflect nothing and are left out).
double irradiance_from_radiance(const RenderResult& r, uint32_t i) {
  glm::dvec3 e(0.0);
  for (int c = 0; c < 3; ++c) {
    const double a = double(r.albedo[3 * i + c]);
    e[c] = a > 0.0 ? 3.14159265358979 * double(r.indirect[3 * i + c]) / a : 0.0;
  }
  return lum(e);
}

}  // namespace

IcBenchResult bench_ic(vk::Context& ctx, vk::PipelineLibrary& pipelines, const Scene& input, const IcBenchSettings& s) {
  Scene scene = input;
  if (scene.camera_framed) scene.camera = framed_camera(scene, s.width, s.height);
  RenderOptions o = default_render_options(scene);
  o.width = s.width;
  o.height = s.height;
  IcBenchResult out;
  out.device = ctx.info().name;

  const std::filesystem::path file = reference_file(scene, o, s);
  Reference ref;
  if (!load_reference(file, ref)) {
    ref = sample_sites(ctx, pipelines, scene, o, s.reference_spacing, s.reference_seeds, s.reference_rays, nullptr, s.quiet,
                       "ic reference");
    save_reference(file, ref);
  }
  out.reference_sites = static_cast<uint32_t>(ref.sites.size());
  out.reference_mean = mean_of(ref.mean);
  out.reference_rel_noise = std::sqrt(mean_of(ref.variance)) / out.reference_mean;

  // The path tracer: two runs of pt_spp samples give its per-sample variance at the sites.
  RenderOptions pt = o;
  pt.method = RenderMethod::PathTrace;
  pt.spp = s.pt_spp;
  render_gpu(ctx, pipelines, scene, [&] { RenderOptions w = pt; w.spp = 1; return w; }());  // warm up
  pt.seed = 1;
  const RenderResult a = render_gpu(ctx, pipelines, scene, pt);
  pt.seed = 2;
  const RenderResult b = render_gpu(ctx, pipelines, scene, pt);
  double diff2 = 0;
  for (uint32_t site : ref.sites) {
    const double d = irradiance_from_radiance(a, site) - irradiance_from_radiance(b, site);
    diff2 += d * d;
  }
  out.pt_rel_rmse_1spp = std::sqrt(diff2 / (2.0 * double(ref.sites.size())) * s.pt_spp) / out.reference_mean;
  // That variance includes the pixel jitter (edges, other materials) and the 1/albedo of turning
  // radiance into irradiance. The fairer comparison is a path tracer that samples E at the same
  // G-buffer point: one cosine-sampled gather path, `centre_seeds` times per site.
  const Reference centre =
      sample_sites(ctx, pipelines, scene, o, 0, s.centre_seeds, 1, &ref.sites, s.quiet, "path-traced E at pixel centres");
  const double var_1spp = mean_of(centre.variance) * s.centre_seeds;
  out.pt_centre_rel_rmse_1spp = std::sqrt(var_1spp) / out.reference_mean;
  out.pt_ms_per_spp = (pass_ms(a.passes, "pathtrace") + pass_ms(b.passes, "pathtrace")) / (2.0 * s.pt_spp);

  RenderOptions ic = o;
  ic.method = RenderMethod::IrradianceCache;
  ic.spp = 1;
  ic.ic = s.cache;
  {
    RenderOptions warm = ic;  // compiles the cache kernels before anything is timed
    warm.width = warm.height = 64;
    Scene small = scene;
    if (small.camera_framed) small.camera = framed_camera(small, 64, 64);
    render_gpu(ctx, pipelines, small, warm);
  }
  for (float accuracy : s.accuracies) {
    ic.ic.accuracy = accuracy;
    const RenderResult r = render_gpu(ctx, pipelines, scene, ic);
    IcBenchRow row;
    row.accuracy = accuracy;
    row.records = r.ic.records;
    row.rays_per_record = r.ic.records ? double(r.ic.gather_rays) / r.ic.records : 0.0;
    row.passes = r.passes;
    row.host_passes = r.host_passes;
    row.fallback_pixels = r.ic.fallback_pixels;
    if (!r.ic_records.empty()) {
      std::vector<float> stated;
      for (const gpu::IcRecord& rec : r.ic_records) stated.push_back(rec.rel_error);
      std::nth_element(stated.begin(), stated.begin() + stated.size() / 2, stated.end());
      row.record_error_median = stated[stated.size() / 2];
    }
    for (const PassTime& p : r.passes)
      if (p.name != "direct") row.cache_ms += p.ms;
    for (const PassTime& p : r.host_passes) row.cache_ms += p.ms;
    row.wall_ms = r.wall_ms;
    row.cache_wall_ms = r.ic_wall_ms;
    row.cache_gpu_ms = r.ic_gpu_ms;
    // The cache's E (luminance) at each reference site, once.
    std::vector<double> got(ref.sites.size());
    double err2 = 0;
    for (size_t i = 0; i < ref.sites.size(); ++i) {
      const uint32_t p = ref.sites[i];
      got[i] = lum(glm::dvec3(r.ic_irradiance[3 * p], r.ic_irradiance[3 * p + 1], r.ic_irradiance[3 * p + 2]));
      err2 += (got[i] - ref.mean[i]) * (got[i] - ref.mean[i]);
    }
    {
      // How concentrated the error is: the share of the squared error in the worst 1 % of sites.
      std::vector<std::pair<double, size_t>> errs;
      for (size_t i = 0; i < ref.sites.size(); ++i) errs.push_back({(got[i] - ref.mean[i]) * (got[i] - ref.mean[i]), i});
      std::sort(errs.rbegin(), errs.rend());
      double top = 0;
      for (size_t i = 0; i < errs.size() / 100; ++i) top += errs[i].first;
      for (size_t i = 0; i < std::min<size_t>(s.worst, errs.size()); ++i) {
        const size_t k = errs[i].second;
        row.worst_sites.push_back({ref.sites[k] % s.width, ref.sites[k] / s.width, ref.mean[k], got[k]});
      }
      row.worst_share = err2 > 0 ? top / err2 : 0.0;
      // The error of the other 99 %: what the cache does away from its worst places (crevices).
      const double n99 = double(errs.size() - errs.size() / 100);
      row.rel_rmse_99 = std::sqrt(std::max(0.0, (err2 - top) / n99 - mean_of(ref.variance))) / out.reference_mean;
    }
    const double mse = std::max(0.0, err2 / double(ref.sites.size()) - mean_of(ref.variance));
    row.rel_rmse = std::sqrt(mse) / out.reference_mean;
    // Samples the path tracer needs for that error: its variance falls as 1/spp.
    const double spp = row.rel_rmse > 0 ? var_1spp / (row.rel_rmse * out.reference_mean * row.rel_rmse * out.reference_mean) : 0;
    row.pt_ms = spp * out.pt_ms_per_spp;
    out.rows.push_back(row);
  }
  return out;
}

}  // namespace icvk
