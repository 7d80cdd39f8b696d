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
#include "render/media_tables.h"
#include "scene/scene_loader.h"
#include "support/chi2.h"
#include "support/image_stats.h"
#include "support/scene_dir.h"
#include "util/gauss_legendre.h"

namespace icvk {
namespace {

namespace fs = std::filesystem;

// Binds media (and their grids' data) for the shared code's scene_medium() on this thread while
// alive.
class MediaBinding {
 public:
  explicit MediaBinding(std::vector<gpu::GpuMedium> media, std::vector<float> data = {0.0f})
      : media_(std::move(media)), data_(std::move(data)), saved_(t_cpu_shading) {
    t_cpu_shading.media = media_.data();
    t_cpu_shading.media_count = static_cast<uint32_t>(media_.size());
    t_cpu_shading.media_data = data_.data();
  }
  ~MediaBinding() { t_cpu_shading = saved_; }
  MediaBinding(const MediaBinding&) = delete;
  MediaBinding& operator=(const MediaBinding&) = delete;

 private:
  std::vector<gpu::GpuMedium> media_;
  std::vector<float> data_;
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
  m.grid_offset = gpu::k_no_grid;
  return m;
}

gpu::GpuMedium everywhere(glm::vec3 sigma_s, glm::vec3 sigma_a, float g = 0.0f) {
  gpu::GpuMedium m = box_medium(glm::vec3(0.0f), glm::vec3(0.0f), sigma_s, sigma_a, g);
  m.bounds = gpu::k_medium_everywhere;
  return m;
}

constexpr uint32_t k_media = gpu::k_feature_media;
std::uniform_int_distribution<uint32_t> seed;  // a hash word: the tracking loops' numbers

glm::dvec3 dexp(glm::dvec3 v) { return {std::exp(v.x), std::exp(v.y), std::exp(v.z)}; }

// Samples n free flights along (o, d, t_max) in uniformly chosen hero channels and checks, per
// channel, E[weight; passed] = `passed` and E[weight; scattered] = `scattered` within 4 standard
// errors (media_segment_weight: one-sample MIS over the channels).
void expect_unbiased_flights(uint32_t features, glm::vec3 o, glm::vec3 d, float t_max, glm::dvec3 passed,
                             glm::dvec3 scattered, uint32_t rng_seed) {
  const int n = 400000;
  std::mt19937 rng(rng_seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  glm::dvec3 pass_sum(0.0), pass_sq(0.0), scatter_sum(0.0), scatter_sq(0.0);
  for (int i = 0; i < n; ++i) {
    const gpu::MediumEvent ev = gpu::media_sample(features, o, d, t_max, gpu::hero_channel(u(rng)), seed(rng));
    const glm::dvec3 w(gpu::media_segment_weight(ev));
    ASSERT_TRUE(std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z));
    (ev.scattered ? scatter_sum : pass_sum) += w;
    (ev.scattered ? scatter_sq : pass_sq) += w * w;
  }
  for (int c = 0; c < 3; ++c) {
    const double mp = pass_sum[c] / n, ms = scatter_sum[c] / n;
    const double ep = std::sqrt((pass_sq[c] / n - mp * mp) / n), es = std::sqrt((scatter_sq[c] / n - ms * ms) / n);
    EXPECT_NEAR(mp, passed[c], 4.0 * ep + 1e-9) << "passed, channel " << c;
    EXPECT_NEAR(ms, scattered[c], 4.0 * es + 1e-9) << "scattered, channel " << c;
  }
}

// --- transmittance ---------------------------------------------------------------------------

TEST(MediaTransmittance, IsBeerLambertOverThePartsOfTheRayInsideEachMedium) {
  // Two slabs along z, a ray from z = 5 down the z axis: 1 unit through the first, 0.5 through
  // the second (the segment stops at t = 4.75, z = 0.25).
  const glm::vec3 sa(0.2f, 0.5f, 1.0f), ss(0.3f, 0.0f, 0.1f), sb(2.0f, 1.0f, 0.5f);
  MediaBinding bind({box_medium({-9, -9, 2}, {9, 9, 3}, ss, sa), box_medium({-9, -9, -1}, {9, 9, 0.75f}, sb, glm::vec3(0))});
  const glm::vec3 o(0.0f, 0.0f, 5.0f), d(0.0f, 0.0f, -1.0f);
  const glm::dvec3 tau = glm::dvec3(sa + ss) * 1.0 + glm::dvec3(sb) * 0.5;
  const glm::vec3 t = gpu::media_transmittance(k_media, o, d, 4.75f, 0u);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(t[c], std::exp(-tau[c]), 1e-6) << c;
  // A segment that ends inside the first slab, and one that starts inside it (the camera inside).
  EXPECT_NEAR(gpu::media_transmittance(k_media, o, d, 2.5f, 0u).x, std::exp(-0.5 * (sa.x + ss.x)), 1e-6);
  EXPECT_NEAR(gpu::media_transmittance(k_media, {0, 0, 2.5f}, {0, 0, 1}, 10.0f, 0u).y, std::exp(-0.5 * (sa.y + ss.y)), 1e-6);
  // Oblique: the path length in a slab is thickness / |cos|.
  const glm::vec3 oblique = glm::normalize(glm::vec3(0.6f, 0.0f, -0.8f));
  EXPECT_NEAR(gpu::media_transmittance(k_media, o, oblique, 3.0f / 0.8f, 0u).z, std::exp(-(sa.z + ss.z) / 0.8), 1e-5);
  // A ray that misses both, and one that stops before the first.
  EXPECT_EQ(gpu::media_transmittance(k_media, o, {1, 0, 0}, 100.0f, 0u), glm::vec3(1.0f));
  EXPECT_EQ(gpu::media_transmittance(k_media, o, d, 2.0f, 0u), glm::vec3(1.0f));
}

TEST(MediaTransmittance, AMediumEverywhereAttenuatesEverySegmentAndEscapesToZero) {
  MediaBinding bind({everywhere(glm::vec3(0.25f), glm::vec3(0.5f, 0.0f, 1.0f))});
  const glm::vec3 t = gpu::media_transmittance(k_media, {3, -2, 1}, glm::normalize(glm::vec3(1, 2, 3)), 2.0f, 0u);
  EXPECT_NEAR(t.x, std::exp(-1.5), 1e-6);
  EXPECT_NEAR(t.y, std::exp(-0.5), 1e-6);
  EXPECT_NEAR(t.z, std::exp(-2.5), 1e-6);
  EXPECT_EQ(gpu::media_transmittance(k_media, {0, 0, 0}, {0, 1, 0}, gpu::k_ray_far, 0u), glm::vec3(0.0f));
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
    const gpu::MediumEvent ev = gpu::media_sample(k_media, o, d, t_max, gpu::hero_channel(u(rng)), seed(rng));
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
  expect_unbiased_flights(k_media, o, d, t_max, t12, scatter, 11);
}

TEST(MediaSampling, ASegmentOutsideEveryMediumPassesWithWeightOne) {
  MediaBinding bind({box_medium({-1, -1, -1}, {1, 1, 1}, glm::vec3(1.0f), glm::vec3(1.0f))});
  const gpu::MediumEvent ev = gpu::media_sample(k_media, {5, 0, 0}, {0, 1, 0}, 10.0f, 0u, 0xfff00000u);
  EXPECT_FALSE(ev.scattered);
  EXPECT_EQ(gpu::media_segment_weight(ev), glm::vec3(1.0f));
  // A medium that only absorbs in one channel: a path sampled in another channel still passes.
  MediaBinding one({everywhere(glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, 50.0f))});
  const gpu::MediumEvent red = gpu::media_sample(k_media, {0, 0, 0}, {0, 1, 0}, 1.0f, 0u, 0xfd000000u);
  EXPECT_FALSE(red.scattered);
  EXPECT_NEAR(gpu::media_segment_weight(red).x, 1.5f, 1e-5f);  // T / mean T = 1 / (2/3)
  EXPECT_LT(gpu::media_segment_weight(red).z, 1e-20f);
}

// --- density grids -------------------------------------------------------------------------------

constexpr uint32_t k_grid = gpu::k_feature_media | gpu::k_feature_media_grid;

// A medium over the box [0, n] x [0, 1] x [0, 1] whose grid has n x 1 x 1 voxels of `values`, as
// the media tables lay it out (bricks of k_media_brick_voxels).
struct GridCase {
  std::vector<gpu::GpuMedium> media;
  std::vector<float> data;
};
GridCase ramp_medium(const std::vector<float>& values, glm::vec3 sigma_s, glm::vec3 sigma_a) {
  Scene scene;
  Medium m;
  m.sigma_s = sigma_s;
  m.sigma_a = sigma_a;
  m.bounds = MediumBounds::box;
  m.box_min = glm::vec3(0.0f);
  m.box_max = glm::vec3(float(values.size()), 1.0f, 1.0f);
  m.density.dims = glm::uvec3(uint32_t(values.size()), 1u, 1u);
  m.density.values = values;
  for (float v : values) m.density.max_value = std::max(m.density.max_value, v);
  scene.media.push_back(m);
  GridCase c;
  append_media_tables(scene, glm::dvec3(0.0), c.media, c.data);
  return c;
}

// The optical depth (density integral) along x from 0 to x of that grid on its voxels' centre line:
// the trilinear density is piecewise linear in x, through v_i at i + 0.5 and v_0 / 2, v_n-1 / 2
// at the ends (its outer neighbours are 0), so a trapezoid sum over those knots is exact.
double ramp_depth(const std::vector<float>& v, double x) {
  std::vector<std::pair<double, double>> knots = {{0.0, 0.5 * v.front()}};
  for (size_t i = 0; i < v.size(); ++i) knots.push_back({i + 0.5, v[i]});
  knots.push_back({double(v.size()), 0.5 * v.back()});
  double sum = 0.0;
  for (size_t k = 1; k < knots.size() && knots[k - 1].first < x; ++k) {
    const auto [x0, y0] = knots[k - 1];
    const auto [x1, y1] = knots[k];
    const double xe = std::min(x, x1), ye = y0 + (y1 - y0) * (xe - x0) / (x1 - x0);
    sum += 0.5 * (y0 + ye) * (xe - x0);
  }
  return sum;
}

const std::vector<float> k_ramp = {0.2f, 1.0f, 2.5f, 0.0f, 0.0f, 4.0f, 1.5f, 0.5f, 3.0f, 2.0f, 0.7f, 0.1f, 1.2f, 0.3f};

TEST(GridMedia, DensityIsTrilinearBetweenVoxelCentresAndZeroOutside) {
  const GridCase c = ramp_medium(k_ramp, glm::vec3(1.0f), glm::vec3(0.0f));
  MediaBinding bind(c.media, c.data);
  const gpu::GpuMedium m = c.media[0];
  EXPECT_EQ(m.grid_dims, glm::uvec4(14, 1, 1, k_media_brick_voxels));
  EXPECT_EQ(m.brick_dims.x, 2u);
  EXPECT_FLOAT_EQ(gpu::medium_density(m, {2.5f, 0.5f, 0.5f}), 2.5f);
  EXPECT_FLOAT_EQ(gpu::medium_density(m, {2.0f, 0.5f, 0.5f}), 1.75f);
  EXPECT_FLOAT_EQ(gpu::medium_density(m, {0.25f, 0.5f, 0.5f}), 0.15f);   // towards the 0 outside
  EXPECT_FLOAT_EQ(gpu::medium_density(m, {1.5f, 0.25f, 0.5f}), 0.75f);   // half way to y's 0 neighbour
  EXPECT_EQ(gpu::medium_density(m, {-0.6f, 0.5f, 0.5f}), 0.0f);
  EXPECT_EQ(gpu::medium_density(m, {16.0f, 0.5f, 0.5f}), 0.0f);
}

// Every brick's majorant bounds the interpolated density anywhere inside the brick.
TEST(GridMedia, BrickMajorantsBoundTheDensityEverywhereInTheirBrick) {
  DensityGrid grid;
  grid.dims = {11, 6, 9};
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (uint32_t i = 0; i < 11 * 6 * 9; ++i) grid.values.push_back(u(rng) < 0.3f ? 0.0f : 5.0f * u(rng) * u(rng));
  glm::uvec3 bricks;
  const uint32_t b = 4;
  const std::vector<float> majorant = brick_majorants(grid, b, bricks);
  EXPECT_EQ(bricks, glm::uvec3(3, 2, 3));
  const auto voxel = [&](int x, int y, int z) {
    if (x < 0 || y < 0 || z < 0 || x >= 11 || y >= 6 || z >= 9) return 0.0f;
    return grid.values[(size_t(z) * 6 + size_t(y)) * 11 + size_t(x)];
  };
  for (int n = 0; n < 20000; ++n) {
    const glm::vec3 c(11.0f * u(rng), 6.0f * u(rng), 9.0f * u(rng));  // cell coordinates
    const glm::vec3 g = c - glm::vec3(0.5f);
    const glm::ivec3 f(glm::floor(g));
    const glm::vec3 w = g - glm::vec3(f);
    float d = 0.0f;
    for (int k = 0; k < 8; ++k)
      d += ((k & 1) ? w.x : 1 - w.x) * ((k & 2) ? w.y : 1 - w.y) * ((k & 4) ? w.z : 1 - w.z) *
           voxel(f.x + (k & 1), f.y + ((k >> 1) & 1), f.z + ((k >> 2) & 1));
    const glm::uvec3 brick = glm::min(glm::uvec3(c) / b, bricks - 1u);
    ASSERT_LE(d, majorant[(size_t(brick.z) * bricks.y + brick.y) * bricks.x + brick.x] * (1.0f + 1e-6f)) << n;
  }
}

// Ratio tracking through the grid along its centre line, against exp(-sigma_t * integral), per
// channel (a different sigma_t in each), from inside and across the whole grid.
TEST(GridMedia, RatioTrackingIsUnbiasedAgainstTheExactIntegral) {
  const glm::vec3 ss(0.3f, 0.8f, 0.1f), sa(0.1f, 0.0f, 0.9f);
  const GridCase c = ramp_medium(k_ramp, ss, sa);
  MediaBinding bind(c.media, c.data);
  const glm::dvec3 st(ss + sa);
  for (const auto& [x0, x1] : {std::pair{-1.0, 16.0}, std::pair{2.2, 9.7}}) {
    const glm::vec3 o(float(x0), 0.5f, 0.5f), d(1.0f, 0.0f, 0.0f);
    const double depth = ramp_depth(k_ramp, x1) - ramp_depth(k_ramp, std::max(x0, 0.0));
    const int n = 40000;
    std::mt19937 rng(9);
    glm::dvec3 sum(0.0), sq(0.0);
    for (int i = 0; i < n; ++i) {
      const glm::dvec3 t(gpu::media_transmittance(k_grid, o, d, float(x1 - x0), seed(rng)));
      sum += t;
      sq += t * t;
    }
    for (int k = 0; k < 3; ++k) {
      const double mean = sum[k] / n, err = std::sqrt(std::max(1e-30, sq[k] / n - mean * mean) / n);
      EXPECT_NEAR(mean, std::exp(-st[k] * depth), 4.0 * err + 1e-6) << "from " << x0 << ", channel " << k;
    }
  }
}

// Delta tracking in a grey grid: 40 distance bins plus passing against the exact probabilities.
TEST(GridMedia, DeltaTrackingDistancesFollowTheTransmittance) {
  const float sigma = 0.9f;
  const GridCase c = ramp_medium(k_ramp, glm::vec3(sigma * 0.6f), glm::vec3(sigma * 0.4f));
  MediaBinding bind(c.media, c.data);
  const glm::vec3 o(-1.0f, 0.5f, 0.5f), d(1.0f, 0.0f, 0.0f);
  const float t_max = 16.0f;
  const int bins = 40, n = 200000;
  std::vector<double> observed(bins + 1, 0.0), expected(bins + 1, 0.0);
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < n; ++i) {
    const gpu::MediumEvent ev = gpu::media_sample(k_grid, o, d, t_max, gpu::hero_channel(u(rng)), seed(rng));
    const glm::vec3 w = gpu::media_segment_weight(ev);
    if (!ev.scattered) {
      observed[bins] += 1.0;
      ASSERT_NEAR(w.x, 1.0f, 1e-4f);
      continue;
    }
    ASSERT_NEAR(w.x, 0.6f, 1e-4f);  // grey: the albedo
    observed[std::min(bins - 1, int(ev.t / t_max * bins))] += 1.0;
  }
  const auto cdf = [&](double t) { return 1.0 - std::exp(-sigma * ramp_depth(k_ramp, std::max(0.0, t - 1.0))); };
  for (int b = 0; b < bins; ++b) expected[size_t(b)] = n * (cdf(t_max * (b + 1) / bins) - cdf(t_max * b / bins));
  expected[bins] = n * (1.0 - cdf(t_max));
  const test::Chi2Result r = test::chi2_test(observed, expected);
  EXPECT_GT(r.p_value, 1e-3) << r.summary;
}

