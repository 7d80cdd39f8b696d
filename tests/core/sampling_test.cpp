// Cosine-weighted hemisphere sampling (shaders/shared/sampling.h): geometry of each stratum, the
// pdf's normalization, chi-square fit of the samples to the pdf function (with a negative control
// showing the test can fail), and the stratified irradiance estimator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <numbers>
#include <vector>

#include "shared/rng.h"
#include "shared/sampling.h"
#include "support/chi2.h"

namespace {
using namespace icvk::gpu;
using icvk::test::Chi2Result;

// Stratification used by the irradiance-gradient code.
constexpr uint32_t k_m = 16;
constexpr uint32_t k_n = 32;

// Directions are unit vectors up to float rounding of sqrt and cos_sin_turns (2.4e-7).
constexpr double k_unit_length_tolerance = 1e-6;
// Slack on a stratum's cell boundaries, in sin^2(theta) and in radians of phi.
constexpr double k_cell_slack = 1e-6;
// The pdf integrates to 1 up to float rounding of the pdf itself.
constexpr double k_pdf_integral_tolerance = 1e-6;
// A correct sampler passes a chi-square test at this level 999 times in 1000.
constexpr double k_fit_min_p = 1e-3;
// The negative control must be rejected far below any level a correct sampler reaches.
constexpr double k_negative_control_max_p = 1e-6;
// The stratified estimator of a constant radiance is exact up to float summation: the standard
// bound for summing k_m*k_n terms plus the two roundings of the final product.
constexpr double k_constant_radiance_rel_tolerance = (k_m * k_n + 2) * 5.9604644775390625e-8;
// Stratified estimate of the irradiance of L = cos(theta) with 32 x 32 strata (RMS over sets).
constexpr double k_cosine_radiance_rel_tolerance = 1e-3;
constexpr uint32_t k_estimator_sets = 256;
// Error reduction from 16x16 to 32x32 strata; independent sampling would give 2, measured ~3.9.
constexpr double k_min_convergence_ratio = 3.0;

// Chi-square grid: uniform in cos(theta) and phi (not aligned with the strata, which are uniform
// in sin^2(theta)).
constexpr int k_theta_bins = 16;
constexpr int k_phi_bins = 32;
constexpr int k_fit_samples = 1000000;

// Keys of the sampling tests: stream, dimension and seed fixed, sample index varying.
constexpr uint32_t k_stream = 11u;
constexpr uint32_t k_dimension = 4u;
constexpr uint32_t k_seed = 2024u;

double length(vec3 d) { return std::sqrt(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z); }

// Angle phi of a direction, in [0, 2pi).
double azimuth(vec3 d) {
  double phi = std::atan2(double(d.y), double(d.x));
  return phi < 0.0 ? phi + 2.0 * std::numbers::pi : phi;
}

// Signed angle from `start` to `a`, wrapped into [-pi, pi], so that a cell starting at phi = 0
// also accepts a direction whose azimuth rounds to just below 2pi.
double angle_past(double a, double start) { return std::remainder(a - start, 2.0 * std::numbers::pi); }

// Every stratum's samples stay in its cell: sin^2(theta) in [j/M, (j+1)/M], phi in
// [2pi k/N, 2pi (k+1)/N]; that is what makes the cells' projected solid angles equal (1/MN).
// Jitters include the extremes 0 and the largest float below 1.
TEST(SampleCosineStratum, SamplesStayInTheirCells) {
  const float top = 1.0f - 5.9604644775390625e-8f;
  const vec2 corner_jitters[] = {vec2(0.0f, 0.0f), vec2(top, top), vec2(0.0f, top), vec2(top, 0.0f), vec2(0.5f, 0.5f)};
  double worst_length = 0.0, worst_sin2 = 0.0, worst_phi = 0.0;
  int checked = 0;
  for (uint32_t j = 0; j < k_m; ++j) {
    for (uint32_t k = 0; k < k_n; ++k) {
      std::vector<vec2> jitters(std::begin(corner_jitters), std::end(corner_jitters));
      for (uint32_t s = 0; s < 64; ++s) jitters.push_back(rng_2d(j * k_n + k, k_dimension, s, k_seed));
      for (vec2 xi : jitters) {
        const vec3 d = sample_cosine_stratum(j, k, k_m, k_n, xi);
        const double len = length(d);
        worst_length = std::max(worst_length, std::abs(len - 1.0));
        EXPECT_GE(d.z, 0.0f);
        const double sin2 = (double(d.x) * d.x + double(d.y) * d.y) / (len * len);
        const double lo = double(j) / k_m, hi = double(j + 1) / k_m;
        worst_sin2 = std::max({worst_sin2, lo - sin2, sin2 - hi});
        // phi is undefined at the pole (j = 0 with zero elevation jitter).
        if (sin2 > 1e-12) {
          const double width = 2.0 * std::numbers::pi / k_n;
          const double past = angle_past(azimuth(d), width * k);
          worst_phi = std::max({worst_phi, -past, past - width});
        }
        ++checked;
      }
    }
  }
  std::printf("%d stratum samples: max |len-1| = %.3g, max sin^2 outside cell = %.3g, max phi outside cell = %.3g\n",
              checked, worst_length, std::max(worst_sin2, 0.0), std::max(worst_phi, 0.0));
  EXPECT_LE(worst_length, k_unit_length_tolerance);
  EXPECT_LE(worst_sin2, k_cell_slack);
  EXPECT_LE(worst_phi, k_cell_slack);
}

// The unstratified sampler is the single-cell stratification, and also gives unit directions in
// the upper hemisphere.
TEST(SampleCosineHemisphere, UnitDirectionsInUpperHemisphere) {
  double worst_length = 0.0;
  for (uint32_t i = 0; i < 100000; ++i) {
    const vec2 xi = rng_2d(k_stream, k_dimension, i, k_seed);
    const vec3 d = sample_cosine_hemisphere(xi);
    ASSERT_EQ(d, sample_cosine_stratum(0u, 0u, 1u, 1u, xi));
    ASSERT_GE(d.z, 0.0f);
    worst_length = std::max(worst_length, std::abs(length(d) - 1.0));
  }
  std::printf("unstratified samples: max |len-1| = %.3g\n", worst_length);
  EXPECT_LE(worst_length, k_unit_length_tolerance);
}

// The density integrates to 1 over the hemisphere and is 0 below it: composite Simpson in theta
// of pdf(cos theta) sin theta, times 2pi (the pdf does not depend on phi).
TEST(CosineHemispherePdf, IntegratesToOne) {
  constexpr int intervals = 20000;  // even
  const double h = 0.5 * std::numbers::pi / intervals;
  double sum = 0.0;
  for (int i = 0; i <= intervals; ++i) {
    const double theta = i * h;
    const double f = double(cosine_hemisphere_pdf(static_cast<float>(std::cos(theta)))) * std::sin(theta);
    sum += f * (i == 0 || i == intervals ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0));
  }
  const double integral = 2.0 * std::numbers::pi * sum * h / 3.0;
  std::printf("integral of cosine_hemisphere_pdf over the hemisphere = %.9f\n", integral);
  EXPECT_NEAR(integral, 1.0, k_pdf_integral_tolerance);
  EXPECT_EQ(cosine_hemisphere_pdf(0.0f), 0.0f);
  EXPECT_EQ(cosine_hemisphere_pdf(-0.5f), 0.0f);
  EXPECT_FLOAT_EQ(cosine_hemisphere_pdf(1.0f), 1.0f / std::numbers::pi_v<float>);
}

