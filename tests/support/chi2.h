#pragma once
// Chi-square goodness-of-fit machinery shared by the core (CPU) and GPU tests.
//
// The tests check a sampler against its own pdf function: expected counts come from numerically
// integrating the pdf over each bin, never from a closed form, so a sampler and a pdf that
// disagree are caught even when both look plausible on their own.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace icvk::test {

// Upper-tail probability P(X >= chi2) of a chi-square distribution with `dof` degrees of freedom:
// the regularized upper incomplete gamma function Q(dof/2, chi2/2), by series or continued
// fraction (Numerical Recipes' gser/gcf), in double. Returns 1 for chi2 <= 0, NaN for dof <= 0
// or a NaN argument.
double chi2_upper_tail(double chi2, double dof);

struct Chi2Result {
  double statistic = 0;
  int dof = 0;
  double p_value = 0;
  int pooled_bins = 0;  // input bins merged into the single pooled bin (0: none pooled)
  std::string summary;  // one line: statistic, dof, p-value, pooling
};

// Pearson's chi-square test of observed against expected counts (same length, else
// std::invalid_argument). Bins are visited in increasing order of expected count; bins with
// expected < min_expected are pooled into one bin, and the pool keeps absorbing the next bins
// until its expected count reaches min_expected (as Mitsuba's and Nori's chi2 tests do).
// dof = number of bins after pooling - 1. A bin with expected 0 and observed > 0 is impossible
// under the hypothesis: the statistic is then +inf and the p-value 0. Bins with expected 0 and
// observed 0 are left out. With fewer than two bins left, dof is 0 and the p-value 1.
Chi2Result chi2_test(std::span<const double> observed, std::span<const double> expected,
                     double min_expected = 5.0);

// Hemisphere grid used by the sampling tests: theta_bins bins uniform in cos(theta) over [0, 1],
// phi_bins bins uniform in phi over [0, 2pi). Bin (i, j) has index i * phi_bins + j and covers
//   cos(theta) in [1 - (i+1)/theta_bins, 1 - i/theta_bins]   (i = 0 is the bin at the pole),
//   phi       in [2pi j/phi_bins, 2pi (j+1)/phi_bins).
//
// Expected counts of each bin for `sample_count` samples of a density `pdf` (per unit solid
// angle, on directions with z >= 0): sample_count times the integral of pdf over the bin, by a
// fixed composite 5-point Gauss-Legendre rule in (theta, phi) with sub-intervals of at most
// pi/128 in theta and 2pi/128 in phi (relative error far below 1e-8 for pdfs smooth on the
// sphere). Integrating in theta rather than cos(theta) keeps the direction a smooth function of
// the coordinates at the pole.
std::vector<double> hemisphere_expected_counts(const std::function<double(const glm::dvec3&)>& pdf,
                                               int theta_bins, int phi_bins, double sample_count);

// Bin index of a direction with z >= 0 on the grid above (computed in double after normalizing
// the direction). z = 1 lands in theta bin 0, z = 0 in the last theta bin, phi just below 2pi in
// the last phi bin. Returns -1 for z < 0, a zero-length or a non-finite direction.
int hemisphere_bin(const glm::vec3& dir, int theta_bins, int phi_bins);

}  // namespace icvk::test