// Chromatic delta tracking weighted by media_segment_weight: E[weight; passed] = T and
// E[weight; scattered] = integral of T sigma_s = sigma_s / sigma_t (1 - T), per channel.
TEST(GridMedia, ChromaticDeltaTrackingIsUnbiasedInEveryChannel) {
  // Optical depths about 1.8, 1.2 and 0.1 across the grid.
  const glm::vec3 ss(0.09f, 0.02f, 0.005f), sa(0.01f, 0.05f, 0.0f);
  const GridCase c = ramp_medium(k_ramp, ss, sa);
  MediaBinding bind(c.media, c.data);
  const glm::dvec3 st(ss + sa);
  const glm::vec3 o(-1.0f, 0.5f, 0.5f), d(1.0f, 0.0f, 0.0f);
  const double depth = ramp_depth(k_ramp, 14.0);
  const glm::dvec3 t = dexp(-st * depth), scatter = glm::dvec3(ss) / st * (1.0 - t);
  expect_unbiased_flights(k_grid, o, d, 16.0f, t, scatter, 17);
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

// Near |g| = 0.999 (the loader's bound) the peak stays finite and positive, and below 1e-3 the
// function is isotropic, as hg_sample samples it there.
TEST(HenyeyGreenstein, StaysFiniteAtThePeakAndIsIsotropicForTinyG) {
  for (float g : {0.999f, -0.999f, 0.99f}) {
    const float peak = gpu::hg_phase(g, g > 0 ? 1.0f : -1.0f);
    EXPECT_TRUE(std::isfinite(peak) && peak > 0.0f) << g;
    // (1 + g) / (4 pi (1 - g)^2), relative to float's rounding of 1 - g.
    EXPECT_NEAR(peak, (1.0 + std::abs(g)) / (4.0 * M_PI * (1.0 - std::abs(g)) * (1.0 - std::abs(g))), 1e-3 * peak) << g;
  }
  EXPECT_EQ(gpu::hg_phase(5e-4f, 0.9f), gpu::k_inv_four_pi);
  EXPECT_EQ(gpu::hg_phase(-5e-4f, -0.9f), gpu::k_inv_four_pi);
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
  Scene scene(const std::string& json) const { return dir_.load(json); }
  static RenderResult render(const Scene& s, uint32_t w, uint32_t h, uint32_t spp, uint32_t max_depth, bool centres) {
    RenderOptions o = default_render_options(s);
    o.width = w;
    o.height = h;
    o.spp = spp;
    o.max_depth = max_depth;
    o.pixel_centres = centres;
    return render_cpu(s, o);
  }
  test::SceneDir dir_{"icvk_media"};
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
      const auto [mean, err] = test::channel_mean(r.color, c);
      EXPECT_NEAR(mean, 1.0, std::max(4.0 * err, 0.004)) << "g " << g << " channel " << c;
    }
    // The light that reaches the camera is mostly scattered: the volume AOV holds it.
    ASSERT_EQ(r.volume.size(), r.color.size());
    EXPECT_GT(test::channel_mean(r.volume, 2).mean, 0.5) << g;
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
    const auto [mean, err] = test::channel_mean(r.color, c);
    double expected = 0.0;
    for (uint32_t y = 0; y < h; ++y)
      for (uint32_t x = 0; x < w; ++x) {
        const double px = (2.0 * (x + 0.5) / w - 1.0) * tan_half, py = (1.0 - 2.0 * (y + 0.5) / h) * tan_half;
        expected += std::exp(-sigma[c] * std::sqrt(1.0 + px * px + py * py)) / (w * h);
      }
    EXPECT_NEAR(mean, expected, 4.0 * err + 1e-4) << c;
  }
  // Nothing scatters: the volume AOV is black.
  EXPECT_EQ(test::channel_mean(r.volume, 0).mean, 0.0);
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
    const auto [mean, err] = test::channel_mean(r.color, c);
    EXPECT_NEAR(mean, expected[c], 4.0 * err + 0.002 * expected[c]) << c;
    EXPECT_LT(err, 0.01 * expected[c]) << c;  // the bound above is tight
  }
  EXPECT_EQ(r.volume, r.color);  // all of it scattered in the medium
}

}  // namespace
}  // namespace icvk
