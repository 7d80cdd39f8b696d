// Participating media (shaders/shared/media.h, media_shading.h), run on the CPU through the same
// shared code the media kernel compiles: Beer-Lambert transmittance, the free-flight sampler
// (chi-square against its own distribution, and unbiased in colour), the Henyey-Greenstein phase
// function, and whole renders against closed forms: a conservative-medium furnace, a chromatic
// absorbing slab, and single scattering from an area light against numerical quadrature.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

#include "render/cpu_renderer.h"
#include "render/cpu_shading.h"
#include "scene/scene_loader.h"
#include "support/chi2.h"
#include "util/gauss_legendre.h"

namespace icvk {
namespace {

namespace fs = std::filesystem;

// Binds media for the shared code's scene_medium() on this thread while alive.
class MediaBinding {
 public:
  explicit MediaBinding(std::vector<gpu::GpuMedium> media) : media_(std::move(media)), saved_(t_cpu_shading) {
    t_cpu_shading.media = media_.data();
    t_cpu_shading.media_count = static_cast<uint32_t>(media_.size());
  }
  ~MediaBinding() { t_cpu_shading = saved_; }
  MediaBinding(const MediaBinding&) = delete;
  MediaBinding& operator=(const MediaBinding&) = delete;

 private:
  std::vector<gpu::GpuMedium> media_;
  CpuShadingTexels saved_;
};

gpu::GpuMedium box_medium(glm::vec3 lo, glm::vec3 hi, glm::vec3 sigma_s, glm::vec3 sigma_a, float g = 0.0f) {
  gpu::GpuMedium m{};
  m.sigma_s = sigma_s;
  m.sigma_a = sigma_a;
  m.g = g;
  m.bounds = gpu::k_medium_box;
  m.box_min = lo;
  m.box_max = hi;
  return m;
}

gpu::GpuMedium everywhere(glm::vec3 sigma_s, glm::vec3 sigma_a, float g = 0.0f) {
  gpu::GpuMedium m = box_medium(glm::vec3(0.0f), glm::vec3(0.0f), sigma_s, sigma_a, g);
  m.bounds = gpu::k_medium_everywhere;
  return m;
}

glm::dvec3 dexp(glm::dvec3 v) { return {std::exp(v.x), std::exp(v.y), std::exp(v.z)}; }

// --- transmittance ---------------------------------------------------------------------------

TEST(MediaTransmittance, IsBeerLambertOverThePartsOfTheRayInsideEachMedium) {
  // Two slabs along z, a ray from z = 5 down the z axis: 1 unit through the first, 0.5 through
  // the second (the segment stops at t = 4.75, z = 0.25).
  const glm::vec3 sa(0.2f, 0.5f, 1.0f), ss(0.3f, 0.0f, 0.1f), sb(2.0f, 1.0f, 0.5f);
  MediaBinding bind({box_medium({-9, -9, 2}, {9, 9, 3}, ss, sa), box_medium({-9, -9, -1}, {9, 9, 0.75f}, sb, glm::vec3(0))});
  const glm::vec3 o(0.0f, 0.0f, 5.0f), d(0.0f, 0.0f, -1.0f);
  const glm::dvec3 tau = glm::dvec3(sa + ss) * 1.0 + glm::dvec3(sb) * 0.5;
  const glm::vec3 t = gpu::media_transmittance(o, d, 4.75f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(t[c], std::exp(-tau[c]), 1e-6) << c;
  // A segment that ends inside the first slab, and one that starts inside it (the camera inside).
  EXPECT_NEAR(gpu::media_transmittance(o, d, 2.5f).x, std::exp(-0.5 * (sa.x + ss.x)), 1e-6);
  EXPECT_NEAR(gpu::media_transmittance({0, 0, 2.5f}, {0, 0, 1}, 10.0f).y, std::exp(-0.5 * (sa.y + ss.y)), 1e-6);
  // Oblique: the path length in a slab is thickness / |cos|.
  const glm::vec3 oblique = glm::normalize(glm::vec3(0.6f, 0.0f, -0.8f));
  EXPECT_NEAR(gpu::media_transmittance(o, oblique, 3.0f / 0.8f).z, std::exp(-(sa.z + ss.z) / 0.8), 1e-5);
  // A ray that misses both, and one that stops before the first.
  EXPECT_EQ(gpu::media_transmittance(o, {1, 0, 0}, 100.0f), glm::vec3(1.0f));
  EXPECT_EQ(gpu::media_transmittance(o, d, 2.0f), glm::vec3(1.0f));
}

TEST(MediaTransmittance, AMediumEverywhereAttenuatesEverySegmentAndEscapesToZero) {
  MediaBinding bind({everywhere(glm::vec3(0.25f), glm::vec3(0.5f, 0.0f, 1.0f))});
  const glm::vec3 t = gpu::media_transmittance({3, -2, 1}, glm::normalize(glm::vec3(1, 2, 3)), 2.0f);
  EXPECT_NEAR(t.x, std::exp(-1.5), 1e-6);
  EXPECT_NEAR(t.y, std::exp(-0.5), 1e-6);
  EXPECT_NEAR(t.z, std::exp(-2.5), 1e-6);
  EXPECT_EQ(gpu::media_transmittance({0, 0, 0}, {0, 1, 0}, gpu::k_ray_far), glm::vec3(0.0f));
}

// --- free-flight sampling ---------------------------------------------------------------------

// Two grey slabs of different density along the ray, with a gap: the distances drawn against the
// exact probabilities of 40 distance bins plus the probability of passing the whole segment.
TEST(MediaSampling, GreyDistancesFollowTheTransmittance) {
  const float s1 = 0.8f, s2 = 2.5f;
  MediaBinding bind({box_medium({-9, -9, 1}, {9, 9, 3}, glm::vec3(s1 * 0.7f), glm::vec3(s1 * 0.3f)),
                     box_medium({-9, -9, -1}, {9, 9, 0}, glm::vec3(s2), glm::vec3(0.0f))});
  const glm::vec3 o(0, 0, 4), d(0, 0, -1);
  const float t_max = 5.5f;  // ends at z = -1.5, past the second slab
  // Optical depth at distance t (z = 4 - t).
  const auto tau = [&](double t) {
    const double z = 4.0 - t;
    double v = s1 * std::clamp(3.0 - std::max(z, 1.0), 0.0, 2.0);
    v += s2 * std::clamp(0.0 - std::max(z, -1.0), 0.0, 1.0);
    return v;
  };
  const int bins = 40;
  std::vector<double> observed(bins + 1, 0.0), expected(bins + 1, 0.0);
  const int n = 200000;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < n; ++i) {
    const gpu::MediumEvent ev = gpu::media_sample(o, d, t_max, gpu::hero_channel(u(rng)), u(rng));
    const glm::vec3 weight = gpu::media_segment_weight(ev);
    if (!ev.scattered) {
      observed[bins] += 1.0;
      ASSERT_NEAR(weight.x, 1.0f, 1e-5f);  // grey: T / P(pass) = 1
      continue;
    }
    ASSERT_GE(ev.t, 0.0f);
    ASSERT_LE(ev.t, t_max);
    observed[std::min(bins - 1, int(ev.t / t_max * bins))] += 1.0;
    // Grey: T sigma_s / (sigma_t T) = the albedo of the slab it scattered in.
    ASSERT_NEAR(weight.x, ev.medium == 0u ? 0.7f : 1.0f, 1e-4f);
  }
  for (int b = 0; b < bins; ++b) {
    const double a = t_max * b / bins, c = t_max * (b + 1) / bins;
    expected[size_t(b)] = n * (std::exp(-tau(a)) - std::exp(-tau(c)));
  }
  expected[bins] = n * std::exp(-tau(t_max));
  const test::Chi2Result r = test::chi2_test(observed, expected);
  EXPECT_GT(r.p_value, 1e-3) << r.summary;
}

// With a different sigma_t per channel, a segment sampled in a uniformly chosen channel and
// weighted by f over the density averaged over channels (media_segment_weight) has
// E[weight; passed] = T(t_max) and E[weight; scattered] = integral of T sigma_s, in every channel.
TEST(MediaSampling, ChromaticWeightsAreUnbiasedInEveryChannel) {
  const glm::vec3 ss1(0.9f, 0.2f, 0.05f), sa1(0.1f, 0.3f, 0.0f), ss2(0.1f, 1.5f, 3.0f), sa2(0.4f, 0.0f, 0.2f);
  MediaBinding bind({box_medium({-9, -9, 1}, {9, 9, 3}, ss1, sa1), box_medium({-9, -9, -1}, {9, 9, 0}, ss2, sa2)});
  const glm::vec3 o(0, 0, 4), d(0, 0, -1);
  const float t_max = 5.5f;
  const glm::dvec3 st1 = glm::dvec3(ss1 + sa1), st2 = glm::dvec3(ss2 + sa2);
  // Exact: through slab 1 (length 2), a gap, slab 2 (length 1).
  const glm::dvec3 t1 = dexp(-2.0 * st1), t12 = t1 * dexp(-st2);
  const glm::dvec3 scatter = glm::dvec3(ss1) / st1 * (1.0 - t1) + t1 * glm::dvec3(ss2) / st2 * (1.0 - dexp(-st2));
  const int n = 400000;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  glm::dvec3 pass_sum(0.0), pass_sq(0.0), scatter_sum(0.0), scatter_sq(0.0);
  for (int i = 0; i < n; ++i) {
    const gpu::MediumEvent ev = gpu::media_sample(o, d, t_max, gpu::hero_channel(u(rng)), u(rng));
    const glm::dvec3 w(gpu::media_segment_weight(ev));
    ASSERT_TRUE(std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z));
    glm::dvec3& sum = ev.scattered ? scatter_sum : pass_sum;
    glm::dvec3& sq = ev.scattered ? scatter_sq : pass_sq;
    sum += w;
    sq += w * w;
  }
  for (int c = 0; c < 3; ++c) {
    const double mp = pass_sum[c] / n, ms = scatter_sum[c] / n;
    const double ep = std::sqrt((pass_sq[c] / n - mp * mp) / n), es = std::sqrt((scatter_sq[c] / n - ms * ms) / n);
    EXPECT_NEAR(mp, t12[c], 4.0 * ep + 1e-9) << "pass, channel " << c;
    EXPECT_NEAR(ms, scatter[c], 4.0 * es + 1e-9) << "scatter, channel " << c;
  }
}

TEST(MediaSampling, ASegmentOutsideEveryMediumPassesWithWeightOne) {
  MediaBinding bind({box_medium({-1, -1, -1}, {1, 1, 1}, glm::vec3(1.0f), glm::vec3(1.0f))});
  const gpu::MediumEvent ev = gpu::media_sample({5, 0, 0}, {0, 1, 0}, 10.0f, 0u, 0.999f);
  EXPECT_FALSE(ev.scattered);
  EXPECT_EQ(gpu::media_segment_weight(ev), glm::vec3(1.0f));
  // A medium that only absorbs in one channel: a path sampled in another channel still passes.
  MediaBinding one({everywhere(glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, 50.0f))});
  const gpu::MediumEvent red = gpu::media_sample({0, 0, 0}, {0, 1, 0}, 1.0f, 0u, 0.99f);
  EXPECT_FALSE(red.scattered);
  EXPECT_NEAR(gpu::media_segment_weight(red).x, 1.5f, 1e-5f);  // T / mean T = 1 / (2/3)
  EXPECT_LT(gpu::media_segment_weight(red).z, 1e-20f);
}

