// Participating media on the GPU (passes/pathtrace_media.comp): the kernel against the CPU twin
// running the same shared code, a conservative-medium furnace, the hard cases (very thin and very
// dense media, a medium around a lamp, the camera inside, an optically thick slab), that only
// a scene with media creates a media pipeline, and --method ic's volumetric radiance records.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "methods/renderer.h"
#include "render/cpu_renderer.h"
#include "scene/scene_loader.h"
#include "support/gpu_env.h"
#include "support/image_stats.h"
#include "util/asset_paths.h"

namespace icvk::test {
namespace {

namespace fs = std::filesystem;

class MediaGpu : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("icvk_media_gpu_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    fs::remove_all(dir_);
    GpuTest::TearDown();
  }
  RenderResult render(const Scene& scene, const RenderOptions& o) { return render_gpu(ctx(), pipelines(), scene, o); }
  Scene scene(const std::string& json) const {
    const fs::path p = dir_ / "scene.json";
    std::ofstream(p, std::ios::binary) << json;
    return load_scene(p);
  }
  static RenderOptions small(const Scene& s, uint32_t size, uint32_t spp, uint32_t max_depth = 64) {
    RenderOptions o = default_render_options(s);
    o.width = o.height = size;
    o.spp = spp;
    o.max_depth = max_depth;
    o.seed = 5;
    return o;
  }
  // Black walls that emit 1 around the camera, filled with `medium` (a JSON object).
  Scene enclosure(const std::string& medium) const {
    return scene(R"({
      "camera": {"position": [0, 0, 0.5], "direction": [0, 0, -1], "fov": 90},
      "materials": {"glow": {"albedo": 0, "emission": 1}},
      "meshes": [{"type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "inward": true, "material": "glow"}],
      "media": [)" + medium + "]}");
  }

  fs::path dir_;
};

bool has_kernel(const RenderResult& r, const std::string& kernel) {
  return std::any_of(r.compiled.begin(), r.compiled.end(), [&](const CompiledPipeline& c) { return c.kernel == kernel; });
}

void expect_finite_in(const std::vector<float>& rgb, float lo, float hi) {
  for (float v : rgb) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, lo);
    ASSERT_LE(v, hi);
  }
}

TEST_F(MediaGpu, MatchesTheCpuTwinOnTheFogRoom) {
  const Scene s = load_scene(resolve_scene_path("fog-room"));
  const RenderOptions o = small(s, 24, 2, 16);
  const RenderResult gpu = render(s, o);
  const RenderResult cpu = render_cpu(s, o);
  ASSERT_EQ(gpu.volume.size(), gpu.color.size());
  ASSERT_EQ(cpu.volume.size(), cpu.color.size());
  const auto differing = [](const std::vector<float>& a, const std::vector<float>& b) {
    size_t count = 0;
    for (size_t i = 0; i < a.size(); ++i) count += std::fabs(a[i] - b[i]) > 1e-3f * std::max(1.0f, std::fabs(b[i]));
    return count;
  };
  // The same sample sequence: all but a few paths that float rounding sends another way agree.
  const size_t allowed = gpu.color.size() / 50;
  EXPECT_LE(differing(gpu.color, cpu.color), allowed);
  EXPECT_LE(differing(gpu.direct, cpu.direct), allowed);
  EXPECT_LE(differing(gpu.volume, cpu.volume), allowed);
  EXPECT_GT(channel_mean(gpu.volume, 1).mean, 0.0);
  EXPECT_TRUE(has_kernel(gpu, "passes/pathtrace_media"));
  EXPECT_FALSE(has_kernel(gpu, "passes/pathtrace"));
}

