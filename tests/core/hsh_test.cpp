// Hemispherical harmonics (shaders/shared/hsh.h), on the CPU with the code the shaders run:
//  - orthonormal over the hemisphere, by an exact quadrature;
//  - hsh_eval (all functions at once) equals hsh_basis function by function;
//  - projection and reconstruction: band-limited functions come back exactly, a smooth lobe's
//    error falls with the order (the table is printed);
//  - turning about the normal (hsh_rotate_z) equals re-projecting the turned function;
//  - irradiance is the first coefficient of L cos, scaled;
//  - from one cosine-stratified gather, the coefficients of L cos (what records store) converge
//    to the integral, and those of L itself do not (the 1 / cos weight has infinite variance).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "shared/hsh.h"
#include "shared/sampling.h"
#include "support/hemisphere_quadrature.h"

namespace {
using namespace icvk::gpu;
using icvk::test::hemisphere_quadrature;
using icvk::test::QuadratureNode;
using Function = std::function<double(glm::vec3)>;

constexpr uint32_t k_order = k_hsh_max_order;

std::vector<double> project(const Function& f, uint32_t order, const std::vector<QuadratureNode>& q) {
  std::vector<double> c(hsh_count(order), 0.0);
  float h[k_hsh_max_count];
  for (const QuadratureNode& node : q) {
    hsh_eval(order, node.w, h);
    double v = f(node.w) * node.weight;
    for (uint32_t i = 0; i < hsh_count(order); ++i) c[i] += v * double(h[i]);
  }
  return c;
}

double reconstruct(const std::vector<double>& c, uint32_t order, glm::vec3 w) {
  float h[k_hsh_max_count];
  hsh_eval(order, w, h);
  double v = 0.0;
  for (uint32_t i = 0; i < hsh_count(order); ++i) v += c[i] * double(h[i]);
  return v;
}

// Relative L2 distance between f and its order-n reconstruction, by quadrature.
double relative_error(const Function& f, uint32_t order, const std::vector<QuadratureNode>& q) {
  std::vector<double> c = project(f, order, q);
  double err = 0.0, norm = 0.0;
  for (const QuadratureNode& node : q) {
    double v = f(node.w);
    double d = reconstruct(c, order, node.w) - v;
    err += d * d * node.weight;
    norm += v * v * node.weight;
  }
  return std::sqrt(err / norm);
}

glm::vec3 unit_direction(double theta, double phi) {
  return {float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)), float(std::cos(theta))};
}

// A smooth lobe of sharpness k around a tilted axis: exp(k (w.d - 1)).
Function lobe(double k, glm::vec3 d) {
  return [k, d](glm::vec3 w) { return std::exp(k * (double(glm::dot(w, d)) - 1.0)); };
}

TEST(HshBasis, IsOrthonormalOverTheHemisphereByQuadrature) {
  // 24 nodes integrate the (polynomial in cos theta) products of bands below 10 exactly; 32 phi
  // nodes the products of their azimuthal factors.
  std::vector<QuadratureNode> q = hemisphere_quadrature(24, 32);
  uint32_t n = hsh_count(k_order);
  std::vector<double> gram(size_t(n) * n, 0.0);
  float h[k_hsh_max_count];
  for (const QuadratureNode& node : q) {
    hsh_eval(k_order, node.w, h);
    for (uint32_t i = 0; i < n; ++i)
      for (uint32_t j = 0; j < n; ++j) gram[i * n + j] += node.weight * double(h[i]) * double(h[j]);
  }
  double worst = 0.0;
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = 0; j < n; ++j) worst = std::max(worst, std::abs(gram[i * n + j] - (i == j ? 1.0 : 0.0)));
  std::printf("order %u: largest |<H_i, H_j> - delta_ij| = %.2e\n", k_order, worst);
  EXPECT_LT(worst, 2e-5);
}

