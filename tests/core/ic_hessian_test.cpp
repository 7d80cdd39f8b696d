// The per-edge irradiance derivatives of shaders/shared/ic_hessian.h (issue #6 groundwork), in
// float as the shader runs them, against double-precision truths computed independently here:
//   E      Lambert's formula, E = (L/2) sum_i beta_i (n . normalize(a_i x b_i)), beta_i from atan2
//          of the unit vectors (not the header's I1 = theta/|c| edge form);
//   grad E central differences of that E in x, step 1e-4 d (d: the nearest vertex's distance);
//   H      second central differences of that E, step 2e-4 d (truncation and rounding ~1e-8);
//   I1..K3 composite Simpson quadrature of int_0^1 t^m / |r_a + t e|^(2n) dt, 4000 intervals.
// Configurations: fixed triangles (axis-aligned, tilted normals, close and large) and 200 seeded
// random ones: receiver anywhere, normal anywhere, triangle entirely above the tangent plane (every
// vertex at least 0.1 rad above it) and no edge within 0.05 rad of a line through x, so E is
// smooth there. Errors are relative to a scale that cannot vanish: max(|truth|, E/d) for the
// gradient, max(|truth|_F, E/d^2) for the Hessian. The truths are evaluated at the float-rounded
// inputs the header gets, so the errors are its float arithmetic's. Every test prints its measured
// errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "shared/ic_hessian.h"

namespace {
using glm::dmat3;
using glm::dvec3;
using icvk::gpu::IcEdgeIntegrals;
using icvk::gpu::IcEigen2;
using icvk::gpu::IcHessianAxes;
using icvk::gpu::IcHessianSums;

// Tolerances (measured values when they were set are in the comments; every test prints its own).
constexpr double k_e_rel_tolerance = 1e-4;          // E, float vs double Lambert (measured 1.6e-5)
constexpr double k_e_terms_rel_tolerance = 1e-5;    // the same error over sum |edge terms| (measured 7.5e-7)
constexpr double k_grad_rel_tolerance = 1e-4;       // grad E vs central differences (measured 3.7e-5)
constexpr double k_hess_rel_tolerance = 1e-4;       // H vs second differences (measured 3.0e-5)
constexpr double k_integral_rel_tolerance = 1e-4;   // I1..K3 vs quadrature, theta >= 0.2 (measured <= 3.2e-5, K3)
constexpr double k_integral_small_angle_rel_tolerance = 1e-2;  // 0.05 <= theta < 0.2 (measured <= 2.6e-3, K3)
constexpr double k_shared_edge_rel_tolerance = 1e-5;  // edge-once vs per-triangle sums (measured 1.3e-7)
constexpr double k_eigen_tolerance = 1e-6;          // orthonormality, reconstruction / |H| (measured 1.6e-7)

struct Triangle {
  std::array<dvec3, 3> p;
};

struct Config {
  dvec3 x;
  dvec3 n;
  Triangle tri;
  double l;
};

glm::vec3 to_f(const dvec3& v) { return glm::vec3(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)); }
dvec3 to_d(const glm::vec3& v) { return dvec3(v.x, v.y, v.z); }
dmat3 to_d(const glm::mat3& m) { return dmat3(to_d(m[0]), to_d(m[1]), to_d(m[2])); }

// Lambert's formula, signed (positive for a triangle counter-clockwise about n).
double lambert(const Triangle& t, const dvec3& x, const dvec3& n, double l) {
  double sum = 0.0;
  for (size_t i = 0; i < 3; ++i) {
    const dvec3 a = glm::normalize(t.p[i] - x);
    const dvec3 b = glm::normalize(t.p[(i + 1) % 3] - x);
    const dvec3 c = glm::cross(a, b);
    const double beta = std::atan2(glm::length(c), glm::dot(a, b));
    sum += beta * glm::dot(n, glm::normalize(c));
  }
  return 0.5 * l * sum;
}