// The generated cloud (a density grid): delta and ratio tracking give the GPU and the CPU the same
// samples, and only this scene's media pipeline compiles the grid code (spec constant 18).
TEST_F(MediaGpu, MatchesTheCpuTwinOnTheCloud) {
  const Scene s = load_scene(resolve_scene_path("cloud"));
  ASSERT_EQ(scene_features(s).media_grid_count, 1u);
  const RenderOptions o = small(s, 20, 2, 16);
  const RenderResult gpu = render(s, o);
  const RenderResult cpu = render_cpu(s, o);
  size_t differing = 0;
  for (size_t i = 0; i < gpu.color.size(); ++i)
    differing += std::fabs(gpu.color[i] - cpu.color[i]) > 1e-3f * std::max(1.0f, std::fabs(cpu.color[i]));
  EXPECT_LE(differing, gpu.color.size() / 50);
  expect_finite_in(gpu.color, 0.0f, 1e4f);
  EXPECT_GT(channel_mean(gpu.volume, 0).mean, 0.0);
  ASSERT_FALSE(gpu.compiled.empty());
  bool grid_kernel = false;
  for (const CompiledPipeline& c : gpu.compiled)
    grid_kernel = grid_kernel || (c.kernel == "passes/pathtrace_media" && c.constants.find("18=1") != std::string::npos);
  EXPECT_TRUE(grid_kernel);
  // The fog room's media are homogeneous: its media kernel is built without the grid code.
  const Scene fog = load_scene(resolve_scene_path("fog-room"));
  for (const CompiledPipeline& c : render(fog, small(fog, 8, 1, 4)).compiled)
    EXPECT_EQ(c.constants.find("18="), std::string::npos) << c.kernel << " " << c.constants;
}

// Albedo 1 inside walls that emit 1: the radiance is 1 everywhere (core/media_test.cpp derives it).
TEST_F(MediaGpu, AConservativeMediumIsAFurnace) {
  const Scene s = enclosure(R"({"sigma_s": [0.5, 1.0, 2.0], "g": 0.6})");
  const RenderResult r = render(s, small(s, 32, 256));
  for (int c = 0; c < 3; ++c) {
    const MeanAndError m = channel_mean(r.color, c);
    EXPECT_NEAR(m.mean, 1.0, 4.0 * m.error + 1e-4) << "channel " << c;
    EXPECT_LT(m.error, 0.004) << "too noisy to test anything";
  }
  expect_finite_in(r.color, 0.0f, 1e4f);
}

