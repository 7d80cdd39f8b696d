// The GPU renderer against analytic answers (furnace, sky-plane), the CPU reference renderer
// running the same shared code, a stored high-sample reference of the Cornell box, and itself
// (determinism).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "render/cpu_renderer.h"
#include "methods/renderer.h"
#include "scene/scene_loader.h"
#include "support/gpu_env.h"
#include "support/image_stats.h"
#include "util/asset_paths.h"

namespace icvk::test {
namespace {

class Render : public GpuTest {
 protected:
  RenderResult render(const Scene& scene, const RenderOptions& o) { return render_gpu(ctx(), pipelines(), scene, o); }
};

Scene builtin(const char* name) { return load_scene(resolve_scene_path(name)); }

RenderOptions small(const Scene& scene, uint32_t size, uint32_t spp, uint32_t seed = 1) {
  RenderOptions o = default_render_options(scene);
  o.width = o.height = size;
  o.spp = spp;
  o.seed = seed;
  return o;
}

// Every pixel of the image is an independent estimate of the same radiance: their mean is within
// 3 standard errors of it (the error estimated from the pixels' spread).
void expect_uniform_radiance(const RenderResult& r, double expected) {
  for (int c = 0; c < 3; ++c) {
    const MeanAndError m = channel_mean(r.color, c);
    EXPECT_NEAR(m.mean, expected, 3.0 * m.error + 1e-6) << "channel " << c << " error " << m.error;
    EXPECT_LT(m.error, 0.004 * expected) << "too noisy to test anything";
  }
  for (float v : r.color) ASSERT_TRUE(std::isfinite(v));
}

TEST_F(Render, FurnaceRadianceIsEmissionOverOneMinusAlbedo) {
  const Scene scene = builtin("furnace");  // a = 0.5, e = 1: L = 2 (truncated at 64 bounces: 2 - 2^-63)
  const RenderResult r = render(scene, small(scene, 48, 16));
  expect_uniform_radiance(r, 2.0);
  EXPECT_EQ(r.samples_done, 16u);
  EXPECT_GT(r.rays, 48u * 48u * 16u);
}

TEST_F(Render, SkyPlaneRadianceIsAlbedoTimesIrradianceOverPi) {
  const Scene scene = builtin("sky-plane");  // E = pi L, L_out = a E / pi = 0.5
  expect_uniform_radiance(render(scene, small(scene, 32, 16)), 0.5);
  RenderOptions direct = small(scene, 32, 16);
  direct.method = RenderMethod::Direct;
  expect_uniform_radiance(render(scene, direct), 0.5);
}

TEST_F(Render, AovsDescribeTheVisibleSurface) {
  const Scene scene = builtin("sky-plane");
  const RenderResult r = render(scene, small(scene, 16, 1));
  // The camera looks straight down from 3 units: depth 3 / cos(angle off axis), normal +y, albedo 0.5.
  const size_t centre = 8 * 16 + 8;
  EXPECT_NEAR(r.depth[centre], 3.0f, 0.05f);
  for (size_t i = 0; i < size_t{16} * 16; ++i) {
    EXPECT_GE(r.depth[i], 3.0f - 1e-4f);
    EXPECT_NEAR(r.normal[3 * i + 1], 1.0f, 1e-5f);
    EXPECT_NEAR(r.albedo[3 * i], 0.5f, 1e-6f);
  }
}

TEST_F(Render, SameSeedIsBitIdenticalAndAnotherSeedIsNot) {
  const Scene scene = builtin("cornell-box");
  const RenderResult a = render(scene, small(scene, 24, 3, 7));
  const RenderResult b = render(scene, small(scene, 24, 3, 7));
  const RenderResult c = render(scene, small(scene, 24, 3, 8));
  EXPECT_EQ(a.color, b.color);
  EXPECT_EQ(a.direct, b.direct);
  EXPECT_EQ(a.rays, b.rays);
  EXPECT_NE(a.color, c.color);
  // One sample per submission: the host folds three float sums into doubles. Bit-identical again,
  // and equal to the single-submission image up to the rounding of the sums.
  RenderOptions split = small(scene, 24, 3, 7);
  split.samples_per_submission = 1;
  const RenderResult d = render(scene, split), e = render(scene, split);
  EXPECT_EQ(d.color, e.color);
  EXPECT_EQ(d.rays, a.rays);
  for (size_t i = 0; i < a.color.size(); ++i) ASSERT_NEAR(d.color[i], a.color[i], 1e-5f * std::max(1.0f, a.color[i])) << i;
}

// The CPU reference renderer runs the same shared functions with the same random numbers: pixel
// for pixel the results agree to float rounding, except where rounding flips a branch (a ray that
// grazes an edge, a roulette draw at its threshold).
TEST_F(Render, GpuMatchesCpuReferenceRenderer) {
  // The diffuse box, the glossy one with every lobe of shared/bsdf.h, and the glTF room with
  // textures and normal maps.
  for (const char* name : {"cornell-box", "cornell-glossy", ICVK_SOURCE_DIR "/assets/scenes/textured/textured.gltf"}) {
  SCOPED_TRACE(name);
  const Scene scene = builtin(name);
  for (RenderMethod method : {RenderMethod::PathTrace, RenderMethod::Direct}) {
    RenderOptions o = small(scene, 24, 2, 3);
    o.method = method;
    const RenderResult gpu = render(scene, o);
    const RenderResult cpu = render_cpu(scene, o);
    ASSERT_EQ(gpu.color.size(), cpu.color.size());
    const auto differing = [](const std::vector<float>& a, const std::vector<float>& b) {
      size_t count = 0;
      for (size_t i = 0; i < a.size(); ++i) {
        if (std::fabs(a[i] - b[i]) > 1e-3f * std::max(1.0f, std::fabs(b[i]))) ++count;
      }
      return count;
    };
    const size_t allowed = gpu.color.size() / 50;
    EXPECT_LE(differing(gpu.color, cpu.color), allowed) << "colour differs between GPU and CPU";
    EXPECT_LE(differing(gpu.direct, cpu.direct), allowed) << "direct layer differs between GPU and CPU";
    EXPECT_LE(differing(gpu.indirect, cpu.indirect), allowed) << "indirect layer differs between GPU and CPU";
    if (method == RenderMethod::Direct) {
      EXPECT_EQ(gpu.color, gpu.direct) << "the direct method is all direct light";
    }
    // The albedo layer is the Lambertian part the cache serves; on glossy surfaces it depends on
    // the view angle through Fresnel, which float rounds differently on the two.
    EXPECT_LE(differing(gpu.albedo, cpu.albedo), 0u) << "albedo layer differs between GPU and CPU";
    for (int c = 0; c < 3; ++c) {
      const MeanAndError g = channel_mean(gpu.color, c), k = channel_mean(cpu.color, c);
      EXPECT_NEAR(g.mean, k.mean, 0.01 * k.mean) << "channel " << c;
    }
  }
  }
}

// Patch means of the Cornell boxes against tests/data/<scene>-reference.json (how it was made
// is written in the file). Two independent renders give each pixel's noise: the variance of
// (a - b) / 2 is that of the average of a and b.
class StoredReference : public Render, public ::testing::WithParamInterface<const char*> {};

TEST_P(StoredReference, PatchMeansMatch) {
  const std::string name = GetParam();
  std::ifstream in(ICVK_SOURCE_DIR "/tests/data/" + name + "-reference.json");
  ASSERT_TRUE(in) << "missing tests/data/" << name << "-reference.json";
  const nlohmann::json ref = nlohmann::json::parse(in);
  const Scene scene = name == "textured" ? load_scene(ICVK_SOURCE_DIR "/assets/scenes/textured/textured.gltf")
                                         : builtin(name.c_str());
  const uint32_t size = ref.at("resolution"), patch = ref.at("patch");
  // Glossy paths (light reflected off metal onto the walls) are heavy-tailed: the glossy box takes
  // more samples.
  const uint32_t spp = name == "cornell-box" ? 16 : 64;
  const RenderResult a = render(scene, small(scene, size, spp, 101));
  const RenderResult b = render(scene, small(scene, size, spp, 202));
  const std::vector<PatchStats> patches = patch_means_from_pair(a.color, b.color, size, patch);
  const auto& expected = ref.at("patches");
  const double ref_spp = ref.at("spp");
  ASSERT_EQ(expected.size(), patches.size());
  size_t outside = 0;
  double worst = 0.0;
  for (size_t p = 0; p < patches.size(); ++p) {
    for (int c = 0; c < 3; ++c) {
      const double want = expected[p].at("mean")[c], want_error = expected[p].at("error")[c];
      // The estimator's noise is the same in both; the reference's many samples estimate it
      // better (a heavy tail that two short renders rarely sample still shows in 8192 spp), so
      // the test's own error is at least the reference's scaled to the test's sample count.
      const double own = std::max(patches[p].error[c], want_error * std::sqrt(ref_spp / (2.0 * spp)));
      const double error = std::sqrt(own * own + want_error * want_error);
      const double z = std::fabs(patches[p].mean[c] - want) / std::max(error, 1e-9);
      worst = std::max(worst, z);
      if (z > 3.0) ++outside;
      EXPECT_LT(z, 5.0) << "patch " << p << " channel " << c << ": " << patches[p].mean[c] << " vs " << want;
    }
  }
  // Of 3 * patches values, about 0.3% lie past 3 standard errors by chance.
  EXPECT_LE(outside, 2 + patches.size() * 3 / 100) << "worst z " << worst;
}

// The diffuse box, the glossy one (every lobe: its reference locks the BSDF layer's estimates) and
// the glTF room (textures, normal maps).
INSTANTIATE_TEST_SUITE_P(Scenes, StoredReference, ::testing::Values("cornell-box", "cornell-glossy", "textured"),
                         [](const ::testing::TestParamInfo<const char*>& param) {
                           std::string s = param.param;
                           std::erase(s, '-');
                           return s;
                         });

}  // namespace
}  // namespace icvk::test