// Counts of directions per hemisphere_bin; a direction outside the hemisphere fails the test.
std::vector<double> bin_counts(const std::vector<vec3>& dirs) {
  std::vector<double> counts(k_theta_bins * k_phi_bins, 0.0);
  for (vec3 d : dirs) {
    const int b = icvk::test::hemisphere_bin(d, k_theta_bins, k_phi_bins);
    EXPECT_GE(b, 0) << "direction below the hemisphere";
    if (b >= 0) counts[static_cast<size_t>(b)] += 1.0;
  }
  return counts;
}

// Chi-square fit of directions to cosine_hemisphere_pdf, expected counts integrated from the
// pdf function itself.
Chi2Result fit_to_cosine_pdf(const std::vector<vec3>& dirs) {
  const auto pdf = [](const glm::dvec3& d) { return double(cosine_hemisphere_pdf(static_cast<float>(d.z))); };
  const std::vector<double> expected =
      icvk::test::hemisphere_expected_counts(pdf, k_theta_bins, k_phi_bins, static_cast<double>(dirs.size()));
  return icvk::test::chi2_test(bin_counts(dirs), expected);
}

// The sampler draws from the density it claims: 1e6 iid samples.
TEST(SampleCosineHemisphere, ChiSquareFitToPdf) {
  std::vector<vec3> dirs;
  for (uint32_t i = 0; i < k_fit_samples; ++i) dirs.push_back(sample_cosine_hemisphere(rng_2d(k_stream, k_dimension, i, k_seed)));
  const Chi2Result r = fit_to_cosine_pdf(dirs);
  std::printf("iid cosine samples vs cosine pdf (%dx%d bins): %s\n", k_theta_bins, k_phi_bins, r.summary.c_str());
  EXPECT_GE(r.p_value, k_fit_min_p) << r.summary;
}

// Full stratified sets (every cell once per set) have the same density.
TEST(SampleCosineStratum, StratifiedSetsFitPdf) {
  const uint32_t sets = k_fit_samples / (k_m * k_n) + 1;
  std::vector<vec3> dirs;
  for (uint32_t s = 0; s < sets; ++s)
    for (uint32_t j = 0; j < k_m; ++j)
      for (uint32_t k = 0; k < k_n; ++k)
        dirs.push_back(sample_cosine_stratum(j, k, k_m, k_n, rng_2d(j * k_n + k, k_dimension, s, k_seed)));
  const Chi2Result r = fit_to_cosine_pdf(dirs);
  std::printf("%u stratified %ux%u sets vs cosine pdf: %s\n", sets, k_m, k_n, r.summary.c_str());
  EXPECT_GE(r.p_value, k_fit_min_p) << r.summary;
}