// The hard cases: each image finite, and within what the transport equation allows. Walls that
// emit 1 and reflect nothing, with albedo <= 1, bound the radiance by 1 (the mean; a pixel's
// estimate may exceed it).
TEST_F(MediaGpu, HardCasesStayFiniteAndWithinBounds) {
  {
    SCOPED_TRACE("very thin: radiance 1, the walls seen through it");
    const Scene s = enclosure(R"({"sigma_s": 1e-4})");
    const RenderResult r = render(s, small(s, 16, 16));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(channel_mean(r.color, c).mean, 1.0, 1e-3);
    expect_finite_in(r.color, 0.0f, 1.01f);
  }
  {
    SCOPED_TRACE("very dense (optical depth 110 across), albedo 0.91: finite and at most 1");
    const Scene s = enclosure(R"({"sigma_s": 50, "sigma_a": 5})");
    const RenderResult r = render(s, small(s, 16, 16));
    expect_finite_in(r.color, 0.0f, 1e4f);
    for (int c = 0; c < 3; ++c) {
      const MeanAndError m = channel_mean(r.color, c);
      EXPECT_LE(m.mean, 1.0 + 4.0 * m.error);
      EXPECT_GT(m.mean, 0.0);
    }
  }
  {
    SCOPED_TRACE("a lamp inside the medium, the camera inside too");
    const Scene s = scene(R"({
      "camera": {"position": [0, 0, 1.5], "direction": [0, 0, -1], "fov": 60},
      "materials": {"lamp": {"albedo": 0, "emission": 4}, "grey": {"albedo": 0.5}},
      "meshes": [
        {"type": "quad", "corners": [[-0.1, 0.5, -0.1], [0.1, 0.5, -0.1], [0.1, 0.5, 0.1], [-0.1, 0.5, 0.1]], "material": "lamp"},
        {"type": "quad", "corners": [[-2, -1, -2], [-2, -1, 2], [2, -1, 2], [2, -1, -2]], "material": "grey"}],
      "media": [{"sigma_s": 0.8, "sigma_a": 0.1, "g": -0.3, "box": {"min": [-2, -1, -2], "max": [2, 2, 2]}}]
    })");
    const RenderResult r = render(s, small(s, 16, 32));
    expect_finite_in(r.color, 0.0f, 1e4f);
    EXPECT_GT(channel_mean(r.volume, 0).mean, 0.0);
    // Against the CPU twin: the same samples.
    const RenderResult cpu = render_cpu(s, small(s, 16, 32));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(channel_mean(r.color, c).mean, channel_mean(cpu.color, c).mean,
                                            1e-3 * channel_mean(cpu.color, c).mean);
  }
  {
    SCOPED_TRACE("a medium that only absorbs red (zero extinction in green and blue): no NaN from the hero channel");
    const Scene s = enclosure(R"({"sigma_a": [0.5, 0, 0]})");
    const RenderResult r = render(s, small(s, 16, 16));
    // A sample's hero-channel MIS weight is at most 3 (docs/media.md); green's mean is 1 (the
    // walls unattenuated), red's below it.
    expect_finite_in(r.color, 0.0f, 3.0f);
    const MeanAndError green = channel_mean(r.color, 1);
    EXPECT_NEAR(green.mean, 1.0, 4.0 * green.error + 1e-4);
    EXPECT_LT(channel_mean(r.color, 0).mean, 0.8);
  }
  {
    SCOPED_TRACE("an optically thick absorbing slab (depth 30) before a lamp: black, not NaN");
    const Scene s = scene(R"({
      "camera": {"position": [0, 0, 3], "direction": [0, 0, -1], "fov": 40},
      "materials": {"lamp": {"albedo": 0, "emission": 1}},
      "meshes": [{"type": "quad", "corners": [[-5, -5, 0], [5, -5, 0], [5, 5, 0], [-5, 5, 0]], "material": "lamp"}],
      "media": [{"sigma_s": 10, "sigma_a": 20, "box": {"min": [-9, -9, 1], "max": [9, 9, 2]}}]
    })");
    const RenderResult r = render(s, small(s, 16, 16));
    expect_finite_in(r.color, 0.0f, 1e4f);
    // Transmitted exp(-30) ~ 1e-13; scattered light leaves by the slab's sides or comes back.
    for (int c = 0; c < 3; ++c) EXPECT_LT(channel_mean(r.color, c).mean, 0.02);
  }
}

TEST_F(MediaGpu, ASceneWithoutMediaCreatesNoMediaPipeline) {
  const Scene box = load_scene(resolve_scene_path("cornell-box"));
  const RenderResult r = render(box, small(box, 16, 1, 8));
  EXPECT_TRUE(has_kernel(r, "passes/pathtrace"));
  EXPECT_FALSE(has_kernel(r, "passes/pathtrace_media"));
  EXPECT_TRUE(r.volume.empty());
}

TEST_F(MediaGpu, MethodsThatDoNotRenderMediaSaySo) {
  const Scene s = load_scene(resolve_scene_path("fog-room"));
  RenderOptions o = small(s, 8, 1, 8);
  o.method = RenderMethod::Direct;
  try {
    render(s, o);
    ADD_FAILURE() << "rendered a scene with media";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fog-room.json: the scene has participating media"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("--method pt, --method ic do"), std::string::npos) << e.what();
  }
  EXPECT_THROW(render_cpu(s, o), std::invalid_argument);
}