double min_distance(const Config& c) {
  double d = 1e300;
  for (const dvec3& p : c.tri.p) d = std::min(d, glm::length(p - c.x));
  return d;
}

dvec3 fd_gradient(const Config& c) {
  const double h = 1e-4 * min_distance(c);
  dvec3 g(0.0);
  for (int i = 0; i < 3; ++i) {
    dvec3 dx(0.0);
    dx[i] = h;
    g[i] = (lambert(c.tri, c.x + dx, c.n, c.l) - lambert(c.tri, c.x - dx, c.n, c.l)) / (2.0 * h);
  }
  return g;
}

dmat3 fd_hessian(const Config& c) {
  const double h = 2e-4 * min_distance(c);
  auto e = [&](const dvec3& dx) { return lambert(c.tri, c.x + dx, c.n, c.l); };
  dmat3 m(0.0);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      dvec3 di(0.0), dj(0.0);
      di[i] = h;
      dj[j] = h;
      m[j][i] = (e(di + dj) - e(di - dj) - e(-di + dj) + e(-di - dj)) / (4.0 * h * h);
    }
  }
  return m;
}

double frob(const dmat3& m) {
  double s = 0.0;
  for (int i = 0; i < 3; ++i) s += glm::dot(m[i], m[i]);
  return std::sqrt(s);
}

IcHessianSums run_header(const Config& c) {
  return icvk::gpu::ic_hessian_triangle(to_f(c.x), to_f(c.n), to_f(c.tri.p[0]), to_f(c.tri.p[1]), to_f(c.tri.p[2]),
                                        static_cast<float>(c.l));
}

double elevation_sin(const dvec3& p, const Config& c) { return glm::dot(p - c.x, c.n) / glm::length(p - c.x); }

// Smooth and in the formula's domain: every vertex >= 0.1 rad above the tangent plane (so the
// whole triangle is), every edge >= 0.05 rad away from a line through x.
bool acceptable(const Config& c) {
  for (size_t i = 0; i < 3; ++i) {
    if (elevation_sin(c.tri.p[i], c) < std::sin(0.1)) return false;
    const dvec3 ra = c.tri.p[i] - c.x;
    const dvec3 rb = c.tri.p[(i + 1) % 3] - c.x;
    if (glm::length(glm::cross(ra, rb)) < std::sin(0.05) * glm::length(ra) * glm::length(rb)) return false;
  }
  // Not seen edge-on (E would be a small difference of large edge terms): x >= 0.1 rad off the
  // triangle's plane, seen from its centroid.
  const dvec3 nt = glm::normalize(glm::cross(c.tri.p[1] - c.tri.p[0], c.tri.p[2] - c.tri.p[0]));
  const dvec3 centroid = (c.tri.p[0] + c.tri.p[1] + c.tri.p[2]) / 3.0;
  return std::abs(glm::dot(nt, glm::normalize(c.x - centroid))) >= std::sin(0.1);
}

void orient(Config& c) {
  if (lambert(c.tri, c.x, c.n, 1.0) < 0.0) std::swap(c.tri.p[1], c.tri.p[2]);
}