// Negative control: uniform-hemisphere directions (cos theta uniform) tested against the cosine
// pdf with the same machinery must be rejected, so the fits above are shown able to fail.
TEST(SampleCosineHemisphere, ChiSquareRejectsUniformHemisphere) {
  std::vector<vec3> dirs;
  for (uint32_t i = 0; i < k_fit_samples; ++i) {
    const vec2 xi = rng_2d(k_stream, k_dimension, i, k_seed);
    const float z = xi.x, s = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const vec2 cs = cos_sin_turns(xi.y);
    dirs.push_back(vec3(cs.x * s, cs.y * s, z));
  }
  const Chi2Result r = fit_to_cosine_pdf(dirs);
  std::printf("negative control, uniform samples vs cosine pdf: %s\n", r.summary.c_str());
  EXPECT_LT(r.p_value, k_negative_control_max_p) << r.summary;
}

// Stratified irradiance estimate E = pi/(MN) * sum over cells of L(w_jk) (the cosine and the
// pdf cancel), in float as a kernel would sum it.
template <class Radiance>
double stratified_irradiance(uint32_t m, uint32_t n, uint32_t set, Radiance radiance) {
  float sum = 0.0f;
  for (uint32_t j = 0; j < m; ++j)
    for (uint32_t k = 0; k < n; ++k)
      sum += radiance(sample_cosine_stratum(j, k, m, n, rng_2d(j * n + k, k_dimension, set, k_seed)));
  return double(k_pi / float(m * n) * sum);
}

// A constant radiance L gives irradiance pi L whatever the directions: the weights pi/(MN) of
// the cells sum to pi.
TEST(StratifiedEstimator, ConstantRadianceIsExact) {
  for (float radiance : {1.0f, 0.37f, 12.5f}) {
    const double e = stratified_irradiance(k_m, k_n, 0u, [&](vec3) { return radiance; });
    const double rel = std::abs(e - std::numbers::pi * radiance) / (std::numbers::pi * radiance);
    std::printf("constant radiance %g: stratified irradiance relative error %.3g\n", double(radiance), rel);
    EXPECT_LE(rel, k_constant_radiance_rel_tolerance);
  }
}

// L(w) = cos(theta) has irradiance = integral of cos^2 = 2pi/3. With 32 x 32 strata the estimate
// is within 1e-3: measured as the RMS relative error over k_estimator_sets jittered sets (one set's
// error is a random variable, ~5e-4 RMS, so a bound on the worst of many sets would be a bound
// on luck) and for the cell midpoints. Stratification must also converge faster than
// independent sampling: 4x the strata cut the RMS error by more than k_min_convergence_ratio
// (independent samples would give 2).
TEST(StratifiedEstimator, CosineRadianceConverges) {
  const double exact = 2.0 * std::numbers::pi / 3.0;
  const auto rms_error = [&](uint32_t side) {
    double sum_sq = 0.0;
    for (uint32_t set = 0; set < k_estimator_sets; ++set) {
      const double rel = (stratified_irradiance(side, side, set, [](vec3 d) { return d.z; }) - exact) / exact;
      sum_sq += rel * rel;
    }
    return std::sqrt(sum_sq / k_estimator_sets);
  };
  const double rms16 = rms_error(16), rms32 = rms_error(32);
  float midpoint_sum = 0.0f;
  for (uint32_t j = 0; j < 32; ++j)
    for (uint32_t k = 0; k < 32; ++k) midpoint_sum += sample_cosine_stratum(j, k, 32u, 32u, vec2(0.5f, 0.5f)).z;
  const double midpoint = std::abs(double(k_pi / 1024.0f * midpoint_sum) - exact) / exact;
  std::printf("L = cos(theta), estimate of 2pi/3: RMS relative error %.3g (16x16), %.3g (32x32) over %u sets; "
              "32x32 midpoints %.3g\n", rms16, rms32, k_estimator_sets, midpoint);
  EXPECT_LT(rms32, k_cosine_radiance_rel_tolerance);
  EXPECT_LT(midpoint, k_cosine_radiance_rel_tolerance);
  EXPECT_GT(rms16 / rms32, k_min_convergence_ratio);
}

// The largest jitter rng_unit_float can return must not round the top stratum onto the
// horizon: a zero-pdf sample would divide by zero in every estimator that uses it.
TEST(CosineSampling, TopStratumStaysAboveTheHorizon) {
  const float max_jitter = rng_unit_float(0xFFFFFFFFu);
  for (uint32_t m : {1u, 2u, 3u, 16u, 32u, 1024u, 4096u}) {
    vec3 d = sample_cosine_stratum(m - 1u, 0u, m, 4u, vec2(max_jitter, max_jitter));
    EXPECT_GT(d.z, 0.0f) << "M = " << m;
    EXPECT_GT(cosine_hemisphere_pdf(d.z), 0.0f) << "M = " << m;
    vec3 top = sample_cosine_stratum(0u, 0u, m, 4u, vec2(0.0f, 0.0f));
    EXPECT_EQ(top.z, 1.0f) << "M = " << m << ": zero jitter in stratum 0 is the pole";
  }
}

}  // namespace