// --- Henyey-Greenstein --------------------------------------------------------------------------

TEST(HenyeyGreenstein, IsNormalizedAndHasMeanCosineG) {
  std::vector<double> x, w;
  gauss_legendre(400, x, w);
  for (float g : {-0.9f, -0.3f, 0.0f, 0.5f, 0.95f}) {
    double total = 0.0, mean = 0.0;
    for (size_t i = 0; i < x.size(); ++i) {
      const double p = gpu::hg_phase(g, static_cast<float>(x[i]));
      total += 2.0 * M_PI * w[i] * p;
      mean += 2.0 * M_PI * w[i] * p * x[i];
    }
    EXPECT_NEAR(total, 1.0, 2e-3) << g;
    EXPECT_NEAR(mean, g, 2e-3) << g;
  }
}

// Samples about an arbitrary travel direction: the cosine's histogram against the phase function
// integrated over each bin, and the azimuth uniform about the direction.
TEST(HenyeyGreenstein, SamplesFollowThePhaseFunction) {
  const glm::vec3 dir = glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f));
  std::vector<double> x, w;
  gauss_legendre(16, x, w);
  for (float g : {-0.6f, 0.0f, 0.3f, 0.85f}) {
    const int bins = 50, n = 200000;
    std::vector<double> observed(bins, 0.0), expected(bins, 0.0);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    double mean_cos = 0.0;
    for (int i = 0; i < n; ++i) {
      const glm::vec3 s = gpu::hg_sample(dir, g, {u(rng), u(rng)});
      ASSERT_NEAR(glm::length(s), 1.0f, 1e-4f);
      const double mu = glm::dot(glm::dvec3(dir), glm::dvec3(s));
      mean_cos += mu / n;
      observed[size_t(std::clamp(int((mu + 1.0) * 0.5 * bins), 0, bins - 1))] += 1.0;
    }
    for (int b = 0; b < bins; ++b) {
      const double lo = -1.0 + 2.0 * b / bins, hi = lo + 2.0 / bins;
      for (size_t i = 0; i < x.size(); ++i) {
        const double mu = 0.5 * (lo + hi) + 0.5 * (hi - lo) * x[i];
        expected[size_t(b)] += n * 2.0 * M_PI * 0.5 * (hi - lo) * w[i] * gpu::hg_phase(g, static_cast<float>(mu));
      }
    }
    const test::Chi2Result r = test::chi2_test(observed, expected);
    EXPECT_GT(r.p_value, 1e-3) << "g " << g << ": " << r.summary;
    EXPECT_NEAR(mean_cos, g, 0.01) << g;
  }
}