std::vector<Config> configs() {
  std::vector<Config> out;
  auto add = [&](Config c) {
    c.n = glm::normalize(c.n);
    orient(c);
    EXPECT_TRUE(acceptable(c));
    out.push_back(c);
  };
  // Fixed cases: above the origin, tilted normals, a large close triangle, off to the side.
  add({dvec3(0.0), dvec3(0, 0, 1), {{dvec3(0, 0, 1), dvec3(1, 0, 1), dvec3(0, 1, 1)}}, 1.0});
  add({dvec3(0.0), dvec3(0.3, -0.2, 1), {{dvec3(-0.5, -0.5, 1), dvec3(1, -0.3, 1.2), dvec3(0.1, 0.8, 0.9)}}, 2.0});
  add({dvec3(0.2, 0.1, 0.0), dvec3(0, 0, 1), {{dvec3(-3, -3, 0.5), dvec3(3, -3, 0.5), dvec3(0, 4, 0.5)}}, 1.0});
  add({dvec3(0.0), dvec3(-0.5, 0.4, 1), {{dvec3(-2, 1, 1), dvec3(-1.5, 2, 1.5), dvec3(-2.5, 1.5, 2)}}, 0.5});
  add({dvec3(1, 2, 3), dvec3(1, 0, 0), {{dvec3(2, 2, 3), dvec3(2.5, 3, 3.5), dvec3(2.2, 1.5, 4)}}, 1.0});
  // Seeded random cases.
  std::mt19937 rng(20120601u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int tries = 0;
  while (out.size() < 205 && tries++ < 100000) {
    Config c;
    c.x = dvec3(u(rng), u(rng), u(rng));
    dvec3 n(u(rng), u(rng), u(rng));
    if (glm::length(n) < 0.1) continue;
    c.n = glm::normalize(n);
    dvec3 dir(u(rng), u(rng), u(rng));
    if (glm::length(dir) < 0.1) continue;
    dir = glm::normalize(dir);
    if (glm::dot(dir, c.n) < 0.2) continue;
    const double dist = 0.5 + 2.5 * u01(rng);
    const dvec3 centre = c.x + dist * dir;
    const double size = (0.1 + 0.7 * u01(rng)) * dist;
    for (dvec3& p : c.tri.p) p = centre + size * dvec3(u(rng), u(rng), u(rng));
    c.l = 0.2 + 2.0 * u01(rng);
    orient(c);
    if (!acceptable(c)) continue;
    out.push_back(c);
  }
  // The truths see the float-rounded inputs the header sees, so only its arithmetic is measured.
  for (Config& c : out) {
    c.x = to_d(to_f(c.x));
    c.n = to_d(to_f(c.n));
    for (dvec3& p : c.tri.p) p = to_d(to_f(p));
  }
  EXPECT_EQ(out.size(), 205u);
  return out;
}

// Lambert's edge terms summed in magnitude: the scale float rounding works on (>= E).
double lambert_magnitude(const Triangle& t, const dvec3& x, const dvec3& n, double l) {
  double sum = 0.0;
  for (size_t i = 0; i < 3; ++i) {
    const dvec3 a = glm::normalize(t.p[i] - x);
    const dvec3 b = glm::normalize(t.p[(i + 1) % 3] - x);
    const dvec3 c = glm::cross(a, b);
    sum += std::abs(std::atan2(glm::length(c), glm::dot(a, b)) * glm::dot(n, glm::normalize(c)));
  }
  return 0.5 * l * sum;
}

TEST(IcHessian, IrradianceMatchesLambert) {
  double worst = 0.0;
  double worst_terms = 0.0;
  for (const Config& c : configs()) {
    const double truth = lambert(c.tri, c.x, c.n, c.l);
    ASSERT_GT(truth, 0.0);
    const double err = std::abs(static_cast<double>(run_header(c).e) - truth);
    worst = std::max(worst, err / truth);
    worst_terms = std::max(worst_terms, err / lambert_magnitude(c.tri, c.x, c.n, c.l));
  }
  std::printf("E: worst error relative to E %.3g (tolerance %.3g), to the edge terms' magnitudes %.3g (tolerance %.3g)\n",
              worst, k_e_rel_tolerance, worst_terms, k_e_terms_rel_tolerance);
  RecordProperty("e_rel_error", std::to_string(worst));
  EXPECT_LT(worst, k_e_rel_tolerance);
  EXPECT_LT(worst_terms, k_e_terms_rel_tolerance);
}

TEST(IcHessian, GradientMatchesFiniteDifferences) {
  double worst = 0.0;
  for (const Config& c : configs()) {
    const dvec3 truth = fd_gradient(c);
    const double scale = std::max(glm::length(truth), lambert(c.tri, c.x, c.n, c.l) / min_distance(c));
    const double err = glm::length(to_d(run_header(c).grad) - truth) / scale;
    worst = std::max(worst, err);
  }
  std::printf("grad E: worst relative error %.3g (tolerance %.3g)\n", worst, k_grad_rel_tolerance);
  RecordProperty("grad_rel_error", std::to_string(worst));
  EXPECT_LT(worst, k_grad_rel_tolerance);
}

TEST(IcHessian, HessianMatchesFiniteDifferences) {
  double worst = 0.0;
  double worst_negated = 1e300;  // REFERENCE.md a.6's -(1/pi) sign, to show the test can tell
  for (const Config& c : configs()) {
    const dmat3 truth = fd_hessian(c);
    const double d = min_distance(c);
    const double scale = std::max(frob(truth), lambert(c.tri, c.x, c.n, c.l) / (d * d));
    const dmat3 h = to_d(run_header(c).hess);
    worst = std::max(worst, frob(h - truth) / scale);
    worst_negated = std::min(worst_negated, frob(-h - truth) / scale);
  }
  std::printf("H: worst relative error %.3g (tolerance %.3g); with the opposite sign the best is %.3g\n", worst,
              k_hess_rel_tolerance, worst_negated);
  RecordProperty("hessian_rel_error", std::to_string(worst));
  EXPECT_LT(worst, k_hess_rel_tolerance);
  EXPECT_GT(worst_negated, 0.5);
}

// Composite Simpson of t^m / Q(t)^n over [0, 1].
double quad(const dvec3& ra, const dvec3& e, int m, int n) {
  const int k = 4000;
  double s = 0.0;
  for (int i = 0; i <= k; ++i) {
    const double t = static_cast<double>(i) / k;
    const dvec3 r = ra + t * e;
    const double f = std::pow(t, m) / std::pow(glm::dot(r, r), n);
    s += f * (i == 0 || i == k ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0));
  }
  return s / (3.0 * k);
}

