#include "support/chi2.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace icvk::test {
namespace {

constexpr double k_eps = 1e-15;      // relative convergence of series and continued fraction
constexpr double k_fpmin = 1e-300;   // guards the continued fraction against division by zero

// Iteration cap: both expansions need O(sqrt(a)) terms near x ~ a; this leaves a wide margin.
int max_iterations(double a) { return 1000 + static_cast<int>(100.0 * std::sqrt(a)); }

// log of x^a e^-x / Gamma(a), the prefactor of both expansions.
double log_prefactor(double a, double x) { return a * std::log(x) - x - std::lgamma(a); }

// Regularized lower incomplete gamma P(a, x) by its series; converges fast for x < a + 1.
double gamma_p_series(double a, double x) {
  double ap = a;
  double del = 1.0 / a;
  double sum = del;
  const int n_max = max_iterations(a);
  for (int n = 0; n < n_max; ++n) {
    ap += 1.0;
    del *= x / ap;
    sum += del;
    if (std::abs(del) < std::abs(sum) * k_eps) break;
  }
  return sum * std::exp(log_prefactor(a, x));
}

// Regularized upper incomplete gamma Q(a, x) by its continued fraction (modified Lentz);
// converges fast for x >= a + 1.
double gamma_q_continued_fraction(double a, double x) {
  double b = x + 1.0 - a;
  double c = 1.0 / k_fpmin;
  double d = 1.0 / b;
  double h = d;
  const int n_max = max_iterations(a);
  for (int i = 1; i <= n_max; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < k_fpmin) d = k_fpmin;
    c = b + an / c;
    if (std::abs(c) < k_fpmin) c = k_fpmin;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < k_eps) break;
  }
  return std::exp(log_prefactor(a, x)) * h;
}

// 5-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr std::array<double, 5> k_gl_nodes = {-0.9061798459386639928, -0.5384693101056830910, 0.0,
                                              0.5384693101056830910, 0.9061798459386639928};
constexpr std::array<double, 5> k_gl_weights = {0.2369268850561890875, 0.4786286704993664680,
                                                0.5688888888888888889, 0.4786286704993664680,
                                                0.2369268850561890875};

// Largest sub-interval of the composite rule in each coordinate.
constexpr double k_max_theta_step = std::numbers::pi / 128.0;
constexpr double k_max_phi_step = 2.0 * std::numbers::pi / 128.0;

// Integral of f over [lo, hi] by the composite 5-point Gauss-Legendre rule, with sub-intervals
// no wider than max_step.
template <class F>
double integrate(F&& f, double lo, double hi, double max_step) {
  const int pieces = std::max(1, static_cast<int>(std::ceil((hi - lo) / max_step)));
  const double h = (hi - lo) / pieces;
  double total = 0.0;
  for (int p = 0; p < pieces; ++p) {
    const double mid = lo + (p + 0.5) * h;
    double piece = 0.0;
    for (size_t q = 0; q < k_gl_nodes.size(); ++q) piece += k_gl_weights[q] * f(mid + 0.5 * h * k_gl_nodes[q]);
    total += 0.5 * h * piece;
  }
  return total;
}

}  // namespace