// --- renders against closed forms (the CPU twin) ------------------------------------------------

class MediaRender : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("icvk_media_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Scene scene(const std::string& json) const {
    const fs::path p = dir_ / "scene.json";
    std::ofstream(p, std::ios::binary) << json;
    return load_scene(p);
  }
  static RenderResult render(const Scene& s, uint32_t w, uint32_t h, uint32_t spp, uint32_t max_depth, bool centres) {
    RenderOptions o = default_render_options(s);
    o.width = w;
    o.height = h;
    o.spp = spp;
    o.max_depth = max_depth;
    o.pixel_centres = centres;
    return render_cpu(s, o);
  }
  // Mean of channel c over the image, and its standard error from the pixels' spread.
  static std::pair<double, double> image_mean(const std::vector<float>& rgb, int c) {
    const size_t n = rgb.size() / 3;
    double sum = 0.0, sq = 0.0;
    for (size_t i = 0; i < n; ++i) {
      sum += rgb[3 * i + size_t(c)];
      sq += double(rgb[3 * i + size_t(c)]) * rgb[3 * i + size_t(c)];
    }
    const double mean = sum / double(n);
    return {mean, std::sqrt(std::max(0.0, sq / double(n) - mean * mean) / double(n))};
  }

  fs::path dir_;
};