// The recurrences divide by |c|^2 (header comment), so the float error grows as the edge's
// subtended angle theta shrinks: reported and bounded separately below and above 0.2 rad.
TEST(IcHessian, EdgeIntegralsMatchQuadrature) {
  std::array<std::array<double, 6>, 2> worst{};
  std::array<int, 2> count{};
  for (const Config& c : configs()) {
    for (size_t i = 0; i < 3; ++i) {
      const glm::vec3 ra = to_f(c.tri.p[i] - c.x);
      const glm::vec3 rb = to_f(c.tri.p[(i + 1) % 3] - c.x);
      const IcEdgeIntegrals k = icvk::gpu::ic_edge_integrals(ra, rb);
      const dvec3 rad = to_d(ra);
      const dvec3 e = to_d(rb) - rad;
      const double theta = std::atan2(glm::length(glm::cross(rad, to_d(rb))), glm::dot(rad, to_d(rb)));
      const size_t bucket = theta < 0.2 ? 0 : 1;
      ++count[bucket];
      const std::array<double, 6> got = {k.i1, k.i2, k.j2, k.i3, k.j3, k.k3};
      const std::array<double, 6> truth = {quad(rad, e, 0, 1), quad(rad, e, 0, 2), quad(rad, e, 1, 2),
                                           quad(rad, e, 0, 3), quad(rad, e, 1, 3), quad(rad, e, 2, 3)};
      for (size_t j = 0; j < 6; ++j) {
        worst[bucket][j] = std::max(worst[bucket][j], std::abs(got[j] - truth[j]) / truth[j]);
      }
    }
  }
  const char* names[6] = {"I1", "I2", "J2", "I3", "J3", "K3"};
  const double tolerance[2] = {k_integral_small_angle_rel_tolerance, k_integral_rel_tolerance};
  const char* label[2] = {"0.05 <= theta < 0.2", "theta >= 0.2"};
  for (size_t b = 0; b < 2; ++b) {
    EXPECT_GT(count[b], 20) << label[b];
    for (size_t j = 0; j < 6; ++j) {
      std::printf("%s, %d edges, %s: worst relative error %.3g (tolerance %.3g)\n", label[b], count[b], names[j],
                  worst[b][j], tolerance[b]);
      EXPECT_LT(worst[b][j], tolerance[b]) << names[j] << " " << label[b];
    }
  }
}