TEST(HshBasis, EvalEqualsTheBasisFunctionByFunction) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  float h[k_hsh_max_count];
  for (int trial = 0; trial < 200; ++trial) {
    // Include the pole and the horizon.
    double theta = trial == 0 ? 0.0 : (trial == 1 ? std::numbers::pi / 2 : std::acos(unit(rng)));
    glm::vec3 w = unit_direction(theta, 2.0 * std::numbers::pi * unit(rng));
    hsh_eval(k_order, w, h);
    for (int l = 0; l < int(k_order); ++l)
      for (int m = -l; m <= l; ++m) {
        float b = hsh_basis(l, m, w);
        ASSERT_NEAR(h[hsh_index(l, m)], b, 2e-5f * std::max(1.0f, std::abs(b))) << "l " << l << " m " << m;
        ASSERT_TRUE(std::isfinite(b));
      }
  }
  EXPECT_EQ(hsh_band(hsh_index(7, -7)), 7);
  EXPECT_EQ(hsh_band(hsh_index(7, 7)), 7);
  EXPECT_EQ(hsh_band(hsh_index(8, -8)), 8);
}

TEST(HshProjection, BandLimitedFunctionsComeBackExactly) {
  std::vector<QuadratureNode> q = hemisphere_quadrature(24, 32);
  // cos theta = (1 + x) / 2 lies in bands 0 and 1; x^2 sin(phi)-free products stay in band 2.
  Function cosine = [](glm::vec3 w) { return double(w.z); };
  Function band2 = [](glm::vec3 w) { return double(hsh_basis(2, -1, w)) + 0.5 * double(hsh_basis(1, 1, w)); };
  EXPECT_LT(relative_error(cosine, 2, q), 1e-5);
  EXPECT_LT(relative_error(band2, 3, q), 1e-5);
  EXPECT_GT(relative_error(band2, 2, q), 0.5);
}

TEST(HshProjection, ASmoothLobesErrorFallsWithTheOrder) {
  // The m != 0 functions vanish at the horizon like cos(theta)^(|m|/2), so a function that varies
  // with phi there (a tilted lobe L) converges slowly; L cos, which vanishes there, converges fast
  // (for lobes as broad as indirect light; a sharp one, k = 16, converges alike either way).
  std::vector<QuadratureNode> q = hemisphere_quadrature(48, 96);
  glm::vec3 d = unit_direction(0.6, 0.8);
  std::printf("relative L2 error of a projected lobe L = exp(k (w.d - 1)), d at 34 degrees:\n order:   ");
  for (uint32_t n = 1; n <= k_order; ++n) std::printf(" %6u", n);
  std::printf("\n");
  for (double k : {1.0, 4.0, 16.0}) {
    for (bool cosine : {false, true}) {
      Function l = lobe(k, d);
      Function f = cosine ? Function([l](glm::vec3 w) { return l(w) * double(w.z); }) : l;
      std::printf(" k=%-2.0f %-5s", k, cosine ? "L cos" : "L");
      double previous = 2.0;
      for (uint32_t n = 1; n <= k_order; ++n) {
        double e = relative_error(f, n, q);
        std::printf(" %6.4f", e);
        EXPECT_LE(e, previous + 1e-9) << "k " << k << " order " << n;
        previous = e;
      }
      std::printf("\n");
      if (cosine && k <= 4.0) {
        EXPECT_LT(previous, 1e-3) << k;
      }
      if (!cosine) {
        EXPECT_LT(previous, 0.02) << k;
      }
    }
  }
}

TEST(HshRotation, TurningAboutTheNormalEqualsReprojection) {
  std::vector<QuadratureNode> q = hemisphere_quadrature(24, 32);
  // A function of bands below the order (so projection is exact) with every m present.
  Function f = [](glm::vec3 w) {
    double v = 0.0;
    for (int l = 0; l < 6; ++l)
      for (int m = -l; m <= l; ++m) v += std::sin(1.3 * l + 0.7 * m + 0.2) * double(hsh_basis(l, m, w));
    return v;
  };
  for (double a : {0.3, 1.7, -2.4}) {
    std::vector<double> c = project(f, 6, q);
    float cf[k_hsh_max_count] = {};
    for (size_t i = 0; i < c.size(); ++i) cf[i] = float(c[i]);
    hsh_rotate_z(6, vec2(float(std::cos(a)), float(std::sin(a))), cf);
    Function turned = [&](glm::vec3 w) {
      double ca = std::cos(-a), sa = std::sin(-a);
      glm::vec3 back(float(ca * w.x - sa * w.y), float(sa * w.x + ca * w.y), w.z);
      return f(back);
    };
    std::vector<double> expected = project(turned, 6, q);
    for (size_t i = 0; i < c.size(); ++i) EXPECT_NEAR(cf[i], expected[i], 2e-5) << "angle " << a << " index " << i;
  }
}

