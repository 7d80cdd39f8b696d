// Tests of the chi-square machinery in tests/support/chi2.h. Every sampler test leans on it, so it
// is checked against values it cannot have produced itself: published quantiles, closed forms of
// the incomplete gamma function, and hand-computed pooling.
#include "support/chi2.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace icvk::test {
namespace {

// Published quantiles carry 6-7 significant digits; this covers their rounding.
constexpr double k_table_tolerance = 1e-5;
// Closed forms of Q(a, x) are evaluated to full double precision; the implementation converges
// to 1e-15 relative, and the exp() of a large logarithm costs a few more ulps.
constexpr double k_closed_form_rel_tolerance = 1e-10;
// Wilson-Hilferty's normal approximation is good to ~1e-5 at dof >= 1e4.
constexpr double k_wilson_hilferty_tolerance = 1e-4;
// The expected counts promise 1e-8 relative for smooth pdfs; closed forms show far better.
constexpr double k_quadrature_rel_tolerance = 1e-10;
// p-value thresholds: a correct sample passes with probability 1 - 1e-3; a wrong one is
// rejected far beyond this.
constexpr double k_accept_p = 1e-3;
constexpr double k_reject_p = 1e-6;

// Relative error; an exact 0 (an underflowed tail) only matches an exact 0.
double relative_error(double got, double want) {
  if (want == 0.0) return got == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return std::abs(got - want) / std::abs(want);
}

// Q(n, x) for integer n: exp(-x) * sum_{k<n} x^k / k!, each term in log space.
double poisson_tail(int n, double x) {
  double sum = 0.0;
  for (int k = 0; k < n; ++k) sum += std::exp(k * std::log(x) - x - std::lgamma(k + 1.0));
  return sum;
}

// Wilson-Hilferty: (X/k)^(1/3) is close to normal with mean 1 - 2/(9k) and variance 2/(9k).
double wilson_hilferty_upper_tail(double chi2, double dof) {
  const double v = 2.0 / (9.0 * dof);
  const double z = (std::cbrt(chi2 / dof) - (1.0 - v)) / std::sqrt(v);
  return 0.5 * std::erfc(z / std::numbers::sqrt2);
}

// Published 95%, 99% and 99.9% quantiles (NIST/SEMATECH e-Handbook, table 1.3.6.7.4).
TEST(Chi2UpperTail, MatchesPublishedQuantiles) {
  struct Row { double chi2, dof, p; };
  const Row rows[] = {{3.841459, 1, 0.05}, {6.634897, 1, 0.01}, {5.991465, 2, 0.05}, {11.070498, 5, 0.05},
                      {18.307038, 10, 0.05}, {29.588298, 10, 0.001}, {124.342, 100, 0.05}};
  for (const Row& r : rows)
    EXPECT_NEAR(chi2_upper_tail(r.chi2, r.dof), r.p, k_table_tolerance) << "chi2=" << r.chi2 << " dof=" << r.dof;
}

// dof = 1 is erfc(sqrt(x/2)); even dof is a Poisson tail. These reach both the series and the
// continued-fraction branch and deep tails (down to ~1e-100).
TEST(Chi2UpperTail, MatchesClosedForms) {
  const double xs[] = {1e-3, 0.1, 0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 30.0, 100.0, 300.0, 500.0};
  for (double x : xs) {
    EXPECT_LT(relative_error(chi2_upper_tail(x, 1), std::erfc(std::sqrt(0.5 * x))), k_closed_form_rel_tolerance) << x;
    EXPECT_LT(relative_error(chi2_upper_tail(x, 2), std::exp(-0.5 * x)), k_closed_form_rel_tolerance) << x;
  }
  for (int dof : {4, 10, 50, 200, 1000, 10000}) {
    for (double ratio : {0.2, 0.5, 0.9, 1.0, 1.1, 1.5, 2.0}) {
      const double x = ratio * dof;
      EXPECT_LT(relative_error(chi2_upper_tail(x, dof), poisson_tail(dof / 2, 0.5 * x)), k_closed_form_rel_tolerance)
          << "dof=" << dof << " chi2=" << x;
    }
  }
}

// Large dof (the sampling tests use ~500, GPU tests may use far more): chi2 = dof sits just
// below the median, so the tail is a bit under 0.5; the iteration cap must not cut it short.
TEST(Chi2UpperTail, LargeDof) {
  for (double dof : {1e4, 1e5, 1e6}) {
    for (double ratio : {0.99, 1.0, 1.01}) {
      const double x = ratio * dof;
      EXPECT_NEAR(chi2_upper_tail(x, dof), wilson_hilferty_upper_tail(x, dof), k_wilson_hilferty_tolerance)
          << "dof=" << dof << " chi2=" << x;
    }
    const double at_dof = chi2_upper_tail(dof, dof);
    EXPECT_GT(at_dof, 0.49);
    EXPECT_LT(at_dof, 0.5);
  }
}

// The boundary values and the shape: 1 at zero, decreasing in chi2, increasing in dof.
TEST(Chi2UpperTail, BoundariesAndMonotonicity) {
  EXPECT_EQ(chi2_upper_tail(0.0, 1), 1.0);
  EXPECT_EQ(chi2_upper_tail(0.0, 500), 1.0);
  EXPECT_EQ(chi2_upper_tail(-1.0, 3), 1.0);
  EXPECT_EQ(chi2_upper_tail(std::numeric_limits<double>::infinity(), 3), 0.0);
  EXPECT_TRUE(std::isnan(chi2_upper_tail(1.0, 0)));
  int violations = 0;
  for (double dof : {1.0, 3.0, 17.0, 511.0}) {
    double previous = 1.0;
    for (double x = 0.01; x < 4.0 * dof + 50.0; x *= 1.1) {
      const double p = chi2_upper_tail(x, dof);
      if (p > previous || p < 0.0 || p > chi2_upper_tail(x, dof + 1.0)) {
        ++violations;
        ADD_FAILURE() << "not monotonic at dof=" << dof << " chi2=" << x;
      }
      previous = p;
    }
  }
  EXPECT_EQ(violations, 0);
}

// Counts of n draws from a discrete distribution, by inverse CDF over std::mt19937 (whose output
// sequence the standard fixes, so the test is deterministic everywhere).
std::vector<double> draw_counts(const std::vector<double>& probabilities, int n, uint32_t seed) {
  std::mt19937 gen(seed);
  std::vector<double> cdf(probabilities.size());
  double acc = 0.0;
  for (size_t i = 0; i < probabilities.size(); ++i) cdf[i] = (acc += probabilities[i]);
  std::vector<double> counts(probabilities.size(), 0.0);
  for (int s = 0; s < n; ++s) {
    const double u = static_cast<double>(gen()) / 4294967296.0 * acc;
    size_t i = 0;
    while (i + 1 < cdf.size() && u >= cdf[i]) ++i;
    counts[i] += 1.0;
  }
  return counts;
}

std::vector<double> ramp_probabilities(int bins) {
  std::vector<double> p(static_cast<size_t>(bins));
  for (int i = 0; i < bins; ++i) p[static_cast<size_t>(i)] = (i + 1.0) / (0.5 * bins * (bins + 1.0));
  return p;
}

// The test must accept a sample from the hypothesis and reject a sample from something else.
TEST(Chi2Test, AcceptsRightAndRejectsWrongDistribution) {
  constexpr int bins = 64, n = 200000;
  const std::vector<double> p = ramp_probabilities(bins);
  std::vector<double> expected(p.size());
  for (size_t i = 0; i < p.size(); ++i) expected[i] = n * p[i];

  const Chi2Result right = chi2_test(draw_counts(p, n, 1u), expected);
  std::printf("right distribution: %s\n", right.summary.c_str());
  EXPECT_GE(right.p_value, k_accept_p) << right.summary;
  EXPECT_EQ(right.dof, bins - 1);

  // Uniform instead of the ramp: grossly wrong.
  const Chi2Result uniform = chi2_test(draw_counts(std::vector<double>(bins, 1.0 / bins), n, 2u), expected);
  std::printf("uniform vs ramp:    %s\n", uniform.summary.c_str());
  EXPECT_LT(uniform.p_value, k_reject_p) << uniform.summary;

  // A subtle error: 0.3% of the mass moved between two neighbouring bins (~15% of each).
  std::vector<double> skewed = p;
  skewed[40] -= 0.003;
  skewed[41] += 0.003;
  const Chi2Result subtle = chi2_test(draw_counts(skewed, n, 3u), expected);
  std::printf("0.3%% mass moved:    %s\n", subtle.summary.c_str());
  EXPECT_LT(subtle.p_value, k_reject_p) << subtle.summary;
}

// Observed == expected is a perfect fit.
TEST(Chi2Test, PerfectFit) {
  const std::vector<double> e = {10, 20, 30, 40};
  const Chi2Result r = chi2_test(e, e);
  EXPECT_EQ(r.statistic, 0.0);
  EXPECT_EQ(r.dof, 3);
  EXPECT_EQ(r.p_value, 1.0);
  EXPECT_EQ(r.pooled_bins, 0);
  EXPECT_FALSE(r.summary.empty());
}

// Pooling by hand: sorted expected counts 1, 1, 2, 3 pool to 7 (>= 5) in one bin; 50, 50 stay.
TEST(Chi2Test, PoolsSmallBins) {
  const std::vector<double> expected = {50, 50, 1, 1, 2, 3};
  const std::vector<double> observed = {45, 55, 0, 2, 2, 4};
  const Chi2Result r = chi2_test(observed, expected);
  EXPECT_EQ(r.pooled_bins, 4);
  EXPECT_EQ(r.dof, 2);
  const double want = 25.0 / 50.0 + 25.0 / 50.0 + (8.0 - 7.0) * (8.0 - 7.0) / 7.0;
  EXPECT_DOUBLE_EQ(r.statistic, want);
  EXPECT_DOUBLE_EQ(r.p_value, std::exp(-0.5 * want));  // dof 2: Q = exp(-chi2/2)
}

// A pool still below min_expected absorbs the next (larger) bin.
TEST(Chi2Test, PoolAbsorbsNextBinUntilLargeEnough) {
  const std::vector<double> expected = {10, 2, 10, 10};
  const std::vector<double> observed = {12, 1, 9, 10};
  const Chi2Result r = chi2_test(observed, expected);
  EXPECT_EQ(r.pooled_bins, 2);
  EXPECT_EQ(r.dof, 2);
  // Stable order of the 10s: bin 0 joins the pool (observed 1 + 12 vs expected 2 + 10); bins 2, 3 stay.
  EXPECT_DOUBLE_EQ(r.statistic, 1.0 / 12.0 + 1.0 / 10.0 + 0.0);
}

// A count where the hypothesis says nothing can land is an outright failure; empty impossible
// bins are simply skipped.
TEST(Chi2Test, ImpossibleBinsAndBadInput) {
  const std::vector<double> expected = {0, 50, 50};
  EXPECT_EQ(chi2_test(std::vector<double>{1, 49, 50}, expected).p_value, 0.0);
  const Chi2Result skipped = chi2_test(std::vector<double>{0, 50, 50}, expected);
  EXPECT_EQ(skipped.dof, 1);
  EXPECT_EQ(skipped.p_value, 1.0);
  EXPECT_THROW(chi2_test(std::vector<double>{1, 2}, expected), std::invalid_argument);
  EXPECT_THROW(chi2_test(std::vector<double>{-1, 2, 3}, expected), std::invalid_argument);
}

// Expected counts against closed forms of the bin integrals, for a constant, a rotationally
// symmetric and a non-symmetric pdf (the last is not smooth in cos(theta) at the pole).
TEST(HemisphereExpectedCounts, MatchesClosedFormIntegrals) {
  constexpr int T = 16, P = 32;
  constexpr double n = 1e6;
  const double dphi = 2.0 * std::numbers::pi / P;
  const auto uniform = hemisphere_expected_counts([](const glm::dvec3&) { return 0.5 * std::numbers::inv_pi; }, T, P, n);
  const auto cosine = hemisphere_expected_counts([](const glm::dvec3& d) { return d.z * std::numbers::inv_pi; }, T, P, n);
  const auto tilted = hemisphere_expected_counts(
      [](const glm::dvec3& d) { return (1.0 + d.x) * 0.5 * std::numbers::inv_pi; }, T, P, n);
  ASSERT_EQ(uniform.size(), static_cast<size_t>(T * P));
  double sums[3] = {0, 0, 0};
  for (int i = 0; i < T; ++i) {
    const double u_hi = 1.0 - static_cast<double>(i) / T, u_lo = 1.0 - static_cast<double>(i + 1) / T;
    const double th_lo = std::acos(u_hi), th_hi = std::acos(u_lo);
    // Integral of sin^2(theta) d theta, for the x component.
    const double sin2_integral = (th_hi - th_lo) / 2.0 - (std::sin(2.0 * th_hi) - std::sin(2.0 * th_lo)) / 4.0;
    for (int j = 0; j < P; ++j) {
      const size_t b = static_cast<size_t>(i * P + j);
      const double phi_lo = j * dphi, phi_hi = (j + 1) * dphi;
      const double want_uniform = n / (T * P);
      const double want_cosine = n * (u_hi * u_hi - u_lo * u_lo) / 2.0 * dphi * std::numbers::inv_pi;
      const double want_tilted =
          n * 0.5 * std::numbers::inv_pi * ((u_hi - u_lo) * dphi + (std::sin(phi_hi) - std::sin(phi_lo)) * sin2_integral);
      EXPECT_LT(relative_error(uniform[b], want_uniform), k_quadrature_rel_tolerance) << b;
      EXPECT_LT(relative_error(cosine[b], want_cosine), k_quadrature_rel_tolerance) << b;
      EXPECT_LT(relative_error(tilted[b], want_tilted), k_quadrature_rel_tolerance) << b;
      sums[0] += uniform[b];
      sums[1] += cosine[b];
      sums[2] += tilted[b];
    }
  }
  for (double s : sums) EXPECT_LT(relative_error(s, n), k_quadrature_rel_tolerance);
}

// Bin lookup: the edge cases the samplers hit (pole, horizon, phi just below 2pi) stay in range,
// invalid directions are refused, and every bin's centre maps to that bin.
TEST(HemisphereBin, EdgesAndCentres) {
  constexpr int T = 16, P = 32;
  EXPECT_EQ(hemisphere_bin(glm::vec3(0, 0, 1), T, P), 0);
  EXPECT_EQ(hemisphere_bin(glm::vec3(1, 0, 0), T, P), (T - 1) * P);
  EXPECT_EQ(hemisphere_bin(glm::vec3(1, -1e-30f, 0), T, P), (T - 1) * P + P - 1);
  EXPECT_EQ(hemisphere_bin(glm::vec3(-1, -0.0f, 0), T, P), (T - 1) * P + P / 2);
  EXPECT_EQ(hemisphere_bin(glm::vec3(0, 0, -1e-7f), T, P), -1);
  EXPECT_EQ(hemisphere_bin(glm::vec3(0, 0, 0), T, P), -1);
  EXPECT_EQ(hemisphere_bin(glm::vec3(std::numeric_limits<float>::quiet_NaN(), 0, 1), T, P), -1);
  EXPECT_EQ(hemisphere_bin(glm::vec3(std::numeric_limits<float>::infinity(), 0, 1), T, P), -1);
  for (int i = 0; i < T; ++i) {
    for (int j = 0; j < P; ++j) {
      const double u = 1.0 - (i + 0.5) / T, phi = 2.0 * std::numbers::pi * (j + 0.5) / P;
      const double s = std::sqrt(1.0 - u * u);
      const glm::vec3 d(static_cast<float>(s * std::cos(phi)), static_cast<float>(s * std::sin(phi)),
                        static_cast<float>(u));
      EXPECT_EQ(hemisphere_bin(d, T, P), i * P + j);
    }
  }
}

}  // namespace
}  // namespace icvk::test