double rel_diff(const IcHessianSums& a, const IcHessianSums& b) {
  const double de = std::abs(static_cast<double>(a.e - b.e)) / std::abs(static_cast<double>(b.e));
  const double dg = glm::length(to_d(a.grad - b.grad)) / glm::length(to_d(b.grad));
  const double dh = frob(to_d(a.hess) - to_d(b.hess)) / frob(to_d(b.hess));
  return std::max(de, std::max(dg, dh));
}

IcHessianSums add(const IcHessianSums& a, const IcHessianSums& b) {
  IcHessianSums s;
  s.e = a.e + b.e;
  s.grad = a.grad + b.grad;
  s.hess = a.hess + b.hess;
  return s;
}

// A quad p0 p1 p2 p3 split along p0 p2 into T = (p0 p1 p2), radiance l1, and T' = (p0 p2 p3), l2:
// edge p2 -> p0 in T is p0 -> p2 in T', so adding it once with (l1 - l2)/2 (as p2 -> p0) and the
// four outer edges with their own triangle's l/2 gives the two triangles' sum; with l1 = l2 the
// polygon formula over the quad's four edges.
TEST(IcHessian, SharedEdgeOnceEqualsTrianglesSummed) {
  using namespace icvk::gpu;
  const vec3 x(0.1f, -0.2f, 0.0f);
  const vec3 n = normalize(vec3(0.2f, 0.1f, 1.0f));
  const vec3 p[4] = {vec3(-0.6f, -0.5f, 1.0f), vec3(0.7f, -0.4f, 1.1f), vec3(0.6f, 0.8f, 0.9f), vec3(-0.5f, 0.6f, 1.2f)};
  const float l1 = 1.5f;
  const float l2 = 0.4f;
  const IcHessianSums separate = add(ic_hessian_triangle(x, n, p[0], p[1], p[2], l1), ic_hessian_triangle(x, n, p[0], p[2], p[3], l2));
  IcHessianSums once = ic_hessian_empty();
  ic_hessian_add_edge(once, p[0] - x, p[1] - x, n, 0.5f * l1);
  ic_hessian_add_edge(once, p[1] - x, p[2] - x, n, 0.5f * l1);
  ic_hessian_add_edge(once, p[2] - x, p[3] - x, n, 0.5f * l2);
  ic_hessian_add_edge(once, p[3] - x, p[0] - x, n, 0.5f * l2);
  ic_hessian_add_edge(once, p[2] - x, p[0] - x, n, 0.5f * (l1 - l2));
  const double err_shared = rel_diff(once, separate);
  // Equal radiance: the quad's four edges alone.
  const IcHessianSums both = add(ic_hessian_triangle(x, n, p[0], p[1], p[2], l1), ic_hessian_triangle(x, n, p[0], p[2], p[3], l1));
  IcHessianSums quad_edges = ic_hessian_empty();
  for (int i = 0; i < 4; ++i) ic_hessian_add_edge(quad_edges, p[i] - x, p[(i + 1) % 4] - x, n, 0.5f * l1);
  const double err_quad = rel_diff(quad_edges, both);
  // Antisymmetry: a -> b plus b -> a is zero.
  IcHessianSums pair = ic_hessian_empty();
  ic_hessian_add_edge(pair, p[0] - x, p[1] - x, n, 1.0f);
  ic_hessian_add_edge(pair, p[1] - x, p[0] - x, n, 1.0f);
  std::printf("shared edge once: %.3g, quad as 4 edges: %.3g (tolerance %.3g)\n", err_shared, err_quad,
              k_shared_edge_rel_tolerance);
  EXPECT_LT(err_shared, k_shared_edge_rel_tolerance);
  EXPECT_LT(err_quad, k_shared_edge_rel_tolerance);
  IcHessianSums single = ic_hessian_empty();
  ic_hessian_add_edge(single, p[0] - x, p[1] - x, n, 1.0f);
  const double err_pair = std::max(
      std::abs(static_cast<double>(pair.e / single.e)),
      std::max(static_cast<double>(length(pair.grad) / length(single.grad)), frob(to_d(pair.hess)) / frob(to_d(single.hess))));
  std::printf("a -> b plus b -> a, relative to a -> b: %.3g\n", err_pair);
  EXPECT_LT(err_pair, k_shared_edge_rel_tolerance);
}