// --method ic (host/ic/volume_cache.h): the light a fog box scatters from volumetric radiance
// records, the rest path-traced, against the path tracer at 512 spp (its own error at 16 x 16:
// about 9 % per pixel, 2.5 % per 4 x 4 block, under 1 % in the means). A lamp above the box and a
// floor through it: single scattering, multiple scattering, and the floor's light scattered.
// Measured: the volume means 1.0-1.3 % low, the image means within 0.8 %, the blocks 2.8 % (rel.
// RMSE). Then: only the kernels the
// scene calls for, and the same image twice.
TEST_F(MediaGpu, TheVolumeCacheMatchesThePathTracer) {
  const Scene s = scene(R"({
    "camera": {"position": [0, 0, 4], "direction": [0, 0, -1], "fov": 40},
    "materials": {"lamp": {"albedo": 0, "emission": 8}, "floor": {"albedo": 0.6}},
    "meshes": [{"type": "quad", "corners": [[-0.3, 1.2, -0.3], [0.3, 1.2, -0.3], [0.3, 1.2, 0.3], [-0.3, 1.2, 0.3]], "material": "lamp"},
               {"type": "quad", "corners": [[-2, -1, 2], [2, -1, 2], [2, -1, -2], [-2, -1, -2]], "material": "floor"}],
    "media": [{"sigma_s": [0.6, 0.5, 0.4], "sigma_a": 0.2, "g": 0.3, "box": {"min": [-1, -1, -1], "max": [1, 1, 1]}}]
  })");
  const uint32_t size = 16, block = 4;
  RenderOptions ic = small(s, size, 16, 16);
  ic.method = RenderMethod::IrradianceCache;
  ic.ic.rays = 128;
  const RenderResult ref = render(s, small(s, size, 512, 16));
  const RenderResult r = render(s, ic);
  ASSERT_EQ(r.volume.size(), ref.volume.size());
  expect_finite_in(r.color, 0.0f, 1e4f);
  EXPECT_GT(r.ic.volume_records, 50u);
  EXPECT_GT(r.ic.volume_record_bytes, 0u);
  EXPECT_LT(r.ic.volume_missed, 0.01f);
  for (int c = 0; c < 3; ++c) {
    const double a = channel_mean(r.volume, c).mean, b = channel_mean(ref.volume, c).mean;
    EXPECT_NEAR(a, b, 0.03 * b) << "volume, channel " << c;
    const double ca = channel_mean(r.color, c).mean, cb = channel_mean(ref.color, c).mean;
    EXPECT_NEAR(ca, cb, 0.03 * cb) << "image, channel " << c;
  }
  double se = 0.0, sr = 0.0;
  for (uint32_t by = 0; by < size / block; ++by)
    for (uint32_t bx = 0; bx < size / block; ++bx) {
      double a = 0.0, b = 0.0;
      for (uint32_t y = block * by; y < block * (by + 1); ++y)
        for (uint32_t x = block * bx; x < block * (bx + 1); ++x)
          for (int c = 0; c < 3; ++c) {
            a += r.volume[3 * (y * size + x) + size_t(c)];
            b += ref.volume[3 * (y * size + x) + size_t(c)];
          }
      se += (a - b) * (a - b);
      sr += b * b;
    }
  EXPECT_LT(std::sqrt(se / sr), 0.08);

  // Only the kernels the scene calls for: the media path tracer and the cache's two, none with the
  // grid code, no surface-cache pass. (In one test with the above: the pipelines compile once.)
  for (const char* pass : {"pathtrace", "vc gather", "vc march"}) EXPECT_NE(find_pass(r.passes, pass), nullptr) << pass;
  for (const char* pass : {"direct", "ic records", "ic splat"}) EXPECT_EQ(find_pass(r.passes, pass), nullptr) << pass;
  size_t vc_pipelines = 0;
  for (const vk::ComputePipeline* p : pipelines().all()) {
    if (p->name().rfind("passes/vc_", 0) != 0) continue;
    ++vc_pipelines;
    EXPECT_EQ(p->constants().find("18=1"), std::string::npos) << p->name() << " " << p->constants();
  }
  EXPECT_GE(vc_pipelines, 2u);
  // Deterministic for a seed.
  ic.width = ic.height = 8;
  ic.spp = 2;
  ic.ic.rays = 32;
  const RenderResult once = render(s, ic), again = render(s, ic);
  EXPECT_EQ(again.volume, once.volume);
  EXPECT_EQ(again.color, once.color);
  EXPECT_EQ(again.ic.volume_records, once.ic.volume_records);
}

}  // namespace
}  // namespace icvk::test
