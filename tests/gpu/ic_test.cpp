// The irradiance cache on the GPU: analytic scenes (furnace, sky-plane), the CPU reference of the
// records and of the splat (same shared code), determinism, the Cornell box against the path
// tracer, and finite results in corners and at grazing angles.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <bit>
#include <cmath>
#include <cstdio>
#include <vector>

#include "ic/cache_builder.h"
#include "ic/cpu_cache.h"
#include "render/frame_setup.h"
#include "methods/renderer.h"
#include "scene/scene_loader.h"
#include "shared/pixel_tiles.h"
#include "shared/bvh_layout.h"
#include "shared/ic_common.h"
#include "shared/ic_horizon.h"
#include "support/gpu_env.h"
#include "support/image_stats.h"
#include "util/asset_paths.h"

namespace icvk::test {
namespace {

Scene builtin(const char* name) { return load_scene(resolve_scene_path(name)); }

RenderOptions ic_options(const Scene& scene, uint32_t size, uint32_t seed = 1) {
  RenderOptions o = default_render_options(scene);
  o.method = RenderMethod::IrradianceCache;
  o.width = o.height = size;
  o.spp = 4;
  o.seed = seed;
  o.ic.rays = 256;
  return o;
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void expect_finite_records(const std::vector<gpu::IcRecord>& records) {
  for (const gpu::IcRecord& r : records) {
    ASSERT_TRUE(finite(r.irradiance) && finite(r.rot_grad_r) && finite(r.rot_grad_g) && finite(r.rot_grad_b) &&
                finite(r.trans_grad_r) && finite(r.trans_grad_g) && finite(r.trans_grad_b))
        << "record at pixel " << r.site;
    ASSERT_TRUE(std::isfinite(r.radius) && r.radius > 0.0f) << "record at pixel " << r.site << " radius " << r.radius;
    ASSERT_GE(r.irradiance.x, 0.0f);
  }
}

class Cache : public GpuTest {
 protected:
  RenderResult render(const Scene& scene, const RenderOptions& o) { return render_gpu(ctx(), pipelines(), scene, o); }
};

// The cache build outside the renderer, for comparing its GPU passes with the CPU reference.
struct Build {
  SceneTables tables;
  gpu::FrameUniforms frame;
  RenderBuffers buffers;
  RenderAccumulators g;
  vk::TimingTable timings;
  CacheBuilder builder;
  Build(vk::Context& ctx, vk::PipelineLibrary& pipelines, const Scene& scene, const RenderOptions& o)
      : tables(build_scene_tables(scene)),
        frame(frame_uniforms(scene, tables, o)),
        buffers(ctx, tables, frame, size_t{o.width} * o.height),
        builder((run_primary(ctx, pipelines, o), ctx), pipelines, tables, frame, buffers, o.ic,
                ic_push(o.ic, 2.0f * tables.scene_radius, o.max_depth), timings) {}
  int run_primary(vk::Context& ctx, vk::PipelineLibrary& pipelines, const RenderOptions& o) {
    const uint64_t invocations = gpu::tiled_invocations(o.width, o.height);
    run_primary_pass(ctx, pipelines, tables, buffers.bindings(), invocations, timings);
    download_gbuffer(ctx, buffers, size_t{o.width} * o.height, g);
    return 0;
  }
  GBufferView view() const { return {&g.position_depth, &g.normal_material, &g.geometry_cone}; }
};

TEST_F(Cache, FurnaceReproducesOneOverOneMinusAlbedoWithFlatGradients) {
  const Scene scene = builtin("furnace");  // a = 0.5, e = 1: L = 2; the indirect part of the incoming light is 1
  RenderOptions o = ic_options(scene, 32);
  o.max_depth = 40;
  o.spp = 16;
  const RenderResult r = render(scene, o);
  ASSERT_GT(r.ic.records, 0u);
  expect_finite_records(r.ic_records);
  double sum = 0, rot = 0;
  for (const gpu::IcRecord& rec : r.ic_records) {
    sum += rec.irradiance.x;
    // No direction is brighter than another: the gradients are noise, small against E over the
    // footprint (the rotational one is the noisier: its tan theta weight grows toward the horizon).
    const float reach = o.ic.accuracy * rec.radius;
    EXPECT_LT(glm::length(rec.trans_grad_r) * reach, 0.1f * rec.irradiance.x) << "record at " << rec.site;
    EXPECT_LT(glm::length(rec.rot_grad_r), 0.4f * rec.irradiance.x) << "record at " << rec.site;
    rot += glm::length(rec.rot_grad_r) / rec.irradiance.x;
  }
  EXPECT_LT(rot / double(r.ic_records.size()), 0.12) << "mean |grad_r| / E at 256 rays";
  const double mean_e = sum / double(r.ic_records.size());
  EXPECT_NEAR(mean_e, 3.14159265, 0.01 * 3.14159265) << "E_indirect = pi * (L_in - e)";
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(channel_mean(r.color, c).mean, 2.0, 0.02) << "channel " << c;
  EXPECT_EQ(r.ic.fallback_pixels, 0u);
}

TEST_F(Cache, SkyPlaneCachedIrradianceIsPiTimesSkyRadiance) {
  const Scene scene = builtin("sky-plane");  // E = pi L, L_out = a E / pi = 0.5
  RenderOptions o = ic_options(scene, 32);
  o.ic.cache_direct = true;  // the records hold the sky's (direct) light
  const RenderResult r = render(scene, o);
  ASSERT_GT(r.ic.records, 0u);
  for (const gpu::IcRecord& rec : r.ic_records) {
    EXPECT_NEAR(rec.irradiance.x, 3.14159265f, 1e-4f);
    EXPECT_EQ(glm::length(rec.trans_grad_r), 0.0f) << "uniform radiance: every wall term is 0";
  }
  for (float v : r.color) ASSERT_NEAR(v, 0.5f, 1e-4f);
  // Per-pixel direct light instead: nothing is left for the cache (there is no second bounce).
  const RenderResult d = render(scene, ic_options(scene, 32));
  for (float v : d.ic_irradiance) ASSERT_EQ(v, 0.0f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(channel_mean(d.color, c).mean, 0.5, 0.01);
}

// Leak control's packed reaches (shared/ic_horizon.h), sector by sector, to 1e-3 relative.
bool same_reaches(const glm::uvec4& a, const glm::uvec4& b) {
  for (uint32_t s = 0; s < 8; ++s) {
    const float x = gpu::ic_horizon_reach(a, s), y = gpu::ic_horizon_reach(b, s);
    if (std::fabs(x - y) > 1e-3f * std::max(x, y)) return false;
  }
  return true;
}

// The records of every 97th pixel at 40^2, on the GPU and the CPU twin; how many differ.
size_t records_unlike_the_cpu(vk::Context& context, vk::PipelineLibrary& cache, const RenderOptions& o, size_t* compared) {
  const Scene scene = builtin("cornell-box");
  Build b(context, cache, scene, o);
  std::vector<uint32_t> sites;
  for (uint32_t i = 0; i < 40u * 40u; i += 97)
    if (std::bit_cast<uint32_t>(b.g.normal_material[i].w) != gpu::k_no_hit) sites.push_back(i);
  const std::vector<gpu::IcRecord> gpu_records = b.builder.compute_records(sites, 2);
  gpu::IcPush p = ic_push(o.ic, 2.0f * b.tables.scene_radius, o.max_depth);
  const std::vector<gpu::IcRecord> cpu = cpu_records(b.tables, b.frame, p, b.view(), sites, 2);
  EXPECT_EQ(gpu_records.size(), cpu.size());
  if (gpu_records.size() != cpu.size()) return cpu.size();
  auto close = [](const glm::vec3& a, const glm::vec3& c, float scale) { return glm::length(a - c) <= 1e-3f * scale + 1e-6f; };
  size_t mismatched = 0;
  for (size_t i = 0; i < cpu.size(); ++i) {
    const gpu::IcRecord &g = gpu_records[i], &c = cpu[i];
    const float e = glm::length(c.irradiance);
    const float gt = std::max(glm::length(c.trans_grad_r), e);
    const bool same = close(g.irradiance, c.irradiance, e) && close(g.rot_grad_g, c.rot_grad_g, std::max(e, glm::length(c.rot_grad_g))) &&
                      close(g.trans_grad_g, c.trans_grad_g, gt) && std::fabs(g.radius - c.radius) <= 1e-3f * c.radius &&
                      g.level_flags == c.level_flags && g.site == c.site && g.samples == c.samples &&
                      g.supersampled == c.supersampled &&
                      std::fabs(g.rel_error - c.rel_error) <= 1e-3f * c.rel_error + 1e-6f &&
                      same_reaches(g.horizon, c.horizon) && same_reaches(g.overhead, c.overhead);
    if (!same) ++mismatched;
  }
  *compared = cpu.size();
  return mismatched;
}

TEST_F(Cache, GpuRecordsMatchTheCpuReference) {
  const Scene scene = builtin("cornell-box");
  // Plain, and super-sampled (shared/ic_refine.h) with stratified first light samples
  // (ic_light_point): the refinement's counts, its loop bounds within lavapipe's cap, its lanes'
  // order of sums and the light points are the CPU twin's.
  for (float record_error : {0.0f, 0.01f}) {
    RenderOptions o = ic_options(scene, 40);
    o.ic.record_error = record_error;
    o.ic.light_strata = record_error > 0.0f;
    size_t compared = 0;
    const size_t mismatched = records_unlike_the_cpu(ctx(), pipelines(), o, &compared);
    // A path that grazes an edge may go another way on the GPU (fused multiply-adds): allow one in 20.
    EXPECT_LE(mismatched, compared / 20) << "of " << compared << ", record error " << record_error;
  }
}

// The error each record states (IcRecord::rel_error) against the spread of the same records traced
// with another seed: E[(E1 - E2)^2] = 2 sigma^2. Without super-samples the pair estimator also
// counts the true change between neighbouring cells, so it may err high, never far low; with them
// (shared/ic_refine.h) a super-sampled stratum states its samples' own variance.
TEST_F(Cache, RecordsStateTheirNoiseAsTheSpreadBetweenSeedsShowsIt) {
  const Scene scene = builtin("cornell-box");
  double observed_by_target[2] = {0.0, 0.0}, samples_by_target[2] = {0.0, 0.0};
  const float targets[2] = {0.0f, 0.02f};
  for (int t = 0; t < 2; ++t) {
    std::vector<gpu::IcRecord> runs[2];
    std::vector<uint32_t> sites;
    for (uint32_t seed = 0; seed < 2; ++seed) {
      RenderOptions o = ic_options(scene, 48, seed + 1);
      o.ic.record_error = targets[t];
      Build b(ctx(), pipelines(), scene, o);
      if (sites.empty())
        for (uint32_t i = 0; i < 48u * 48u; i += 29)
          if (std::bit_cast<uint32_t>(b.g.normal_material[i].w) != gpu::k_no_hit) sites.push_back(i);
      runs[seed] = b.builder.compute_records(sites, 2);
    }
    ASSERT_GT(sites.size(), 50u);
    double stated = 0.0, observed = 0.0, samples = 0.0;
    for (size_t i = 0; i < sites.size(); ++i) {
      const double e1 = gpu::ic_luminance(runs[0][i].irradiance), e2 = gpu::ic_luminance(runs[1][i].irradiance);
      ASSERT_GT(e1 + e2, 0.0) << "site " << sites[i];
      const double mean = 0.5 * (e1 + e2);
      observed += 0.5 * (e1 - e2) * (e1 - e2) / (mean * mean);
      stated += 0.5 * (double(runs[0][i].rel_error) * runs[0][i].rel_error + double(runs[1][i].rel_error) * runs[1][i].rel_error);
      samples += runs[0][i].samples;
      EXPECT_GT(runs[0][i].rel_error, 0.0f) << "site " << sites[i];
    }
    stated = std::sqrt(stated / double(sites.size()));
    observed = std::sqrt(observed / double(sites.size()));
    samples /= double(sites.size());
    std::printf("record noise at %zu sites (256 strata, record error %.2f): stated %.2f %%, between seeds %.2f %%, %.0f samples\n",
                sites.size(), double(targets[t]), 100.0 * stated, 100.0 * observed, samples);
    EXPECT_GT(stated, 0.7 * observed) << targets[t];
    EXPECT_LT(stated, 2.0 * observed) << targets[t];
    if (t > 0) {
      EXPECT_LE(samples, 4.0 * 256.0);
    }
    observed_by_target[t] = observed;
    samples_by_target[t] = samples;
  }
  // The super-samples lower the noise, and about as much as their number spread evenly would
  // (measured 7.84 -> 4.64 % for 3.3x the samples, evenly 4.3 %): the Cornell box's record noise
  // is the paths' everywhere, not a few strata's (docs/irradiance-cache.md, "Records with a stated
  // noise level"); the cone of RecordRefinement is the case where they buy more.
  EXPECT_LT(observed_by_target[1], 0.7 * observed_by_target[0]);
  EXPECT_LT(observed_by_target[1], 1.15 * observed_by_target[0] * std::sqrt(samples_by_target[0] / samples_by_target[1]));
}

TEST_F(Cache, GpuSplatMatchesCpuInterpolationOfTheSameRecords) {
  const Scene scene = builtin("cornell-box");
  RenderOptions o = ic_options(scene, 48);
  Build b(ctx(), pipelines(), scene, o);
  IcStats stats;
  std::vector<PassTime> host;
  ASSERT_TRUE(b.builder.build(stats, host, {}));
  ASSERT_GT(stats.records, 10u);
  for (bool with_value : {false, true}) {
    b.builder.splat(with_value, glm::vec3(0.25f));
    const std::vector<glm::vec4> gpu_result = b.builder.result().download<glm::vec4>(ctx(), 48 * 48);
    const std::vector<glm::vec4> cpu =
        cpu_splat(b.frame, b.builder.push(), b.view(), b.builder.records(), b.builder.bins(), with_value);
    for (size_t i = 0; i < cpu.size(); ++i) {
      for (int c = 0; c < 4; ++c) {
        const float want = cpu[i][c], got = gpu_result[i][c];
        ASSERT_NEAR(got, want, 1e-5f * std::max(1.0f, std::fabs(want))) << "pixel " << i << " channel " << c;
      }
    }
  }
}

// Hessian records (issue #6): elliptical records on the GPU against the CPU reference, their
// footprint in the splat, and a render.

RenderOptions hessian_options(const Scene& scene, uint32_t size, IcHessian variant = IcHessian::Occlusion) {
  RenderOptions o = ic_options(scene, size);
  IcSettings s;
  use_metric(s, IcMetric::Hessian);
  s.rays = 256;
  s.hessian = variant;
  o.ic = s;
  return o;
}

// An ellipse's geometry independent of how its axes are named: the tangent quadratic form
// u u^T / R_u^2 + v v^T / R_v^2 (a sign flip of axis_u, or axes that turn in a near-circle, leave
// it alone), and a channel's Hessian as a 3x3 world-space matrix.
glm::mat3 ellipse_form(const gpu::IcRecord& r) {
  const glm::vec3 u = r.axis_u, v = glm::cross(r.normal, r.axis_u);
  return glm::outerProduct(u, u) / (r.radius * r.radius) + glm::outerProduct(v, v) / (r.radius_v * r.radius_v);
}
glm::mat3 world_hessian(const gpu::IcRecord& r, const glm::vec3& h) {
  const glm::vec3 u = r.axis_u, v = glm::cross(r.normal, r.axis_u);
  return h.x * glm::outerProduct(u, u) + h.y * (glm::outerProduct(u, v) + glm::outerProduct(v, u)) +
         h.z * glm::outerProduct(v, v);
}
float frobenius(const glm::mat3& m) {
  float s = 0.0f;
  for (int i = 0; i < 3; ++i) s += glm::dot(m[i], m[i]);
  return std::sqrt(s);
}

TEST_F(Cache, GpuHessianRecordsMatchTheCpuReference) {
  const Scene scene = builtin("cornell-box");
  for (IcHessian variant : {IcHessian::Occlusion, IcHessian::Radiometric}) {
    SCOPED_TRACE(hessian_name(variant));
    // 80 x 80: pixels small enough that many records keep their Hessian radii (at 40 x 40 nearly
    // all are raised to the minimum radius, which makes them circles).
    const RenderOptions o = hessian_options(scene, 80, variant);
    Build b(ctx(), pipelines(), scene, o);
    std::vector<uint32_t> sites;
    for (uint32_t i = 0; i < 80u * 80u; i += 113)
      if (std::bit_cast<uint32_t>(b.g.normal_material[i].w) != gpu::k_no_hit) sites.push_back(i);
    const std::vector<gpu::IcRecord> gpu_records = b.builder.compute_records(sites, 2);
    const gpu::IcPush p = ic_push(o.ic, 2.0f * b.tables.scene_radius, o.max_depth);
    ASSERT_EQ(p.metric, gpu::k_ic_metric_hessian);
    const std::vector<gpu::IcRecord> cpu = cpu_records(b.tables, b.frame, p, b.view(), sites, 2);
    ASSERT_EQ(gpu_records.size(), cpu.size());
    // Worst relative differences over the records that match, per quantity (measured, for the record).
    float worst_e = 0, worst_radius = 0, worst_unclamped = 0, worst_form = 0, worst_hessian = 0, worst_lambda = 0;
    size_t mismatched = 0, anisotropic = 0, flipped = 0;
    for (size_t i = 0; i < cpu.size(); ++i) {
      const gpu::IcRecord &g = gpu_records[i], &c = cpu[i];
      const float e = glm::length(c.irradiance);
      const float d_e = glm::length(g.irradiance - c.irradiance) / std::max(e, 1e-6f);
      const float d_radius = std::max(std::fabs(g.radius - c.radius) / c.radius, std::fabs(g.radius_v - c.radius_v) / c.radius_v);
      // Before the clamps: (eps / |lambda|)^(1/4) of an eigenvalue near 0 is large and moves most.
      const float d_unclamped = std::max(std::fabs(g.radius_unclamped - c.radius_unclamped) / c.radius_unclamped,
                                         std::fabs(g.radius_v_unclamped - c.radius_v_unclamped) / c.radius_v_unclamped);
      const float d_form = frobenius(ellipse_form(g) - ellipse_form(c)) / frobenius(ellipse_form(c));
      float d_hessian = 0.0f;
      const glm::vec3 gh[3] = {g.hess_r, g.hess_g, g.hess_b}, ch[3] = {c.hess_r, c.hess_g, c.hess_b};
      for (int k = 0; k < 3; ++k) {
        const float scale = std::max(frobenius(world_hessian(c, ch[k])), 1e-6f * e);
        d_hessian = std::max(d_hessian, frobenius(world_hessian(g, gh[k]) - world_hessian(c, ch[k])) / scale);
      }
      const float lscale = std::max({std::fabs(c.lambda_u), std::fabs(c.lambda_v), 1e-12f});
      const float d_lambda = std::max(std::fabs(g.lambda_u - c.lambda_u), std::fabs(g.lambda_v - c.lambda_v)) / lscale;
      const bool same = d_e <= 1e-3f && d_radius <= 1e-3f && d_unclamped <= 1e-2f && d_form <= 2e-3f && d_hessian <= 1e-3f && d_lambda <= 1e-3f &&
                        g.level_flags == c.level_flags && g.site == c.site && std::fabs(glm::dot(g.axis_u, c.normal)) < 1e-4f;
      if (!same) {
        ++mismatched;
        std::printf("  %s record %zu (site %u) differs: E %.3g, radii %.3g (unclamped %.3g), ellipse %.3g, Hessian %.3g, "
                    "lambda %.3g, flags %u/%u\n",
                    hessian_name(variant), i, c.site, double(d_e), double(d_radius), double(d_unclamped), double(d_form),
                    double(d_hessian),
                    double(d_lambda), g.level_flags, c.level_flags);
        continue;
      }
      worst_e = std::max(worst_e, d_e);
      worst_radius = std::max(worst_radius, d_radius);
      worst_unclamped = std::max(worst_unclamped, d_unclamped);
      worst_form = std::max(worst_form, d_form);
      worst_hessian = std::max(worst_hessian, d_hessian);
      worst_lambda = std::max(worst_lambda, d_lambda);
      anisotropic += c.radius_v > 1.05f * c.radius;
      flipped += glm::dot(g.axis_u, c.axis_u) < 0.0f;
      EXPECT_GE(g.radius_v, g.radius) << "record " << i;
    }
    std::printf("%s: %zu records, %zu mismatched, %zu anisotropic, %zu axis_u flipped; worst relative E %.3g, radii %.3g "
                "(unclamped %.3g), ellipse %.3g, Hessian %.3g, lambda %.3g\n",
                hessian_name(variant), cpu.size(), mismatched, anisotropic, flipped, double(worst_e), double(worst_radius),
                double(worst_unclamped),
                double(worst_form), double(worst_hessian), double(worst_lambda));
    EXPECT_GE(cpu.size(), 20u);
    EXPECT_GT(anisotropic, 0u) << "no elliptical record to compare";
    // A path that grazes an edge may go another way on the GPU (fused multiply-adds): allow one in 20.
    EXPECT_LE(mismatched, cpu.size() / 20) << "of " << cpu.size();
  }
}

TEST_F(Cache, HessianSplatSeesTheSameEllipsesAsTheCpu) {
  const Scene scene = builtin("cornell-box");
  const uint32_t size = 48;
  for (bool second_order : {false, true}) {
    SCOPED_TRACE(second_order ? "second order" : "first order");
    RenderOptions o = hessian_options(scene, size);
    o.ic.rays = 64;
    o.ic.second_order = second_order;
    Build b(ctx(), pipelines(), scene, o);
    ASSERT_EQ((b.builder.push().flags & gpu::k_ic_second_order) != 0, second_order);
    IcStats stats;
    std::vector<PassTime> host;
    ASSERT_TRUE(b.builder.build(stats, host, {}));
    ASSERT_GT(stats.records, 10u);
    // The records the build made, then the same records with every third one stretched to an
    // aspect of 3 and its axes turned in the tangent plane: strongly elliptical footprints.
    const std::vector<gpu::IcRecord> built = b.builder.records();
    std::vector<gpu::IcRecord> stretched(built.begin(), built.end());
    for (size_t i = 0; i < stretched.size(); i += 3) {
      gpu::IcRecord& r = stretched[i];
      const float angle = 0.7f * float(i);
      r.axis_u = glm::normalize(std::cos(angle) * r.axis_u + std::sin(angle) * glm::cross(r.normal, r.axis_u));
      r.radius_v = 3.0f * r.radius;
    }
    const std::vector<gpu::IcRecord>& stretched_c = stretched;
    for (const std::vector<gpu::IcRecord>* records : {&built, &stretched_c}) {
      const char* which = records == &built ? "built" : "stretched";
      b.builder.set_records(*records);
      size_t anisotropic = 0;
      for (const gpu::IcRecord& r : *records) anisotropic += r.radius_v > 1.05f * r.radius;
      ASSERT_GT(anisotropic, 0u) << "no elliptical record among " << records->size();
      for (bool with_value : {false, true}) {
        b.builder.splat(with_value, glm::vec3(0.25f));
        const std::vector<glm::vec4> gpu_result = b.builder.result().download<glm::vec4>(ctx(), size_t{size} * size);
        const std::vector<glm::vec4> cpu =
            cpu_splat(b.frame, b.builder.push(), b.view(), b.builder.records(), b.builder.bins(), with_value);
        size_t covered = 0, only_gpu = 0, only_cpu = 0;
        float worst = 0.0f;
        for (size_t i = 0; i < cpu.size(); ++i) {
          const bool g = gpu_result[i].w > 0.0f, c = cpu[i].w > 0.0f;
          covered += c;
          only_gpu += g && !c;
          only_cpu += c && !g;
          EXPECT_EQ(g, c) << which << " pixel " << i << ": weight sum " << gpu_result[i].w << " on the GPU, " << cpu[i].w
                          << " on the CPU";
          for (int k = with_value ? 0 : 3; k < 4; ++k) {
            const float want = cpu[i][k], got = gpu_result[i][k];
            worst = std::max(worst, std::fabs(got - want) / std::max(1.0f, std::fabs(want)));
            ASSERT_NEAR(got, want, 1e-5f * std::max(1.0f, std::fabs(want))) << which << " pixel " << i << " channel " << k;
          }
        }
        std::printf("hessian splat (%s, %s records, %s): %zu records (%zu anisotropic), %zu covered pixels, %zu GPU-only, "
                    "%zu CPU-only, worst relative difference %.3g\n",
                    second_order ? "second order" : "first order", which, with_value ? "value" : "coverage",
                    records->size(), anisotropic, covered, only_gpu, only_cpu, double(worst));
        EXPECT_GT(covered, size_t{size} * size / 2);
        if (with_value) continue;
        // The tiles lose no weight: every record in every tile gives the same sums (the records
        // beyond a tile's list weigh exactly 0 there; the entries stay in record order).
        TileBins all;
        all.tiles_x = b.builder.bins().tiles_x;
        all.tiles_y = b.builder.bins().tiles_y;
        const uint32_t n = static_cast<uint32_t>(records->size());
        for (uint32_t t = 0; t <= all.tiles_x * all.tiles_y; ++t) all.offsets.push_back(t * n);
        for (uint32_t t = 0; t < all.tiles_x * all.tiles_y; ++t)
          for (uint32_t r = 0; r < n; ++r) all.entries.push_back(r);
        const std::vector<glm::vec4> unbinned = cpu_splat(b.frame, b.builder.push(), b.view(), *records, all, false);
        for (size_t i = 0; i < cpu.size(); ++i)
          ASSERT_EQ(unbinned[i].w, cpu[i].w) << which << " pixel " << i << ": a record with weight there is not in its tile";
      }
    }
  }
}

TEST_F(Cache, CornellHessianRenderIsFiniteWithEllipticalRecords) {
  const Scene scene = builtin("cornell-box");
  RenderOptions o = hessian_options(scene, 64);
  o.ic.rays = 64;
  o.spp = 1;
  const RenderResult r = render(scene, o);
  ASSERT_GT(r.ic.records, 0u);
  expect_finite_records(r.ic_records);
  for (float v : r.color) ASSERT_TRUE(std::isfinite(v));
  for (float v : r.ic_irradiance) ASSERT_TRUE(std::isfinite(v) && v >= 0.0f);
  size_t anisotropic = 0, aspect_clamped = 0;
  for (const gpu::IcRecord& rec : r.ic_records) {
    ASSERT_TRUE(std::isfinite(rec.radius_v) && finite(rec.axis_u) && finite(rec.hess_r) && finite(rec.hess_g) &&
                finite(rec.hess_b) && std::isfinite(rec.lambda_u) && std::isfinite(rec.lambda_v))
        << "record at pixel " << rec.site;
    EXPECT_GE(rec.radius_v, rec.radius) << "record at pixel " << rec.site;
    EXPECT_LE(rec.radius_v, o.ic.max_aspect * rec.radius * 1.0001f) << "record at pixel " << rec.site;
    EXPECT_NEAR(glm::length(rec.axis_u), 1.0f, 1e-3f) << "record at pixel " << rec.site;
    EXPECT_NEAR(glm::dot(rec.axis_u, rec.normal), 0.0f, 1e-3f) << "record at pixel " << rec.site;
    anisotropic += rec.radius_v > 1.05f * rec.radius;
    aspect_clamped += (rec.level_flags & gpu::k_ic_record_aspect_clamped) != 0;
  }
  std::printf("cornell hessian 64x64: %u records, %zu anisotropic, %zu aspect-clamped, %u fallback pixels\n", r.ic.records,
              anisotropic, aspect_clamped, r.ic.fallback_pixels);
  EXPECT_GT(anisotropic, 0u);
}

// The record-budget mode hits its target within the tolerance, for the Hessian threshold and for
// the split sphere's a, and the Hessian search traces each site once: its gather rays are those of
// one build at the threshold it settled on, plus the sites earlier tries had and it has not.
TEST_F(Cache, RecordBudgetIsHitWithinFivePercentAndHessianSitesAreTracedOnce) {
  const Scene scene = builtin("cornell-box");
  for (const bool hessian : {true, false}) {
    RenderOptions o = hessian ? hessian_options(scene, 64) : ic_options(scene, 64);
    o.ic.rays = 64;
    o.spp = 1;
    o.ic.target_records = hessian ? 400 : 700;  // the split sphere's first level alone has 256 sites at 64 x 64
    const RenderResult r = render(scene, o);
    const double off = std::fabs(double(r.ic.records) / o.ic.target_records - 1.0);
    std::printf("%s budget %u: %u records after %u builds (knob %g), %llu gather rays\n", hessian ? "hessian" : "ward",
                o.ic.target_records, r.ic.records, r.ic.budget_tries, double(r.ic.budget_knob),
                static_cast<unsigned long long>(r.ic.gather_rays));
    EXPECT_LE(off, 0.05) << (hessian ? "hessian" : "ward");
    EXPECT_GE(r.ic.budget_tries, 1u);
    if (!hessian) continue;
    // The same records made directly at the knob found.
    RenderOptions d = o;
    d.ic.target_records = 0;
    d.ic.error = r.ic.budget_knob;
    const RenderResult once = render(scene, d);
    EXPECT_EQ(once.ic.records, r.ic.records);
    EXPECT_EQ(once.ic_irradiance, r.ic_irradiance);  // the same records, so the same image
    EXPECT_GE(r.ic.gather_rays, once.ic.gather_rays);
    EXPECT_LE(double(r.ic.gather_rays), 1.5 * double(once.ic.gather_rays));
  }
}

TEST_F(Cache, SameSeedGivesTheSameBitsAndAnotherSeedDoesNot) {
  const Scene scene = builtin("cornell-box");
  const RenderResult a = render(scene, ic_options(scene, 32, 5));
  const RenderResult b = render(scene, ic_options(scene, 32, 5));
  const RenderResult c = render(scene, ic_options(scene, 32, 6));
  EXPECT_EQ(a.color, b.color);
  EXPECT_EQ(a.ic_irradiance, b.ic_irradiance);
  EXPECT_EQ(a.ic_coverage, b.ic_coverage);
  ASSERT_EQ(a.ic_records.size(), b.ic_records.size());
  EXPECT_NE(a.ic_irradiance, c.ic_irradiance);
}

// The indirect light of the cache against the path tracer's on the Cornell box: the image means
// agree within the bias bound below, and gradients lower the error of the same records.
TEST_F(Cache, CornellIndirectIsWithinTheBiasBoundAndGradientsHelp) {
  const Scene scene = builtin("cornell-box");
  const uint32_t size = 48;
  RenderOptions pt = ic_options(scene, size);
  pt.method = RenderMethod::PathTrace;
  pt.spp = 512;
  const RenderResult ref = render(scene, pt);
  RenderOptions o = ic_options(scene, size);
  o.ic.rays = 1024;
  const RenderResult r = render(scene, o);
  // Bias bound: 4 % of the mean indirect radiance (the cache's interpolation and record noise;
  // the path tracer's mean is known to 0.3 % here).
  for (int c = 0; c < 3; ++c) {
    const double want = channel_mean(ref.indirect, c).mean, got = channel_mean(r.indirect, c).mean;
    EXPECT_NEAR(got, want, 0.04 * want) << "channel " << c;
  }
  EXPECT_LE(r.ic.fallback_pixels, r.ic.surface_pixels / 200);

  // The same records splatted with and without gradients, against a per-pixel reference of the
  // irradiance (records of 1600 rays at every pixel, 2 seeds): gradients must lower the error.
  RenderOptions big = o;
  big.ic.accuracy = 0.6f;
  Build b(ctx(), pipelines(), scene, big);
  IcStats stats;
  std::vector<PassTime> host;
  ASSERT_TRUE(b.builder.build(stats, host, {}));
  std::vector<uint32_t> all;
  for (uint32_t i = 0; i < size * size; ++i)
    if (std::bit_cast<uint32_t>(b.g.normal_material[i].w) != gpu::k_no_hit) all.push_back(i);
  IcSettings raw;
  raw.rays = 1600;
  Build rb(ctx(), pipelines(), scene, [&] { RenderOptions x = big; x.ic = raw; return x; }());
  const std::vector<gpu::IcRecord> truth = rb.builder.compute_records(all, 0);
  auto error = [&](bool gradients) {
    const std::vector<gpu::IcRecord> records = b.builder.records();
    gpu::IcPush p = b.builder.push();
    if (!gradients) p.flags &= ~gpu::k_ic_gradients;
    const std::vector<glm::vec4> e = cpu_splat(b.frame, p, b.view(), records, b.builder.bins(), true);
    double se = 0;
    for (size_t k = 0; k < all.size(); ++k) {
      const double d = double(e[all[k]].y) - double(truth[k].irradiance.y);
      se += d * d;
    }
    return std::sqrt(se / double(all.size()));
  };
  const double with = error(true), without = error(false);
  RecordProperty("rmse_with_gradients", std::to_string(with));
  RecordProperty("rmse_without_gradients", std::to_string(without));
  EXPECT_LT(with, without) << "gradients should lower the error at the same " << stats.records << " records";
}

// Glossy surfaces: radiance records serve the lobes they can (docs/radiance-cache.md; every lobe of
// the glossy box, the glTF room's, textured ones and its metal sphere among them), and the direct
// pass path-traces the rest of the others per pixel (the striped box's smooth metal stripes), so
// the image is the path tracer's up to the caches' own error.
class GlossyCache : public Cache, public ::testing::WithParamInterface<const char*> {};

TEST_P(GlossyCache, MatchesThePathTracer) {
  const Scene scene = builtin(GetParam());
  const uint32_t size = 40;
  RenderOptions pt = ic_options(scene, size);
  pt.method = RenderMethod::PathTrace;
  pt.spp = 512;
  pt.pixel_centres = true;  // what the G-buffer, and so the direct pass, sees
  const RenderResult ref = render(scene, pt);
  RenderOptions o = ic_options(scene, size);
  o.ic.rays = 1024;
  o.spp = 64;
  const RenderResult r = render(scene, o);
  for (int c = 0; c < 3; ++c) {
    const double want = channel_mean(ref.indirect, c).mean, got = channel_mean(r.indirect, c).mean;
    EXPECT_NEAR(got, want, 0.05 * want) << "channel " << c;
    const double want_all = channel_mean(ref.color, c).mean, got_all = channel_mean(r.color, c).mean;
    EXPECT_NEAR(got_all, want_all, 0.03 * want_all) << "channel " << c;
  }
  for (float v : r.color) ASSERT_TRUE(std::isfinite(v));
  EXPECT_GT(r.ic.rc_pixels, 0u) << "the radiance records should serve some glossy pixels";
  EXPECT_EQ(r.ic.rc_order > 0, r.ic.rc_pixels > 0);
  // On metal (Lambertian part 0: albedo layer 0) the irradiance records serve nothing: all of the
  // pixel's indirect light is the radiance records' (or the per-pixel rest): it must be there, and
  // match the path tracer's.
  double got_metal = 0.0, want_metal = 0.0;
  size_t metal = 0;
  for (size_t i = 0; i < size_t{size} * size; ++i) {
    const bool hit = std::isfinite(r.depth[i]);
    const bool no_lambert = r.albedo[3 * i] == 0.0f && r.albedo[3 * i + 1] == 0.0f && r.albedo[3 * i + 2] == 0.0f;
    if (!hit || !no_lambert) continue;
    ++metal;
    got_metal += r.indirect[3 * i + 1];
    want_metal += ref.indirect[3 * i + 1];
  }
  std::printf("%zu metal pixels: mean indirect (green) %.5f, path tracer %.5f\n", metal, got_metal / double(metal),
              want_metal / double(metal));
  ASSERT_GE(metal, 50u) << "the scene should show metal";
  EXPECT_GT(got_metal, 0.0);
  // At these sample counts the metal pixels' mean is noisy. With the rest path-traced it was
  // +7.8 % (glossy box) and +4.2 % (glTF room) here, -0.9 % for the box with 512 spp against 2048;
  // with radiance records -1.4 % and -3.8 %.
  EXPECT_NEAR(got_metal, want_metal, 0.15 * want_metal);
  // The glTF room's textured lobes are served through tables of their texture's roughness range
  // (and, for the plastics, of albedo and metallic corners): the checker floor everywhere; the
  // striped box's rough dielectric stripes (roughness 0.78), while its smooth metal stripes (0.235,
  // too glossy for order 10) keep the path-traced rest, pixel by pixel.
  uint32_t textured = 0;
  for (const RcMaterialStats& m : r.rc_materials) {
    if (!m.textured) continue;
    ++textured;
    const std::string name = scene.materials[m.material].name;
    EXPECT_GT(m.order, 0u) << name;
    EXPECT_GT(m.served_pixels, 0u) << name;
    if (name == "striped box") {
      EXPECT_NEAR(m.roughness_lo, 60.0f / 255.0f, 1e-4f);
      EXPECT_NEAR(m.roughness_hi, 200.0f / 255.0f, 1e-4f);
      EXPECT_GT(m.min_roughness, m.roughness_lo);
      EXPECT_LT(m.min_roughness, m.roughness_hi);
      EXPECT_GT(m.traced_pixels, 0u);
    } else {
      EXPECT_EQ(m.traced_pixels, 0u) << name;
    }
  }
  if (std::string(GetParam()).find("gltf") != std::string::npos) {
    EXPECT_EQ(textured, 2u);
  }
}

// The glossy box, and the glTF room (textures: the G-buffer carries the UV the direct pass shades
// with; normal maps; a metal sphere).
INSTANTIATE_TEST_SUITE_P(Scenes, GlossyCache,
                         ::testing::Values("cornell-glossy", ICVK_SOURCE_DIR "/assets/scenes/textured/textured.gltf"),
                         [](const ::testing::TestParamInfo<const char*>& param) {
                           return std::string(param.param).find("gltf") != std::string::npos ? std::string("textured")
                                                                                                : std::string("cornellglossy");
                         });

TEST_F(Cache, RecordsAndPixelsStayFiniteInCornersAndAtGrazingAngles) {
  Scene scene = builtin("cornell-box");
  RenderOptions o = ic_options(scene, 48);
  o.ic.min_px = 0.5f;  // let records crowd into the corners
  o.ic.accuracy = 0.15f;
  const RenderResult r = render(scene, o);
  expect_finite_records(r.ic_records);
  for (float v : r.color) ASSERT_TRUE(std::isfinite(v));
  for (float v : r.ic_irradiance) ASSERT_TRUE(std::isfinite(v) && v >= 0.0f);
  // A camera just above the floor looking along it: every surface is seen at a grazing angle.
  scene.camera.position = glm::vec3(0.0f, 0.02f, 1.4f);
  scene.camera.forward = glm::vec3(0.0f, -0.01f, -1.0f);
  scene.camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
  scene.camera_framed = false;
  const RenderResult g = render(scene, ic_options(scene, 40));
  expect_finite_records(g.ic_records);
  for (float v : g.color) ASSERT_TRUE(std::isfinite(v));
  for (float v : g.ic_coverage) ASSERT_TRUE(std::isfinite(v) && v >= 0.0f);
}

// The GPU-resident level loop against its CPU steps: replayed level by level on the CPU (the
// CPU splat of the records of the earlier levels gives the coverage, select_sites the sites), each
// level's records are the CPU's sites in the CPU's order. Coverage is a float sum that the GPU
// and the CPU may round differently, so a site may differ only where the CPU's coverage lies
// within 1e-4 of the threshold.
TEST_F(Cache, GpuSiteSelectionIsTheCpuCompactionLevelByLevel) {
  const Scene scene = builtin("cornell-box");
  for (IcMetric metric : {IcMetric::Ward, IcMetric::Hessian}) {
    SCOPED_TRACE(metric_name(metric));
    RenderOptions o = ic_options(scene, 64);
    use_metric(o.ic, metric);
    Build b(ctx(), pipelines(), scene, o);
    IcStats stats;
    std::vector<PassTime> host;
    ASSERT_TRUE(b.builder.build(stats, host, {}));
    const std::vector<gpu::IcRecord>& built = b.builder.records();
    ASSERT_GT(built.size(), 50u);
    const std::vector<uint32_t> spacings = level_spacings(o.ic, 64, 64);
    ASSERT_EQ(stats.levels.size(), spacings.size());
    const float threshold = coverage_threshold(o.ic);
    std::vector<uint8_t> taken(64 * 64, 0);
    std::vector<gpu::IcRecord> earlier;
    size_t borderline = 0;
    for (uint32_t level = 0; level < spacings.size(); ++level) {
      const std::vector<glm::vec4> coverage =
          cpu_splat(b.frame, b.builder.push(), b.view(), earlier, bin_records(b.frame, b.builder.push().accuracy, earlier), false);
      uint32_t candidates = 0;
      const std::vector<uint32_t> sites = select_sites(64, 64, spacings[level], spacings[level] / 2, threshold, coverage,
                                                       b.g.normal_material, b.g.albedo_emission, &taken, candidates);
      std::vector<uint32_t> gpu_sites;
      for (const gpu::IcRecord& r : built)
        if ((r.level_flags & gpu::k_ic_level_mask) == level) gpu_sites.push_back(r.site);
      EXPECT_EQ(stats.levels[level].candidates, candidates) << "level " << level;
      // Every site the two disagree on must sit at the threshold.
      std::vector<uint32_t> only;
      std::set_symmetric_difference(sites.begin(), sites.end(), gpu_sites.begin(), gpu_sites.end(), std::back_inserter(only));
      for (uint32_t p : only) {
        EXPECT_LT(std::fabs(coverage[p].w - threshold), 1e-4f) << "level " << level << " pixel " << p;
        ++borderline;
      }
      if (only.empty()) {
        EXPECT_EQ(gpu_sites, sites) << "level " << level << ": the same sites in the same order";
      }
      // The next level sees the GPU's records (so one borderline site does not change the rest).
      for (const gpu::IcRecord& r : built)
        if ((r.level_flags & gpu::k_ic_level_mask) == level) earlier.push_back(r);
      for (uint32_t p : gpu_sites) taken[p] = 1;
    }
    EXPECT_LE(borderline, built.size() / 100) << "of " << built.size();
  }
}

// The GPU's tile lists are the CPU's bin_records lists, entry for entry.
TEST_F(Cache, GpuBinningIsTheCpuBinning) {
  const Scene scene = builtin("cornell-box");
  for (IcMetric metric : {IcMetric::Ward, IcMetric::Hessian}) {
    SCOPED_TRACE(metric_name(metric));
    RenderOptions o = ic_options(scene, 72);  // not a multiple of the tile size
    use_metric(o.ic, metric);
    Build b(ctx(), pipelines(), scene, o);
    IcStats stats;
    std::vector<PassTime> host;
    ASSERT_TRUE(b.builder.build(stats, host, {}));
    ASSERT_GT(b.builder.records().size(), 50u);
    const TileBins gpu_bins = b.builder.bins();
    const TileBins cpu_bins = bin_records(b.frame, b.builder.push().accuracy, b.builder.records());
    EXPECT_EQ(gpu_bins.tiles_x, cpu_bins.tiles_x);
    EXPECT_EQ(gpu_bins.tiles_y, cpu_bins.tiles_y);
    EXPECT_EQ(gpu_bins.offsets, cpu_bins.offsets);
    EXPECT_EQ(gpu_bins.entries, cpu_bins.entries);
  }
}

}  // namespace
}  // namespace icvk::test