// Checks a decomposition of [[a, b], [b, d]]: unit, orthogonal axes (axis1 = perp(axis0) by
// construction), ordered |values|, and sum_k lambda_k a_k a_k^T reconstructing the matrix.
void check_eigen(double a, double b, double d, const char* what) {
  const IcEigen2 g = icvk::gpu::ic_eigen_sym2(glm::vec3(static_cast<float>(a), static_cast<float>(b), static_cast<float>(d)));
  const double x0 = g.axis0.x, y0 = g.axis0.y;
  const double l0 = g.values.x, l1 = g.values.y;
  const double norm = std::max(std::sqrt(a * a + 2.0 * b * b + d * d), 1e-300);
  const double unit = std::abs(x0 * x0 + y0 * y0 - 1.0);
  // axis1 = (-y0, x0)
  const double ra = l0 * x0 * x0 + l1 * y0 * y0;
  const double rb = l0 * x0 * y0 - l1 * y0 * x0;
  const double rd = l0 * y0 * y0 + l1 * x0 * x0;
  const double recon = std::sqrt((ra - a) * (ra - a) + 2.0 * (rb - b) * (rb - b) + (rd - d) * (rd - d)) / norm;
  // Each axis is an eigenvector: |M a_k - lambda_k a_k| / |M|.
  const double res0 = std::hypot(a * x0 + b * y0 - l0 * x0, b * x0 + d * y0 - l0 * y0) / norm;
  const double res1 = std::hypot(-a * y0 + b * x0 + l1 * y0, -b * y0 + d * x0 - l1 * x0) / norm;
  std::printf("%-28s values (%.9g, %.9g) axis0 (%.6f, %.6f): |axis|-1 %.2g, reconstruction %.2g, residuals %.2g %.2g\n",
              what, l0, l1, x0, y0, unit, recon, res0, res1);
  EXPECT_TRUE(std::isfinite(l0) && std::isfinite(l1) && std::isfinite(x0) && std::isfinite(y0)) << what;
  EXPECT_LT(unit, k_eigen_tolerance) << what;
  EXPECT_LT(recon, k_eigen_tolerance) << what;
  EXPECT_LT(res0, k_eigen_tolerance) << what;
  EXPECT_LT(res1, k_eigen_tolerance) << what;
  EXPECT_GE(std::abs(l0), std::abs(l1)) << what;
}

TEST(IcHessian, EigenDecomposition) {
  check_eigen(3.0, 0.0, -5.0, "diagonal (3, -5)");
  check_eigen(-2.0, 0.0, 1.0, "diagonal (-2, 1)");
  check_eigen(1.0, 0.0, 1.0, "isotropic");
  check_eigen(0.0, 0.0, 0.0, "zero");
  check_eigen(1.0 + 1e-7, 3e-8, 1.0, "nearly isotropic");
  check_eigen(2.0, 1e-30, 2.0, "isotropic + 1e-30");
  check_eigen(1e30, 2e29, -3e29, "huge entries");
  check_eigen(1e-30, 2e-31, 3e-31, "tiny entries");
  for (double angle : {0.0, 0.3, 1.0, 1.5707963, 2.2, 3.0}) {
    const double c = std::cos(angle), s = std::sin(angle);
    check_eigen(4.0 * c * c, 4.0 * c * s, 4.0 * s * s, "rank one");
    check_eigen(-7.0 * c * c + 0.5 * s * s, -7.5 * c * s, -7.0 * s * s + 0.5 * c * c, "general");
  }
  // The rank-one case's axis0 is the direction of its range, its small eigenvalue ~0.
  const IcEigen2 g = icvk::gpu::ic_eigen_sym2(glm::vec3(0.64f, 0.48f, 0.36f));  // (0.8, 0.6) (0.8, 0.6)^T
  EXPECT_NEAR(std::abs(static_cast<double>(g.axis0.x)), 0.8, 1e-6);
  EXPECT_NEAR(std::abs(static_cast<double>(g.axis0.y)), 0.6, 1e-6);
  EXPECT_NEAR(static_cast<double>(g.values.x), 1.0, 1e-6);
  EXPECT_NEAR(static_cast<double>(g.values.y), 0.0, 1e-6);
}