TEST(HshIrradiance, IsTheFirstCoefficientOfLCosScaled) {
  std::vector<QuadratureNode> q = hemisphere_quadrature(48, 96);
  for (const Function& l : {Function([](glm::vec3) { return 1.0; }), Function([](glm::vec3 w) { return double(w.z); }),
                            lobe(8.0, unit_direction(1.1, 2.0))}) {
    Function f = [l](glm::vec3 w) { return l(w) * double(w.z); };
    std::vector<double> c = project(f, 1, q);
    double expected = 0.0;
    for (const QuadratureNode& node : q) expected += f(node.w) * node.weight;
    EXPECT_NEAR(hsh_irradiance(float(c[0])), expected, 2e-5 * std::max(1.0, expected));
  }
}

// The coefficients of L cos (weight pi / (M N): the density of a cosine stratum is
// M N cos theta / pi), or of L itself (weight pi / (M N cos theta)), from one cosine-stratified
// gather as records make it.
std::vector<double> project_from_strata(const Function& l, bool cosine, uint32_t order, uint32_t m, uint32_t n,
                                        uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<double> c(hsh_count(order), 0.0);
  float h[k_hsh_max_count];
  for (uint32_t j = 0; j < m; ++j)
    for (uint32_t k = 0; k < n; ++k) {
      glm::vec3 w = sample_cosine_stratum(j, k, m, n, vec2(unit(rng), unit(rng)));
      hsh_eval(order, w, h);
      double v = l(w) * std::numbers::pi / (double(m) * n);
      if (!cosine) v /= double(w.z);
      for (uint32_t i = 0; i < c.size(); ++i) c[i] += v * double(h[i]);
    }
  return c;
}

TEST(HshProjection, CosineStrataConvergeForLCosNotForL) {
  std::vector<QuadratureNode> q = hemisphere_quadrature(48, 96);
  Function l = lobe(3.0, unit_direction(0.7, 1.0));
  constexpr uint32_t k_n = 6;
  std::printf("RMS coefficient error of one gather (order %u) over 16 seeds, relative to coefficient 0:\n", k_n);
  std::vector<double> rms[2];
  for (bool cosine : {true, false}) {
    Function f = cosine ? Function([l](glm::vec3 w) { return l(w) * double(w.z); }) : l;
    std::vector<double> exact = project(f, k_n, q);
    for (uint32_t m : {8u, 16u, 32u, 64u}) {
      double err2 = 0.0;
      for (uint32_t seed = 0; seed < 16; ++seed) {
        std::vector<double> c = project_from_strata(l, cosine, k_n, m, 4 * m, seed);
        for (size_t i = 0; i < c.size(); ++i) err2 += (c[i] - exact[i]) * (c[i] - exact[i]);
      }
      rms[cosine ? 0 : 1].push_back(std::sqrt(err2 / (16.0 * exact.size())) / exact[0]);
    }
  }
  const uint32_t strata[] = {8, 16, 32, 64};
  for (size_t i = 0; i < 4; ++i)
    std::printf("  %2u x %3u strata: L cos %.5f   L %.5f\n", strata[i], 4 * strata[i], rms[0][i], rms[1][i]);
  // L cos: the error falls like 1 / strata or faster (16x the rays: at least 6x less error).
  for (size_t i = 1; i < 4; ++i) EXPECT_LT(rms[0][i], 0.7 * rms[0][i - 1]);
  EXPECT_LT(rms[0][3] * 6.0, rms[0][0]);
  EXPECT_LT(rms[0][3], 1e-3);
  // L: the horizon ring's 1 / cos leaves it worse at every count (measured 2.1x to 9.8x), and
  // several times worse once the strata are fine.
  for (size_t i = 0; i < 4; ++i) EXPECT_GT(rms[1][i], 1.5 * rms[0][i]);
  for (size_t i = 2; i < 4; ++i) EXPECT_GT(rms[1][i], 4.0 * rms[0][i]);
}

}  // namespace