// A conservative medium (albedo 1) inside black walls that emit L = 1: L = 1 solves the transport
// equation everywhere, for any density and phase function, so every pixel's mean is 1.
TEST_F(MediaRender, AConservativeMediumInAnEmittingEnclosureIsAFurnace) {
  for (const char* g : {"0", "0.7", "-0.5"}) {
    const Scene s = scene(std::string(R"({
      "camera": {"position": [0, 0, 0.5], "direction": [0, 0, -1], "fov": 90},
      "materials": {"glow": {"albedo": 0, "emission": 1}},
      "meshes": [{"type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "inward": true, "material": "glow"}],
      "media": [{"sigma_s": [0.6, 1.2, 2.4], "g": )") + g + R"(}]
    })");
    const RenderResult r = render(s, 12, 12, 128, 64, false);
    for (int c = 0; c < 3; ++c) {
      const auto [mean, err] = image_mean(r.color, c);
      EXPECT_NEAR(mean, 1.0, std::max(4.0 * err, 0.004)) << "g " << g << " channel " << c;
    }
    // The light that reaches the camera is mostly scattered: the volume AOV holds it.
    ASSERT_EQ(r.volume.size(), r.color.size());
    EXPECT_GT(image_mean(r.volume, 2).first, 0.5) << g;
  }
}

// An absorbing slab with a different coefficient per channel between the camera and a lamp:
// each pixel is exp(-sigma_a L) with L the ray's path in the slab.
TEST_F(MediaRender, AnAbsorbingSlabAttenuatesALampByBeerLambertPerChannel) {
  const Scene s = scene(R"({
    "camera": {"position": [0, 0, 3], "direction": [0, 0, -1], "fov": 40},
    "materials": {"lamp": {"albedo": 0, "emission": 1}},
    "meshes": [{"type": "quad", "corners": [[-5, -5, 0], [5, -5, 0], [5, 5, 0], [-5, 5, 0]], "material": "lamp"}],
    "media": [{"sigma_a": [0.25, 1.0, 2.0], "box": {"min": [-9, -9, 1], "max": [9, 9, 2]}}]
  })");
  const uint32_t w = 6, h = 6;
  const RenderResult r = render(s, w, h, 4096, 8, true);
  const glm::dvec3 sigma(0.25, 1.0, 2.0);
  const double tan_half = std::tan(20.0 * M_PI / 180.0);
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      // The pixel centre's ray: path length in the unit slab is 1 / cos of its angle to the axis.
      const double px = (2.0 * (x + 0.5) / w - 1.0) * tan_half, py = (1.0 - 2.0 * (y + 0.5) / h) * tan_half;
      const double length = std::sqrt(1.0 + px * px + py * py);
      for (int c = 0; c < 3; ++c) {
        const double expected = std::exp(-sigma[c] * length);
        // About 4 standard errors of a pixel at 4096 samples (the blue channel's is the largest).
        EXPECT_NEAR(r.color[3 * (y * w + x) + size_t(c)], expected, 0.1 * expected + 1e-3) << x << "," << y << " c" << c;
      }
    }
  }
  for (int c = 0; c < 3; ++c) {
    const auto [mean, err] = image_mean(r.color, c);
    double expected = 0.0;
    for (uint32_t y = 0; y < h; ++y)
      for (uint32_t x = 0; x < w; ++x) {
        const double px = (2.0 * (x + 0.5) / w - 1.0) * tan_half, py = (1.0 - 2.0 * (y + 0.5) / h) * tan_half;
        expected += std::exp(-sigma[c] * std::sqrt(1.0 + px * px + py * py)) / (w * h);
      }
    EXPECT_NEAR(mean, expected, 4.0 * err + 1e-4) << c;
  }
  // Nothing scatters: the volume AOV is black.
  EXPECT_EQ(image_mean(r.volume, 0).first, 0.0);
}