TEST(IcHessian, RadiiAreFiniteAndClamped) {
  using icvk::gpu::ic_hessian_radius;
  const float max_r = 10.0f;
  EXPECT_EQ(ic_hessian_radius(0.0f, 1e-3f, max_r), max_r);
  EXPECT_EQ(ic_hessian_radius(-0.0f, 1e-3f, max_r), max_r);
  EXPECT_EQ(ic_hessian_radius(1e-45f, 1e-3f, max_r), max_r);  // denormal
  EXPECT_EQ(ic_hessian_radius(std::nanf(""), 1e-3f, max_r), max_r);
  EXPECT_NEAR(static_cast<double>(ic_hessian_radius(100.0f, 1e-2f, max_r)), 0.1, 1e-7);
  EXPECT_NEAR(static_cast<double>(ic_hessian_radius(-100.0f, 1e-2f, max_r)), 0.1, 1e-7);
  const float huge = ic_hessian_radius(3e38f, 1e-3f, max_r);
  EXPECT_TRUE(std::isfinite(huge));
  EXPECT_GT(huge, 0.0f);
  EXPECT_LT(huge, 1e-9f);
  EXPECT_EQ(ic_hessian_radius(std::numeric_limits<float>::infinity(), 1e-3f, max_r), 0.0f);
  // Huge maximum radius (no clamp in effect) stays finite.
  EXPECT_NEAR(static_cast<double>(ic_hessian_radius(1.0f, 1.0f, 1e30f)), 1.0, 1e-7);

  using namespace icvk::gpu;
  const vec3 t(1.0f, 0.0f, 0.0f), b(0.0f, 1.0f, 0.0f);
  const IcHessianAxes zero = ic_hessian_axes(mat3(0.0f), t, b, 1e-3f, max_r);
  EXPECT_EQ(zero.radii.x, max_r);
  EXPECT_EQ(zero.radii.y, max_r);
  const IcHessianAxes big = ic_hessian_axes(mat3(1e30f), t, b, 1e-3f, max_r);
  EXPECT_TRUE(std::isfinite(big.radii.x) && std::isfinite(big.radii.y));
  EXPECT_GT(big.radii.x, 0.0f);
  // A real record: H of the first fixed configuration, axes in the tangent plane, radii ordered.
  const Config c = configs()[0];
  const IcHessianSums s = run_header(c);
  const IcHessianAxes a = ic_hessian_axes(s.hess, t, b, 1e-3f, max_r);
  std::printf("unit triangle: values (%.6g, %.6g), radii (%.6g, %.6g), u (%.4f %.4f %.4f)\n", static_cast<double>(a.values.x),
              static_cast<double>(a.values.y), static_cast<double>(a.radii.x), static_cast<double>(a.radii.y),
              static_cast<double>(a.u.x), static_cast<double>(a.u.y), static_cast<double>(a.u.z));
  EXPECT_LE(a.radii.x, a.radii.y);
  EXPECT_NEAR(static_cast<double>(dot(a.u, a.v)), 0.0, 1e-6);
  EXPECT_NEAR(static_cast<double>(length(a.u)), 1.0, 1e-6);
  EXPECT_EQ(a.u.z, 0.0f);
  EXPECT_EQ(a.v.z, 0.0f);
}

}  // namespace
