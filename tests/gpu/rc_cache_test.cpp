// Radiance records in the cache build (docs/radiance-cache.md): the record kernel's coefficients
// against the CPU twin on the same shared code, and irradiance as the first coefficient.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <numbers>
#include <vector>

#include "ic/cache_builder.h"
#include "ic/cpu_cache.h"
#include "ic/radiance_tables.h"
#include "methods/renderer.h"
#include "render/frame_setup.h"
#include "scene/scene_loader.h"
#include "shared/bvh_layout.h"
#include "shared/layout.h"
#include "shared/pixel_tiles.h"
#include "support/gpu_env.h"
#include "util/asset_paths.h"

namespace icvk::test {
namespace {

class RadianceCache : public GpuTest {};

// The glossy box's cache build with radiance records, outside the renderer.
struct RadianceBuild {
  SceneTables tables;
  gpu::FrameUniforms frame;
  RenderBuffers buffers;
  RenderAccumulators g;
  vk::TimingTable timings;
  RadiancePlan plan;
  RadianceTables rc;
  CacheBuilder builder;
  RadianceBuild(vk::Context& ctx, vk::PipelineLibrary& pipelines, const Scene& scene, const RenderOptions& o)
      : tables(build_scene_tables(scene)),
        frame(frame_uniforms(scene, tables, o)),
        buffers(ctx, tables, frame, size_t{o.width} * o.height),
        plan((run_primary(ctx, pipelines, o), plan_radiance_records(tables, o.ic))),
        rc(ctx, tables, plan),
        builder(ctx, pipelines, tables, frame, buffers, o.ic, ic_push(o.ic, 2.0f * tables.scene_radius, o.max_depth),
                timings, radiance_records(), &rc) {}
  int run_primary(vk::Context& ctx, vk::PipelineLibrary& pipelines, const RenderOptions& o) {
    run_primary_pass(ctx, pipelines, tables, buffers.bindings(), gpu::tiled_invocations(o.width, o.height), timings);
    download_gbuffer(ctx, buffers, size_t{o.width} * o.height, g);
    return 0;
  }
  GBufferView view() const { return {&g.position_depth, &g.normal_material, &g.geometry_cone}; }
};

RenderOptions rc_options(const Scene& scene, uint32_t size, uint32_t order) {
  RenderOptions o = default_render_options(scene);
  o.method = RenderMethod::IrradianceCache;
  o.width = o.height = size;
  o.seed = 3;
  o.ic.rays = 1024;
  o.ic.rc_order = order;
  return o;
}

// Order 9 at the default 1024 rays: 81 coefficients on 64 lanes, two rounds for some lanes, the
// configuration in which lavapipe's miscompiled loops showed (shared/hsh.h).
TEST_F(RadianceCache, GpuCoefficientsMatchTheCpuTwinAndIrradianceIsTheFirst) {
  const Scene scene = load_scene(resolve_scene_path("cornell-glossy"));
  const uint32_t order = 9, size = 32;
  const RenderOptions o = rc_options(scene, size, order);
  RadianceBuild b(ctx(), pipelines(), scene, o);
  ASSERT_EQ(b.builder.rc_order(), order);
  std::vector<uint32_t> sites;
  for (uint32_t i = 0; i < size * size; i += 41)
    if (std::bit_cast<uint32_t>(b.g.normal_material[i].w) != gpu::k_no_hit) sites.push_back(i);
  const std::vector<gpu::IcRecord> gpu_records = b.builder.compute_records(sites, 2);
  const std::vector<float> gpu_k = b.builder.coefficients(0, static_cast<uint32_t>(sites.size()));
  std::vector<float> cpu_k;
  const std::vector<gpu::IcRecord> cpu = cpu_records(b.tables, b.frame, b.builder.push(), b.view(), sites, 2, nullptr, order, &cpu_k);
  ASSERT_EQ(gpu_k.size(), cpu_k.size());
  ASSERT_EQ(gpu_k.size(), sites.size() * order * order * gpu::k_rc_coefficient_floats);
  const size_t per_record = size_t{order} * order * gpu::k_rc_coefficient_floats;
  size_t mismatched = 0;
  for (size_t r = 0; r < sites.size(); ++r) {
    // The record's scale: its largest coefficient magnitude (gradients at 1/10 of the scene scale).
    float scale = 1e-6f;
    for (size_t f = 0; f < per_record; ++f) scale = std::max(scale, std::fabs(cpu_k[r * per_record + f]));
    bool same = true;
    for (size_t f = 0; f < per_record; ++f) {
      const float g = gpu_k[r * per_record + f], c = cpu_k[r * per_record + f];
      ASSERT_TRUE(std::isfinite(g)) << "record " << r << " float " << f;
      if (std::fabs(g - c) > 2e-3f * scale) same = false;
    }
    // A gather path that grazes an edge may go another way on the GPU (fused multiply-adds).
    if (!same) ++mismatched;
    // E = sqrt(2 pi) mu_0^0 on the same strata, per channel.
    for (int ch = 0; ch < 3; ++ch) {
      const float e = gpu_records[r].irradiance[ch], mu00 = gpu_k[r * per_record + ch];
      EXPECT_NEAR(std::sqrt(2.0f * std::numbers::pi_v<float>) * mu00, e, 1e-4f * e + 1e-7f) << "record " << r << " channel " << ch;
    }
  }
  EXPECT_LE(mismatched, sites.size() / 20) << "of " << sites.size();
  EXPECT_GT(sites.size(), 15u);
  for (size_t r = 0; r < sites.size(); ++r) EXPECT_EQ(gpu_records[r].site, cpu[r].site);
}

// A diffuse scene plans no radiance records and its render dispatches none of their kernels, nor
// any kernel specialized with their order: its pipelines are the irradiance cache's as before.
TEST_F(RadianceCache, DiffuseSceneMakesNoRadianceRecordsOrPipelines) {
  const Scene scene = load_scene(resolve_scene_path("cornell-box"));
  const SceneTables tables = build_scene_tables(scene);
  EXPECT_EQ(plan_radiance_records(tables, IcSettings{}).order, 0u);
  EXPECT_EQ(record_kind_for(tables.features, 0u), &irradiance_records());
  RenderOptions o = rc_options(scene, 24, 0);
  o.ic.rays = 64;
  const RenderResult r = render_gpu(ctx(), pipelines(), scene, o);
  EXPECT_EQ(r.ic.rc_order, 0u);
  EXPECT_EQ(r.ic.rc_pixels + r.ic.rc_traced_pixels, 0u);
  for (const PassTime& p : r.passes)
    if (p.name == "rc splat") {
      EXPECT_EQ(p.dispatches, 0u);
    }
  for (const CompiledPipeline& c : r.compiled) {
    EXPECT_EQ(c.kernel.find("passes/rc_"), std::string::npos) << c.kernel;
    EXPECT_EQ(("," + c.constants).find("," + std::to_string(ICVK_SPEC_RC_ORDER) + "="), std::string::npos)
        << c.kernel << " " << c.constants;
  }
}

// --rc-min-view-cos: glossy pixels seen more grazing than it are not served by the records (the
// splat marks them) and get the path-traced rest instead; every glossy pixel is either served or
// traced, and with the default 0 none is grazing.
TEST_F(RadianceCache, GrazingViewsGetThePathTracedRest) {
  const Scene scene = load_scene(resolve_scene_path("cornell-glossy"));
  RenderOptions o = rc_options(scene, 32, 2);
  o.ic.rays = 64;
  o.spp = 2;
  const RenderResult all = render_gpu(ctx(), pipelines(), scene, o);
  o.ic.rc_min_view_cos = 0.5f;
  const RenderResult grazing = render_gpu(ctx(), pipelines(), scene, o);
  EXPECT_EQ(all.ic.rc_grazing_pixels, 0u);
  EXPECT_EQ(all.ic.rc_traced_pixels, 0u) << "every glossy lobe of the glossy box is served at order 2";
  EXPECT_GT(grazing.ic.rc_grazing_pixels, 0u);
  EXPECT_EQ(grazing.ic.rc_traced_pixels, grazing.ic.rc_grazing_pixels);
  EXPECT_EQ(grazing.ic.rc_pixels + grazing.ic.rc_traced_pixels, all.ic.rc_pixels);
  // Per glossy material (the stats' table): all four of the glossy box's served at order 2, their
  // pixels adding up to the totals on each side.
  ASSERT_EQ(grazing.rc_materials.size(), 4u);
  uint32_t served = 0, traced = 0;
  for (const RcMaterialStats& m : grazing.rc_materials) {
    EXPECT_EQ(m.order, 2u) << m.material;
    EXPECT_TRUE(m.why_not.empty()) << m.why_not;
    served += m.served_pixels;
    traced += m.traced_pixels;
  }
  EXPECT_EQ(served, grazing.ic.rc_pixels);
  EXPECT_EQ(traced, grazing.ic.rc_traced_pixels);
  for (float v : grazing.color) ASSERT_TRUE(std::isfinite(v) && v >= 0.0f);
  // The grazing pixels' light differs (path-traced rest); the image as a whole stays close.
  double a = 0.0, b = 0.0;
  for (size_t i = 0; i < all.color.size(); ++i) a += all.color[i], b += grazing.color[i];
  EXPECT_NE(a, b);
  EXPECT_NEAR(b / a, 1.0, 0.05);
}

}  // namespace
}  // namespace icvk::test