// Single scattering (max_depth 1) of a square lamp above a slab of anisotropic medium, seen along
// one camera ray, against a quadrature of its integral: along the ray, T_cam sigma_s times the
// lamp's area integral of phase * T_light * L_e cos_l / r^2. The 8 x 8 pixels of a 0.2 degree
// camera see the same ray within 0.007 units, so their mean is 65536 samples of it.
TEST_F(MediaRender, SingleScatteringMatchesQuadrature) {
  const Scene s = scene(R"({
    "camera": {"position": [0, 0, 4], "direction": [0, 0, -1], "fov": 0.2},
    "materials": {"lamp": {"albedo": 0, "emission": 10}},
    "meshes": [{"type": "quad", "corners": [[-0.25, 1, -0.25], [0.25, 1, -0.25], [0.25, 1, 0.25], [-0.25, 1, 0.25]],
                "material": "lamp"}],
    "media": [{"sigma_s": [0.5, 0.5, 0.5], "sigma_a": [0.1, 0.3, 0.0], "g": 0.5, "box": {"min": [-1, -1, -1], "max": [1, 0.9, 1]}}]
  })");
  // The lamp's quad faces down (its corners wind clockwise seen from above).
  const RenderResult r = render(s, 8, 8, 1024, 1, true);
  std::vector<double> x, w;
  gauss_legendre(48, x, w);
  const glm::dvec3 sigma_t(0.6, 0.8, 0.5);
  glm::dvec3 expected(0.0);
  for (size_t i = 0; i < x.size(); ++i) {
    const double t = 4.0 + x[i];  // z from 1 to -1
    const glm::dvec3 p(0.0, 0.0, 4.0 - t);
    const glm::dvec3 t_cam = dexp(-sigma_t * (t - 3.0));
    for (size_t j = 0; j < x.size(); ++j) {
      for (size_t k = 0; k < x.size(); ++k) {
        const glm::dvec3 q(0.25 * x[j], 1.0, 0.25 * x[k]);
        const glm::dvec3 to = q - p;
        const double r2 = glm::dot(to, to), len = std::sqrt(r2);
        const glm::dvec3 wi = to / len;
        const double phase = gpu::hg_phase(0.5f, static_cast<float>(-wi.z));  // travel direction (0, 0, -1)
        const double cos_l = wi.y;
        // The segment is in the slab while y < 0.9: 0.9 of its length.
        const glm::dvec3 t_light = dexp(-sigma_t * (0.9 * len));
        const double area_weight = 0.25 * 0.25 * w[j] * w[k];
        expected += w[i] * t_cam * 0.5 * phase * t_light * 10.0 * cos_l / r2 * area_weight;
      }
    }
  }
  for (int c = 0; c < 3; ++c) {
    const auto [mean, err] = image_mean(r.color, c);
    EXPECT_NEAR(mean, expected[c], 4.0 * err + 0.002 * expected[c]) << c;
    EXPECT_LT(err, 0.01 * expected[c]) << c;  // the bound above is tight
  }
  EXPECT_EQ(r.volume, r.color);  // all of it scattered in the medium
}

}  // namespace
}  // namespace icvk