double chi2_upper_tail(double chi2, double dof) {
  if (std::isnan(chi2) || std::isnan(dof) || dof <= 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (chi2 <= 0.0) return 1.0;
  if (std::isinf(chi2)) return 0.0;
  const double a = 0.5 * dof;
  const double x = 0.5 * chi2;
  if (x < a + 1.0) return std::clamp(1.0 - gamma_p_series(a, x), 0.0, 1.0);
  return std::clamp(gamma_q_continued_fraction(a, x), 0.0, 1.0);
}

Chi2Result chi2_test(std::span<const double> observed, std::span<const double> expected, double min_expected) {
  if (observed.size() != expected.size()) throw std::invalid_argument("chi2_test: observed and expected differ in length");
  for (size_t i = 0; i < expected.size(); ++i) {
    if (!(observed[i] >= 0.0) || !(expected[i] >= 0.0) || std::isinf(observed[i]) || std::isinf(expected[i]))
      throw std::invalid_argument("chi2_test: counts must be finite and non-negative");
  }

  std::vector<size_t> order(expected.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });

  Chi2Result r;
  int bins = 0;
  int impossible = 0;  // bins with expected 0 and observed > 0
  double pool_observed = 0.0, pool_expected = 0.0;
  for (size_t i : order) {
    const double o = observed[i], e = expected[i];
    if (e == 0.0) {
      if (o > 0.0) ++impossible;
      continue;
    }
    if (e < min_expected || (r.pooled_bins > 0 && pool_expected < min_expected)) {
      pool_observed += o;
      pool_expected += e;
      ++r.pooled_bins;
    } else {
      r.statistic += (o - e) * (o - e) / e;
      ++bins;
    }
  }
  if (r.pooled_bins > 0) {
    r.statistic += (pool_observed - pool_expected) * (pool_observed - pool_expected) / pool_expected;
    ++bins;
  }
  r.dof = std::max(bins - 1, 0);

  char line[256];
  if (impossible > 0) {
    r.statistic = std::numeric_limits<double>::infinity();
    r.p_value = 0.0;
    std::snprintf(line, sizeof line, "chi2 = inf: %d bins with expected count 0 were hit (dof = %d, p = 0)",
                  impossible, r.dof);
  } else {
    r.p_value = r.dof > 0 ? chi2_upper_tail(r.statistic, r.dof) : 1.0;
    std::snprintf(line, sizeof line, "chi2 = %.6g, dof = %d, p = %.6g (%zu bins, %d pooled into 1)", r.statistic,
                  r.dof, r.p_value, expected.size(), r.pooled_bins);
  }
  r.summary = line;
  return r;
}

std::vector<double> hemisphere_expected_counts(const std::function<double(const glm::dvec3&)>& pdf, int theta_bins,
                                               int phi_bins, double sample_count) {
  if (theta_bins <= 0 || phi_bins <= 0) throw std::invalid_argument("hemisphere_expected_counts: bin counts must be positive");
  std::vector<double> counts(static_cast<size_t>(theta_bins) * static_cast<size_t>(phi_bins));
  const double dphi = 2.0 * std::numbers::pi / phi_bins;
  for (int i = 0; i < theta_bins; ++i) {
    // cos(theta) in [1 - (i+1)/T, 1 - i/T]  <=>  theta in [acos(1 - i/T), acos(1 - (i+1)/T)].
    const double theta_lo = std::acos(1.0 - static_cast<double>(i) / theta_bins);
    const double theta_hi = std::acos(std::max(0.0, 1.0 - static_cast<double>(i + 1) / theta_bins));
    for (int j = 0; j < phi_bins; ++j) {
      const double phi_lo = j * dphi, phi_hi = (j + 1) * dphi;
      const double integral = integrate(
          [&](double theta) {
            const double st = std::sin(theta), ct = std::cos(theta);
            return st * integrate(
                            [&](double phi) { return pdf(glm::dvec3(st * std::cos(phi), st * std::sin(phi), ct)); },
                            phi_lo, phi_hi, k_max_phi_step);
          },
          theta_lo, theta_hi, k_max_theta_step);
      counts[static_cast<size_t>(i) * static_cast<size_t>(phi_bins) + static_cast<size_t>(j)] = sample_count * integral;
    }
  }
  return counts;
}

int hemisphere_bin(const glm::vec3& dir, int theta_bins, int phi_bins) {
  const double x = dir.x, y = dir.y, z = dir.z;
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || z < 0.0) return -1;
  const double len = std::hypot(x, y, z);
  if (!(len > 0.0)) return -1;
  const double cos_theta = std::min(1.0, z / len);
  const int i = std::clamp(static_cast<int>(std::floor((1.0 - cos_theta) * theta_bins)), 0, theta_bins - 1);
  double phi = std::atan2(y, x);
  if (phi < 0.0) phi += 2.0 * std::numbers::pi;
  const int j = std::clamp(static_cast<int>(std::floor(phi / (2.0 * std::numbers::pi) * phi_bins)), 0, phi_bins - 1);
  return i * phi_bins + j;
}

}  // namespace icvk::test
