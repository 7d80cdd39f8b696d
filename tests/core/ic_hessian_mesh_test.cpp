// The hit-point mesh of Hessian records (shaders/shared/ic_hessian_mesh.h, issue #6), the stable
// edge moments it sums (ic_hessian.h ic_edge_moments) and the shaping of Hessian records
// (ic_hessian_record.h), on the CPU, against double-precision truths computed independently here:
//   edge moments   i2 = int dt/Q^2, q = int r/Q^2 dt, M = int r r^T/Q^3 dt by Gauss-Legendre
//                  quadrature on a mesh graded geometrically towards the edge's nearest point to x;
//   E, grad, H     Lambert's formula for an emitter and an occluder (E = L_w F_w + (L_o - L_w) F_o,
//                  the occluder hiding exactly its own silhouette of the emitter), and its central
//                  differences in the tangent plane;
//   radii          R = (eps / |lambda|)^(1/4) and the clamps as ic_hessian_record.h documents them.
// The records come from cpu_record_from (src/ic/cpu_cache.h): the kernel's code path, with the
// radiance callback ray-casting the analytic scene. Every test prints what it measured; the
// tolerances were set from those measurements with margin ("measured X").
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "ic/cpu_cache.h"
#include "ic/ic_settings.h"
#include "shared/frame.h"
#include "shared/ic_common.h"
#include "shared/ic_hessian.h"
#include "shared/ray.h"
#include "shared/sampling.h"
#include "shared/trig.h"
#include "shared/types.h"
#include "support/analytic_quads.h"

// The mesh and record headers call the includer's ic_stratum / ic_stratum_dir. They are included
// here inside a namespace of this test's own (their dependencies above are already included, so
// only their own bodies land there), so that their inline functions are distinct entities from
// src/ic/cpu_cache.cpp's copies, which call that file's ic_stratum (no ODR clash). The stubs
// below are never reached: the functions used directly here (ic_mesh_relative_hessian,
// ic_hessian_raw_record, ic_mesh_empty) read no strata; records come from cpu_record_from.
namespace mesh_test::icvk::gpu {
using namespace ::icvk::gpu;
inline vec4 ic_stratum(uint, uint) { return vec4(0.0f, 0.0f, 0.0f, k_ic_no_sample); }
inline vec3 ic_stratum_dir(uint, uint) { return vec3(0.0f, 0.0f, 1.0f); }
}  // namespace mesh_test::icvk::gpu
namespace mesh_test {
#include "shared/ic_gradients.h"
#include "shared/ic_hessian_mesh.h"
#include "shared/ic_hessian_record.h"
}  // namespace mesh_test

namespace {
using glm::dmat3;
using glm::dvec2;
using glm::dvec3;
using icvk::test::Quad;
using icvk::test::horizontal_square;
using icvk::test::intersect;
using icvk::test::projected_solid_angle;
using icvk::gpu::IcPush;
using icvk::gpu::IcRecord;
namespace hm = mesh_test::icvk::gpu;

glm::vec3 to_f(const dvec3& v) { return glm::vec3(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)); }
dvec3 to_d(const glm::vec3& v) { return dvec3(v.x, v.y, v.z); }

double frob(const dmat3& m) {
  double s = 0.0;
  for (int i = 0; i < 3; ++i) s += glm::dot(m[i], m[i]);
  return std::sqrt(s);
}

dmat3 outer(const dvec3& a, const dvec3& b) { return glm::outerProduct(a, b); }
dmat3 sym(const dvec3& a, const dvec3& b) { return outer(a, b) + outer(b, a); }

// ---------------------------------------------------------------------------------------------
// 1. Edge moments.

// Tolerances. The stable moments against quadrature, relative to the truth's norm (|i2|, |q|,
// |M|_F), over every edge (theta 1e-4 .. 2.5 rad, distance ratios 1 .. 1e4 either way).
constexpr double k_moment_rel_tolerance = 1e-4;  // the claim (~1e-5 expected) with margin

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n).
struct GaussLegendre {
  std::vector<double> x, w;
  explicit GaussLegendre(int n) {
    for (int i = 0; i < n; ++i) {
      double z = std::cos(3.14159265358979323846 * (i + 0.75) / (n + 0.5));
      double dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = z;
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1.0);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x.push_back(z);
      w.push_back(2.0 / ((1.0 - z * z) * dp * dp));
    }
  }
};

struct Moments {
  double i2 = 0.0;
  dvec3 q{0.0};
  dmat3 m{0.0};
};

// int_0^1 of 1/Q^2, r/Q^2, r r^T/Q^3 for r(t) = ra + t e: 24-point Gauss-Legendre on intervals
// graded geometrically (doubling) away from the point of [0, 1] nearest x, starting at 1/64 of the
// integrand's width there (|r(t*)| / |e| in t), so that a peak of any sharpness is resolved.
Moments quadrature_moments(const dvec3& ra, const dvec3& rb) {
  static const GaussLegendre gl(24);
  const dvec3 e = rb - ra;
  const double e2 = glm::dot(e, e);
  const double ts = std::clamp(-glm::dot(e, ra) / e2, 0.0, 1.0);
  const double w0 = glm::length(ra + ts * e) / std::sqrt(e2) / 64.0;
  std::vector<double> cuts = {ts};
  for (double w = w0; ts + w < 1.0; w *= 2.0) cuts.push_back(ts + w);
  for (double w = w0; ts - w > 0.0; w *= 2.0) cuts.push_back(ts - w);
  cuts.push_back(0.0);
  cuts.push_back(1.0);
  std::sort(cuts.begin(), cuts.end());
  Moments m;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i], b = cuts[i + 1];
    if (!(b > a)) continue;
    for (size_t k = 0; k < gl.x.size(); ++k) {
      const double t = 0.5 * (a + b) + 0.5 * (b - a) * gl.x[k];
      const double w = 0.5 * (b - a) * gl.w[k];
      const dvec3 r = ra + t * e;
      const double q = glm::dot(r, r);
      m.i2 += w / (q * q);
      m.q += (w / (q * q)) * r;
      m.m += (w / (q * q * q)) * outer(r, r);
    }
  }
  return m;
}

struct MomentErrors {
  double i2 = 0.0, q = 0.0, m = 0.0;
  double worst() const { return std::max(i2, std::max(q, m)); }
};

MomentErrors moment_errors(const Moments& got, const Moments& truth) {
  MomentErrors err;
  err.i2 = std::abs(got.i2 - truth.i2) / std::abs(truth.i2);
  err.q = glm::length(got.q - truth.q) / glm::length(truth.q);
  err.m = frob(got.m - truth.m) / frob(truth.m);
  return err;
}

Moments header_moments(const glm::vec3& ra, const glm::vec3& rb) {
  const icvk::gpu::IcEdgeMoments k = icvk::gpu::ic_edge_moments(ra, rb);
  Moments m;
  m.i2 = static_cast<double>(k.i2);
  m.q = to_d(k.q);
  const dvec3 p = to_d(k.p_hat), u = to_d(k.e_hat);
  m.m = static_cast<double>(k.m_pp) * outer(p, p) + static_cast<double>(k.m_pe) * sym(p, u) +
        static_cast<double>(k.m_ee) * outer(u, u);
  return m;
}

// The same quantities from the recurrences (ic_edge_integrals): q = I2 ra + J2 e,
// M = I3 ra ra^T + J3 sym(ra, e) + K3 e e^T.
Moments recurrence_moments(const glm::vec3& ra, const glm::vec3& rb) {
  const icvk::gpu::IcEdgeIntegrals k = icvk::gpu::ic_edge_integrals(ra, rb);
  const dvec3 a = to_d(ra), e = to_d(rb) - to_d(ra);
  Moments m;
  m.i2 = static_cast<double>(k.i2);
  m.q = static_cast<double>(k.i2) * a + static_cast<double>(k.j2) * e;
  m.m = static_cast<double>(k.i3) * outer(a, a) + static_cast<double>(k.j3) * sym(a, e) + static_cast<double>(k.k3) * outer(e, e);
  return m;
}

// An edge seen from the origin: endpoints at distances da and da * ratio, directions theta apart,
// in a random orientation.
struct Edge {
  glm::vec3 ra, rb;
};

Edge make_edge(double theta, double da, double ratio, std::mt19937& rng) {
  std::normal_distribution<double> g;
  dvec3 u = glm::normalize(dvec3(g(rng), g(rng), g(rng)));
  dvec3 w = glm::normalize(glm::cross(u, dvec3(g(rng), g(rng), g(rng))));
  const dvec3 ub = std::cos(theta) * u + std::sin(theta) * w;
  return {to_f(da * u), to_f(da * ratio * ub)};
}

// ic_edge_moments' closed form (the angle parametrisation) evaluated in double: separates the
// formula (checked against quadrature to ~1e-12) from its float evaluation.
Moments double_formula_moments(const dvec3& ra, const dvec3& rb) {
  const dvec3 e = rb - ra;
  const dvec3 c = glm::cross(ra, rb);
  const double cl = glm::length(c), el = glm::length(e);
  const double h = cl / el;
  const dvec3 eh = e / el;
  const dvec3 ph = glm::cross(eh, c / cl);
  const double theta = std::atan2(cl, glm::dot(ra, rb));
  const double phi_a = std::atan2(glm::dot(ra, eh), h);
  const double sigma = 2.0 * phi_a + theta;
  const double st = std::sin(theta), s2t = std::sin(2.0 * theta);
  const double cs = std::cos(sigma), ss = std::sin(sigma), c2s = std::cos(2.0 * sigma), s2s = std::sin(2.0 * sigma);
  const double c2i = 0.5 * theta + 0.5 * cs * st;
  const double sci = 0.5 * ss * st;
  const double c4i = 0.375 * theta + 0.5 * cs * st + 0.0625 * c2s * s2t;
  const double sc3i = 0.25 * ss * st + 0.0625 * s2s * s2t;
  const double s2c2i = 0.125 * theta - 0.0625 * c2s * s2t;
  Moments m;
  m.i2 = c2i / (h * h * h) / el;
  m.q = (h * (c2i / (h * h * h)) * ph + (sci / (h * h)) * eh) / el;
  const double k = 1.0 / (h * h * h * el);
  m.m = c4i * k * outer(ph, ph) + sc3i * k * sym(ph, eh) + s2c2i * k * outer(eh, eh);
  return m;
}

struct SweepCell {
  double theta, ratio;
  MomentErrors moments, recurrence, formula;
  int edges = 0;
  int skipped = 0;  // edges the header returns as degenerate (|c|^2 <= 1e-12 |ra|^2 |e|^2)
};

// Edges subtending theta 1e-4 .. 2.5 rad with far-to-near distance ratios 1e-4 .. 1e4 (ratio far
// from 1: "radial" edges, as at an occluder's silhouette against far geometry), at two scales,
// four random orientations each.
std::vector<SweepCell> moment_sweep() {
  const std::array<double, 11> thetas = {1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0, 2.0, 2.5};
  const std::array<double, 9> ratios = {1e-4, 1e-3, 1e-2, 0.1, 1.0, 10.0, 100.0, 1e3, 1e4};
  const std::array<double, 2> scales = {1e-2, 1.0};
  std::mt19937 rng(6);
  std::vector<SweepCell> cells;
  auto keep_max = [](MomentErrors& w, const MomentErrors& e) {
    w.i2 = std::max(w.i2, e.i2);
    w.q = std::max(w.q, e.q);
    w.m = std::max(w.m, e.m);
  };
  for (double theta : thetas) {
    for (double ratio : ratios) {
      SweepCell cell;
      cell.theta = theta;
      cell.ratio = ratio;
      for (double da : scales) {
        for (int rep = 0; rep < 4; ++rep) {
          const Edge ed = make_edge(theta, da, ratio, rng);
          const Moments truth = quadrature_moments(to_d(ed.ra), to_d(ed.rb));
          const icvk::gpu::IcEdgeMoments k = icvk::gpu::ic_edge_moments(ed.ra, ed.rb);
          ++cell.edges;
          if (k.i1 == 0.0f && k.i2 == 0.0f) ++cell.skipped;
          keep_max(cell.moments, moment_errors(header_moments(ed.ra, ed.rb), truth));
          keep_max(cell.recurrence, moment_errors(recurrence_moments(ed.ra, ed.rb), truth));
          keep_max(cell.formula, moment_errors(double_formula_moments(to_d(ed.ra), to_d(ed.rb)), truth));
        }
      }
      cells.push_back(cell);
    }
  }
  return cells;
}

// Tolerances of what ic_edge_moments achieves in float (the full claim, ~1e-5 at any angle and
// distance ratio, fails: EdgeMomentsKeepPrecisionOnRadialEdges below):
// The closed form in double (measured <= 2.4e-8 at theta 1e-4 on radial edges: double's own
// 1e-16 / theta^2, the cancellation below; <= 1e-11 for theta >= 0.01).
constexpr double k_formula_rel_tolerance = 1e-6;
constexpr double k_moments_wide_rel_tolerance = 1e-4;   // float, theta >= 0.1, any ratio (measured <= 1.8e-5)
constexpr double k_moments_mid_rel_tolerance = 5e-3;    // float, 0.01 <= theta < 0.1 (measured <= 6.3e-4)
constexpr double k_moments_perp_rel_tolerance = 2e-3;   // float, ratio 1 at any theta (measured <= 2.3e-4)

TEST(IcHessianMesh, EdgeMomentsMatchQuadratureAtAnyAngle) {
  const std::vector<SweepCell> cells = moment_sweep();
  std::printf("theta     ratio  skipped | float moments: i2  q        M        | recurrences: i2  q        M        | "
              "formula in double\n");
  MomentErrors small_m, small_r;
  double worst_formula = 0.0, worst_wide = 0.0, worst_mid = 0.0, worst_perp = 0.0;
  for (const SweepCell& c : cells) {
    std::printf("%-9.3g %-6.0e %d/%d     |           %-8.2g %-8.2g %-8.2g |          %-8.2g %-8.2g %-8.2g | %.2g\n", c.theta,
                c.ratio, c.skipped, c.edges, c.moments.i2, c.moments.q, c.moments.m, c.recurrence.i2, c.recurrence.q,
                c.recurrence.m, c.formula.worst());
    worst_formula = std::max(worst_formula, c.formula.worst());
    if (c.skipped > 0) continue;
    if (c.theta >= 0.1) worst_wide = std::max(worst_wide, c.moments.worst());
    if (c.theta >= 0.01 && c.theta < 0.1) worst_mid = std::max(worst_mid, c.moments.worst());
    if (c.ratio == 1.0) worst_perp = std::max(worst_perp, c.moments.worst());
    if (c.theta < 0.01) {
      small_m.i2 = std::max(small_m.i2, c.moments.i2);
      small_m.q = std::max(small_m.q, c.moments.q);
      small_m.m = std::max(small_m.m, c.moments.m);
      small_r.i2 = std::max(small_r.i2, c.recurrence.i2);
      small_r.q = std::max(small_r.q, c.recurrence.q);
      small_r.m = std::max(small_r.m, c.recurrence.m);
    }
  }
  std::printf("closed form in double vs quadrature: worst %.3g (tolerance %.3g)\n", worst_formula, k_formula_rel_tolerance);
  std::printf("float moments: theta >= 0.1 worst %.3g (tolerance %.3g); 0.01 <= theta < 0.1 worst %.3g (tolerance %.3g); "
              "ratio 1 (perpendicular) worst %.3g (tolerance %.3g)\n",
              worst_wide, k_moments_wide_rel_tolerance, worst_mid, k_moments_mid_rel_tolerance, worst_perp,
              k_moments_perp_rel_tolerance);
  std::printf("theta < 0.01 (edges not skipped): float moments worst i2 %.3g, q %.3g, M %.3g; recurrences i2 %.3g, q "
              "%.3g, M %.3g\n",
              small_m.i2, small_m.q, small_m.m, small_r.i2, small_r.q, small_r.m);
  EXPECT_LT(worst_formula, k_formula_rel_tolerance);
  EXPECT_LT(worst_wide, k_moments_wide_rel_tolerance);
  EXPECT_LT(worst_mid, k_moments_mid_rel_tolerance);
  EXPECT_LT(worst_perp, k_moments_perp_rel_tolerance);
  // Where it matters most, M at small angles, the moments beat the recurrences by far (measured:
  // 6 against 1.4e6).
  EXPECT_LT(100.0 * small_m.m, small_r.m);
}

// Radial edges (endpoints at different distances, small theta, the line passing close to x
// relative to its distance): phi_a and phi_b both near +-pi/2, where the plain antiderivative
// differences (theta/2 + cos(sigma) sin(theta)/2, ...) cancel to ~theta^3 from terms ~theta and
// lost ~1e-7/theta^2 (measured before ic_hessian.h wrote them with delta = pi - |sigma|: theta
// 1e-4: i2 100 %, M 600 %). Now what is left is first order, ~4e-7/theta (measured 4.2e-3 at
// theta 1e-4): e = rb - ra in float, the inputs' own precision at that angle. Tolerance
// max(1e-4, 1e-6/theta). No edge of the sweep is skipped as degenerate (the test uses the nearer
// endpoint), from either end.
double moment_tolerance(double theta) { return std::max(k_moment_rel_tolerance, 1e-6 / theta); }

TEST(IcHessianMesh, EdgeMomentsKeepPrecisionOnRadialEdges) {
  const std::vector<SweepCell> cells = moment_sweep();
  int failing = 0;
  for (const SweepCell& c : cells) {
    if (c.moments.worst() < moment_tolerance(c.theta)) continue;
    ++failing;
    std::printf("theta %-8.3g ratio %-6.0e skipped %d/%d: float moments i2 %.3g, q %.3g, M %.3g\n", c.theta, c.ratio,
                c.skipped, c.edges, c.moments.i2, c.moments.q, c.moments.m);
  }
  std::printf("%d of %zu (theta, ratio) cells beyond max(%.3g, 1e-6/theta)\n", failing, cells.size(), k_moment_rel_tolerance);
  for (const SweepCell& c : cells) {
    EXPECT_LT(c.moments.worst(), moment_tolerance(c.theta)) << "theta " << c.theta << " ratio " << c.ratio;
    EXPECT_EQ(c.skipped, 0) << "theta " << c.theta << " ratio " << c.ratio;
  }
}

double tangent_norm(const dvec3& h) { return std::sqrt(h.x * h.x + 2.0 * h.y * h.y + h.z * h.z); }

// The mesh's hand-expanded n = z edge terms (ic_edge_terms_local) against ic_hessian_add_edge
// with n = (0, 0, 1) and w = 1 (measured <= 5.9e-7 relative to each quantity's norm).
TEST(IcHessianMesh, EdgeTermsLocalMatchTheGeneralEdge) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    const glm::vec3 ra = to_f(dvec3(u(rng), u(rng), 0.05 + std::abs(u(rng))));
    const glm::vec3 rb = to_f(dvec3(u(rng), u(rng), 0.05 + std::abs(u(rng))));
    const hm::IcEdgeTerms t = hm::ic_edge_terms_local(ra, rb);
    icvk::gpu::IcHessianSums g = icvk::gpu::ic_hessian_empty();
    icvk::gpu::ic_hessian_add_edge(g, ra, rb, glm::vec3(0.0f, 0.0f, 1.0f), 1.0f);
    const dvec3 gh(g.hess[0][0], g.hess[1][0], g.hess[1][1]);
    const double ef = std::abs(static_cast<double>(t.f - g.e)) / std::max(std::abs(static_cast<double>(g.e)), 1e-30);
    const double eg = glm::length(to_d(t.grad) - to_d(g.grad)) / glm::length(to_d(g.grad));
    const double eh = tangent_norm(to_d(t.hess) - gh) / tangent_norm(gh);
    worst = std::max(worst, std::max(ef, std::max(eg, eh)));
  }
  std::printf("ic_edge_terms_local vs ic_hessian_add_edge (n = z), 200 edges: worst %.3g\n", worst);
  EXPECT_LT(worst, 1e-5);
}

// ---------------------------------------------------------------------------------------------
// 2. The occlusion mesh's Hessian and triangle gradient on an emitter behind an occluder.

// Tolerances at the finest stratification (128 x 400, k_mesh_seeds records averaged). All four
// errors converge at first order (halving with each doubling of M and N: a bias of the mesh, not
// noise). Measured, (black occluder at the two sites; grey occluder), 16 x 50 -> 128 x 400:
//   H                 0.85, 1.14 -> 0.092, 0.168;   0.29, 0.29 -> 0.036, 0.042
//   triangle gradient 0.20, 0.20 -> 0.027, 0.034;   0.017, 0.025 -> 0.0040, 0.0075
//   W&H gradient      0.062, 0.032 -> 0.0058, 0.0087; 0.015, 0.026 -> 0.0024, 0.0028
constexpr double k_mesh_hess_rel_tolerance = 0.3;    // |H - H_true|_F / |H_true|_F (measured <= 0.168)
constexpr double k_mesh_grad_rel_tolerance = 0.07;   // triangle tangent gradient (measured <= 0.034)
constexpr double k_wh_grad_rel_tolerance = 0.03;     // W&H tangent gradient (measured <= 0.0087)
constexpr double k_hess_convergence_ratio = 0.3;     // H error finest / coarsest (measured <= 0.148)
constexpr double k_grad_convergence_ratio = 0.5;     // triangle gradient, likewise (measured <= 0.30)
// "Comparable" gradients: the triangle error at most this times W&H's at the finest (measured
// 4.6, 3.9 black; 1.7, 2.7 grey: the triangles converge at the same rate from a larger bias).
constexpr double k_triangle_vs_wh_ratio = 8.0;
constexpr uint32_t k_mesh_seeds = 4;
// Central-difference step of the truth (truncation ~h^2 ~ 1e-6, rounding ~1e-16 / h^2 ~ 1e-10).
constexpr double k_fd_step = 1e-3;


// The emitter (side 1 at height 1) and the occluder (side 0.2 at height 0.5): the occluder's
// silhouette from the origin is the square of side 0.4 about (0.4, 0.2, 1), 0.3 inside the
// emitter's edges, so it stays inside from every point of the stencil.
const Quad k_emitter = horizontal_square(dvec3(0.4, 0.2, 1.0), 1.0);
const Quad k_occluder = horizontal_square(dvec3(0.2, 0.1, 0.5), 0.2);
constexpr float k_scene_size = 2.0f;

struct OccScene {
  double l_w;  // emitter radiance (red channel; green and blue are l_w / 2, l_w / 4)
  double l_o;  // occluder radiance (likewise)
  const char* name;
};

// E (red channel) at x, normal +z.
double exact_e(const OccScene& sc, const dvec3& x) {
  const dvec3 n(0.0, 0.0, 1.0);
  return sc.l_w * projected_solid_angle(k_emitter, x, n) + (sc.l_o - sc.l_w) * projected_solid_angle(k_occluder, x, n);
}

struct Exact {
  double e;
  dvec2 grad;   // (x, y)
  double grad_z;  // along the normal (x moved off its plane)
  dvec3 hess;   // (xx, xy, yy)
};

Exact exact_at(const OccScene& sc, const dvec3& x) {
  const double h = k_fd_step;
  auto e = [&](double a, double b) { return exact_e(sc, x + dvec3(a, b, 0.0)); };
  Exact r;
  r.e = e(0.0, 0.0);
  r.grad = dvec2((e(h, 0.0) - e(-h, 0.0)) / (2.0 * h), (e(0.0, h) - e(0.0, -h)) / (2.0 * h));
  r.grad_z = (exact_e(sc, x + dvec3(0.0, 0.0, h)) - exact_e(sc, x - dvec3(0.0, 0.0, h))) / (2.0 * h);
  r.hess = dvec3((e(h, 0.0) - 2.0 * r.e + e(-h, 0.0)) / (h * h),
                 (e(h, h) - e(h, -h) - e(-h, h) + e(-h, -h)) / (4.0 * h * h),
                 (e(0.0, h) - 2.0 * r.e + e(0.0, -h)) / (h * h));
  return r;
}

// Nearest of the two quads, else escaped; the record's frame is the identity for normal +z.
std::function<glm::vec4(const glm::vec3&)> occ_radiance(const OccScene& sc, const dvec3& x) {
  return [sc, x](const glm::vec3& local) {
    const dvec3 w = glm::normalize(to_d(local));
    const glm::vec3 cw(1.0f, 0.5f, 0.25f);
    const double dox = intersect(k_occluder, x, w);
    if (dox > 0.0) return glm::vec4(static_cast<float>(sc.l_o) * cw, static_cast<float>(dox));
    const double dw = intersect(k_emitter, x, w);
    if (dw > 0.0) return glm::vec4(static_cast<float>(sc.l_w) * cw, static_cast<float>(dw));
    return glm::vec4(0.0f, 0.0f, 0.0f, icvk::gpu::k_ray_far);
  };
}

IcPush hessian_push(icvk::IcGradient gradient, icvk::IcHessian hessian = icvk::IcHessian::Occlusion) {
  icvk::IcSettings s;
  icvk::use_metric(s, icvk::IcMetric::Hessian);
  s.hessian = hessian;
  s.gradient = gradient;
  s.gradient_cap = false;  // the gradient comes back as estimated
  return icvk::ic_push(s, k_scene_size, 2);
}

// The record's red Hessian (uu, uv, vv in u = axis_u, v = normal x axis_u) in the world tangent
// frame (x, y) as (xx, xy, yy).
dvec3 world_tangent_hessian(const IcRecord& r, const glm::vec3& h) {
  const dvec3 u = to_d(r.axis_u), n = to_d(r.normal);
  const dvec3 v = glm::cross(n, u);
  const dmat3 m = static_cast<double>(h.x) * outer(u, u) + static_cast<double>(h.y) * sym(u, v) +
                  static_cast<double>(h.z) * outer(v, v);
  return dvec3(m[0][0], m[1][0], m[1][1]);
}

double hess_norm(const dvec3& h) { return std::sqrt(h.x * h.x + 2.0 * h.y * h.y + h.z * h.z); }

struct Strata {
  uint32_t m, n;
};

TEST(IcHessianMesh, MeshHessianAndTriangleGradientConvergeToExact) {
  const std::array<Strata, 4> strata = {{{16, 50}, {32, 100}, {64, 200}, {128, 400}}};
  const std::array<OccScene, 2> scenes = {{{4.0, 0.0, "black occluder"}, {4.0, 1.5, "grey occluder"}}};
  const std::array<dvec3, 2> sites = {dvec3(0.0), dvec3(0.05, -0.03, 0.0)};
  const IcPush tri_push = hessian_push(icvk::IcGradient::Triangles);
  const IcPush wh_push = hessian_push(icvk::IcGradient::WardHeckbert);
  for (const OccScene& sc : scenes) {
    for (const dvec3& x : sites) {
      const Exact ex = exact_at(sc, x);
      std::printf("%s at (%.2f, %.2f): E %.6g, grad (%.6g, %.6g) [normal %.6g], H (%.6g, %.6g, %.6g)\n", sc.name, x.x, x.y,
                  ex.e, ex.grad.x, ex.grad.y, ex.grad_z, ex.hess.x, ex.hess.y, ex.hess.z);
      std::vector<double> hess_err, grad_err, wh_err;
      for (const Strata& st : strata) {
        dvec3 h_sum(0.0);
        dvec2 g_sum(0.0), wh_sum(0.0);
        double e_sum = 0.0, gz_sum = 0.0, whz_sum = 0.0;
        for (uint32_t seed = 0; seed < k_mesh_seeds; ++seed) {
          const IcRecord r = icvk::cpu_record_from(occ_radiance(sc, x), st.m, st.n, to_f(x), glm::vec3(0.0f, 0.0f, 1.0f), 7u,
                                                   seed, tri_push);
          const IcRecord w = icvk::cpu_record_from(occ_radiance(sc, x), st.m, st.n, to_f(x), glm::vec3(0.0f, 0.0f, 1.0f), 7u,
                                                   seed, wh_push);
          h_sum += world_tangent_hessian(r, r.hess_r);
          g_sum += dvec2(r.trans_grad_r.x, r.trans_grad_r.y);
          gz_sum += static_cast<double>(r.trans_grad_r.z);
          wh_sum += dvec2(w.trans_grad_r.x, w.trans_grad_r.y);
          whz_sum += static_cast<double>(w.trans_grad_r.z);
          e_sum += static_cast<double>(r.irradiance.x);
        }
        const double k = 1.0 / k_mesh_seeds;
        const dvec3 h = k * h_sum;
        const dvec2 g = k * g_sum, wh = k * wh_sum;
        hess_err.push_back(hess_norm(h - ex.hess) / hess_norm(ex.hess));
        grad_err.push_back(glm::length(g - ex.grad) / glm::length(ex.grad));
        wh_err.push_back(glm::length(wh - ex.grad) / glm::length(ex.grad));
        std::printf("  %3u x %3u: E %.6g (rel %.2g); H (%.6g, %.6g, %.6g) rel err %.3g; triangle grad (%.6g, %.6g) "
                    "[normal %.3g] rel err %.3g; W&H grad (%.6g, %.6g) [normal %.3g] rel err %.3g\n",
                    st.m, st.n, k * e_sum, std::abs(k * e_sum - ex.e) / ex.e, h.x, h.y, h.z, hess_err.back(), g.x, g.y,
                    k * gz_sum, grad_err.back(), wh.x, wh.y, k * whz_sum, wh_err.back());
      }
      EXPECT_LT(hess_err.back(), k_mesh_hess_rel_tolerance) << sc.name;
      EXPECT_LT(grad_err.back(), k_mesh_grad_rel_tolerance) << sc.name;
      EXPECT_LT(wh_err.back(), k_wh_grad_rel_tolerance) << sc.name;
      EXPECT_LT(hess_err.back(), k_hess_convergence_ratio * hess_err.front()) << sc.name;
      EXPECT_LT(grad_err.back(), k_grad_convergence_ratio * grad_err.front()) << sc.name;
      for (size_t i = 1; i < hess_err.size(); ++i) EXPECT_LT(hess_err[i], hess_err[i - 1]) << sc.name << " level " << i;
      EXPECT_LT(grad_err.back(), k_triangle_vs_wh_ratio * wh_err.back()) << sc.name;
      std::printf("  finest: H %.3g (tolerance %.3g), triangle gradient %.3g (tolerance %.3g), W&H %.3g (tolerance %.3g), "
                  "triangle / W&H %.2f\n",
                  hess_err.back(), k_mesh_hess_rel_tolerance, grad_err.back(), k_mesh_grad_rel_tolerance, wh_err.back(),
                  k_wh_grad_rel_tolerance, grad_err.back() / wh_err.back());
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 4. Degenerate hemispheres.

// Constant radiance at one distance d (inside a sphere, all escaped, or hits on a ceiling plane),
// occlusion mesh: |H| / (E / d^2) and |grad| / (E / d) (measured <= 2.5e-7 and <= 6.7e-8: float
// rounding of the cancelling edges).
constexpr double k_constant_hess_rel_tolerance = 1e-5;
constexpr double k_constant_grad_rel_tolerance = 1e-5;
// Radii ordered and within the aspect limit, up to float rounding.
constexpr float k_aspect_rounding = 1.0f + 1e-6f;

void check_value(float v, const char* field, const std::string& what) {
  EXPECT_TRUE(std::isfinite(v)) << what << ": " << field << " = " << v;
}
void check_value(const glm::vec3& v, const char* field, const std::string& what) {
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(v[i])) << what << ": " << field << "[" << i << "] = " << v[i];
}
void check_value(uint32_t, const char*, const std::string&) {}

void check_record(const IcRecord& r, const IcPush& p, const std::string& what) {
#define ICVK_CHECK_FIELD(T, name) check_value(r.name, #name, what);
  ICVK_FIELDS_IcRecord(ICVK_CHECK_FIELD)
#undef ICVK_CHECK_FIELD
  EXPECT_GT(r.radius, 0.0f) << what;
  EXPECT_GT(r.radius_v, 0.0f) << what;
  EXPECT_LE(r.radius, r.radius_v) << what;
  EXPECT_LE(r.radius_v, p.max_aspect * r.radius * k_aspect_rounding) << what;
  EXPECT_NEAR(static_cast<double>(glm::length(r.axis_u)), 1.0, 1e-5) << what;
  EXPECT_NEAR(static_cast<double>(glm::dot(r.axis_u, r.normal)), 0.0, 1e-5) << what;
  // |lambda_u| >= |lambda_v| unless the gradient limit swapped the axes (then lambda_u is the
  // raw lambda_v: the eigenvalues follow their axes).
  if ((r.level_flags & icvk::gpu::k_ic_record_gradient_limited) == 0u) {
    EXPECT_LE(std::abs(r.lambda_v), std::abs(r.lambda_u) * k_aspect_rounding + 1e-30f) << what;
  }
}

using Callback = std::function<glm::vec4(const glm::vec3&)>;

struct Degenerate {
  std::string name;
  glm::vec3 normal;
  Callback radiance;
  bool expect_geometric;
  double zero_scale_d;  // > 0: H and the triangle gradient must vanish relative to E/d^2, E/d
};

// World direction of the record's local direction (frame_from_normal, in double).
dvec3 world_dir(const glm::vec3& normal, const glm::vec3& local) {
  glm::vec3 t, b;
  icvk::gpu::frame_from_normal(normal, t, b);
  return glm::normalize(to_d(t) * static_cast<double>(local.x) + to_d(b) * static_cast<double>(local.y) +
                        to_d(normal) * static_cast<double>(local.z));
}

TEST(IcHessianMesh, DegenerateHemispheresStayFinite) {
  const float far = icvk::gpu::k_ray_far;
  const glm::vec3 up(0.0f, 0.0f, 1.0f);
  const glm::vec3 grey(0.7f, 0.6f, 0.5f);
  const float s = k_scene_size;
  std::vector<Degenerate> cases;
  cases.push_back({"all black at distance 1", up, [](const glm::vec3&) { return glm::vec4(0.0f, 0.0f, 0.0f, 1.0f); }, true, 0.0});
  cases.push_back({"all black, escaped", up, [far](const glm::vec3&) { return glm::vec4(0.0f, 0.0f, 0.0f, far); }, true, 0.0});
  cases.push_back({"inside a sphere of constant radiance, d = 1", up,
                   [grey](const glm::vec3&) { return glm::vec4(grey, 1.0f); }, false, 1.0});
  cases.push_back({"inside a sphere of constant radiance, d = 0.01", up,
                   [grey](const glm::vec3&) { return glm::vec4(grey, 0.01f); }, false, 0.01});
  cases.push_back({"sky only (all escaped, constant)", up, [grey, far](const glm::vec3&) { return glm::vec4(grey, far); },
                   false, 16.0 * k_scene_size});
  cases.push_back({"under a constant ceiling at 0.1 (coplanar hits)", up,
                   [grey](const glm::vec3& l) {
                     return glm::vec4(grey, static_cast<float>(0.1 / std::max(static_cast<double>(l.z), 1e-30)));
                   },
                   false, 0.1});
  const glm::vec3 tilted = glm::normalize(glm::vec3(1e-3f, 0.0f, 1.0f));
  cases.push_back({"grazing: wall x = 0.01 nearly along the normal", tilted,
                   [grey, far, tilted](const glm::vec3& l) {
                     const dvec3 w = world_dir(tilted, l);
                     if (w.x > 0.0) return glm::vec4(0.3f * grey, static_cast<float>(0.01 / w.x));
                     return glm::vec4(grey, far);
                   },
                   false, 0.0});
  const double wall = 1e-6 * static_cast<double>(s);
  cases.push_back({"corner: walls x = 1e-6 S and y = 0", up,
                   [grey, far, wall](const glm::vec3& l) {
                     const dvec3 w = world_dir(glm::vec3(0.0f, 0.0f, 1.0f), l);
                     double d = 1e300;
                     glm::vec3 c = grey;
                     if (w.x > 0.0) {
                       d = wall / w.x;
                       c = 0.3f * grey;
                     }
                     if (w.y > 0.0) {
                       d = 0.0;
                       c = 0.6f * grey;
                     }
                     return d < 1e300 ? glm::vec4(c, static_cast<float>(d)) : glm::vec4(grey, far);
                   },
                   false, 0.0});
  cases.push_back({"every hit at distance exactly 0", up, [grey](const glm::vec3&) { return glm::vec4(grey, 0.0f); }, false, 0.0});
  cases.push_back({"half at distance 0, half escaped", up,
                   [grey, far](const glm::vec3& l) { return l.x > 0.0f ? glm::vec4(grey, 0.0f) : glm::vec4(0.5f * grey, far); },
                   false, 0.0});
  cases.push_back({"strata without a sample (x < -0.3), rest at 1", up,
                   [grey](const glm::vec3& l) {
                     return l.x < -0.3f ? glm::vec4(0.0f, 0.0f, 0.0f, icvk::gpu::k_ic_no_sample) : glm::vec4(grey, 1.0f);
                   },
                   false, 0.0});
  cases.push_back({"no sample at all", up,
                   [](const glm::vec3&) { return glm::vec4(0.0f, 0.0f, 0.0f, icvk::gpu::k_ic_no_sample); }, true, 0.0});
  const std::array<icvk::IcHessian, 3> variants = {icvk::IcHessian::Occlusion, icvk::IcHessian::Radiometric,
                                                   icvk::IcHessian::Geometric};
  const std::array<Strata, 2> strata = {{{8, 25}, {32, 100}}};
  double worst_h = 0.0, worst_g = 0.0;
  for (const Degenerate& c : cases) {
    for (icvk::IcHessian v : variants) {
      const IcPush p = hessian_push(icvk::IcGradient::Triangles, v);
      for (const Strata& st : strata) {
        const IcRecord r = icvk::cpu_record_from(c.radiance, st.m, st.n, glm::vec3(0.0f), c.normal, 3u, 1u, p);
        const std::string what = c.name + " (" + icvk::hessian_name(v) + ", " + std::to_string(st.m) + " x " +
                                 std::to_string(st.n) + ")";
        check_record(r, p, what);
        const bool geometric = (r.level_flags & icvk::gpu::k_ic_record_geometric) != 0u;
        std::printf("%-60s E %.4g, H (%.3g, %.3g, %.3g), lambda (%.3g, %.3g), grad (%.3g, %.3g, %.3g), radii (%.4g, "
                    "%.4g) [%.4g, %.4g]%s\n",
                    what.c_str(), static_cast<double>(r.irradiance.x), static_cast<double>(r.hess_r.x),
                    static_cast<double>(r.hess_r.y), static_cast<double>(r.hess_r.z), static_cast<double>(r.lambda_u),
                    static_cast<double>(r.lambda_v), static_cast<double>(r.trans_grad_r.x),
                    static_cast<double>(r.trans_grad_r.y), static_cast<double>(r.trans_grad_r.z),
                    static_cast<double>(r.radius), static_cast<double>(r.radius_v), static_cast<double>(r.radius_min),
                    static_cast<double>(r.radius_max), geometric ? " geometric" : "");
        if (c.expect_geometric) {
          EXPECT_TRUE(geometric) << what;
        }
        if (c.zero_scale_d > 0.0 && v == icvk::IcHessian::Occlusion) {
          const double e = static_cast<double>(r.irradiance.x);
          const double d = c.zero_scale_d;
          const double rel_h = hess_norm(to_d(r.hess_r)) / (e / (d * d));
          const double rel_g = glm::length(to_d(r.trans_grad_r)) / (e / d);
          worst_h = std::max(worst_h, rel_h);
          worst_g = std::max(worst_g, rel_g);
          EXPECT_LT(rel_h, k_constant_hess_rel_tolerance) << what;
          EXPECT_LT(rel_g, k_constant_grad_rel_tolerance) << what;
          // Radii at the maximum clamp where the float noise of H stays below eps / R_max^4
          // (3e-4 here): not at d = 0.01, where |H| / (E/d^2) ~ 2.5e-7 is a relative lambda of
          // ~1.5e-3 and the radii come out ~0.27 instead of 0.4 (measured).
          if (d >= 0.1) {
            EXPECT_EQ(r.radius, r.radius_max) << what;
            EXPECT_EQ(r.radius_v, r.radius_max) << what;
            EXPECT_NE(r.level_flags & icvk::gpu::k_ic_record_max_clamped, 0u) << what;
          }
        }
      }
    }
  }
  std::printf("constant radiance (occlusion mesh): worst |H| / (E/d^2) %.3g (tolerance %.3g), |grad| / (E/d) %.3g "
              "(tolerance %.3g)\n",
              worst_h, k_constant_hess_rel_tolerance, worst_g, k_constant_grad_rel_tolerance);
}

// ---------------------------------------------------------------------------------------------
// 5. Eigen-decompositions the existing IcHessian.EigenDecomposition does not cover: the axis of a
// nearly isotropic matrix against the double-precision one (not only the reconstruction, which
// hides the axis behind |M|), rank-one matrices at extreme scales and of either sign, and the
// record path (ic_mesh_relative_hessian, ic_hessian_raw_record).

constexpr double k_eigen_axis_tolerance = 1e-6;   // radians (measured <= 7.3e-9)
constexpr double k_eigen_recon_tolerance = 1e-6;  // deviatoric part, relative (measured <= 1.3e-7 where checked)

struct EigenCheck {
  double axis_err;   // angle between axis0 and the double eigenvector (mod pi)
  double dev_recon;  // reconstruction error of the deviatoric part, over its norm
  double small;      // |lambda1| / |lambda0|
};

EigenCheck check_eigen(const glm::vec3& mf, const char* what) {
  const icvk::gpu::IcEigen2 g = icvk::gpu::ic_eigen_sym2(mf);
  const double a = mf.x, b = mf.y, d = mf.z;
  // Double truth of the float input.
  const double mean = 0.5 * (a + d), h = 0.5 * (a - d), rad = std::hypot(h, b);
  const double hi = mean + rad, lo = mean - rad;
  const double ang_hi = 0.5 * std::atan2(2.0 * b, 2.0 * h);  // eigenvector of mean + r
  const double ang0 = std::abs(lo) > std::abs(hi) ? ang_hi + 0.5 * 3.14159265358979323846 : ang_hi;
  const double l0 = std::abs(lo) > std::abs(hi) ? lo : hi;
  const double l1 = std::abs(lo) > std::abs(hi) ? hi : lo;
  const double x0 = g.axis0.x, y0 = g.axis0.y;
  const double cross = std::abs(x0 * std::sin(ang0) - y0 * std::cos(ang0));  // sin of the angle
  EigenCheck c;
  c.axis_err = rad > 0.0 ? std::asin(std::min(1.0, cross)) : 0.0;
  const double gl0 = g.values.x, gl1 = g.values.y;
  const double gmean = 0.5 * (gl0 + gl1), gr = 0.5 * (gl0 - gl1);
  // Deviatoric part: gr (a0 a0^T - a1 a1^T) against (h, b, -h).
  const double dh = gr * (x0 * x0 - y0 * y0), db = gr * 2.0 * x0 * y0;
  c.dev_recon = rad > 0.0 ? std::hypot(dh - h, db - b) / rad : 0.0;
  c.small = std::abs(gl1) / std::max(std::abs(gl0), 1e-300);
  std::printf("%-36s values (%.9g, %.9g) [double (%.9g, %.9g)], axis0 (%.7f, %.7f), axis error %.2g rad, deviatoric "
              "reconstruction %.2g, |l1/l0| %.2g, mean error %.2g\n",
              what, gl0, gl1, l0, l1, x0, y0, c.axis_err, c.dev_recon, c.small,
              std::abs(gmean - mean) / std::max(std::abs(mean) + rad, 1e-300));
  EXPECT_GE(std::abs(gl0), std::abs(gl1)) << what;
  EXPECT_NEAR(x0 * x0 + y0 * y0, 1.0, 1e-6) << what;
  EXPECT_LT(c.axis_err, k_eigen_axis_tolerance) << what;
  // The split lambda0 - lambda1 is only as accurate as the float values hold it (an ulp of
  // max |lambda|: 1.2e-7 against a split of 1e-6 for [[1, 1e-7], [1e-7, 1+1e-6]], hence a
  // deviatoric reconstruction of ~2e-2 there, measured), so it is checked to 2 ulps, and the
  // reconstruction only where the split is large against that.
  const double ulp = std::ldexp(1.0, std::ilogb(std::max(std::abs(l0), std::abs(l1))) - 23);
  EXPECT_NEAR(gl0 - gl1, l0 - l1, 2.0 * ulp + 1e-6 * std::abs(l0 - l1)) << what;
  if (rad > 1e3 * ulp) {
    EXPECT_LT(c.dev_recon, k_eigen_recon_tolerance) << what;
  }
  EXPECT_NEAR(gl0, l0, 1e-6 * std::abs(l0)) << what;
  EXPECT_NEAR(gl1, l1, 1e-6 * std::abs(l0)) << what;
  return c;
}

TEST(IcHessianMesh, EigenOfNearlyIsotropicAndRankOneHessians) {
  check_eigen(glm::vec3(1.0f, 1e-7f, 1.0f + 1e-6f), "[[1, 1e-7], [1e-7, 1+1e-6]]");
  check_eigen(glm::vec3(1.0f + 1e-6f, -1e-7f, 1.0f), "[[1+1e-6, -1e-7], [-1e-7, 1]]");
  check_eigen(glm::vec3(-1.0f, 3e-7f, -1.0f - 2e-7f), "negative nearly isotropic");
  check_eigen(glm::vec3(1e20f, 1e13f, 1e20f + 1e14f), "nearly isotropic at 1e20");
  check_eigen(glm::vec3(1e-20f, 1e-27f, 1e-20f - 3e-27f), "nearly isotropic at 1e-20");
  for (double angle : {0.1, 0.7, 1.3, 2.0, 2.9}) {
    for (double scale : {1e-20, -3.0, 1e20, -1e-15}) {
      const double c = std::cos(angle), s = std::sin(angle);
      const glm::vec3 m(static_cast<float>(scale * c * c), static_cast<float>(scale * c * s), static_cast<float>(scale * s * s));
      const std::string what = "rank one " + std::to_string(scale) + " @ " + std::to_string(angle);
      const EigenCheck ch = check_eigen(m, what.c_str());
      EXPECT_LT(ch.small, 1e-6) << what;
      // axis0 along v = (c, s).
      const icvk::gpu::IcEigen2 g = icvk::gpu::ic_eigen_sym2(m);
      EXPECT_LT(std::abs(static_cast<double>(g.axis0.x) * s - static_cast<double>(g.axis0.y) * c), 1e-6) << what;
      // Nearly rank one: + 1e-7 |scale| of the orthogonal direction.
      const double t = 1e-7 * scale;
      check_eigen(glm::vec3(static_cast<float>(scale * c * c + t * s * s), static_cast<float>((scale - t) * c * s),
                            static_cast<float>(scale * s * s + t * c * c)),
                  ("nearly " + what).c_str());
    }
  }

  // The record path: mesh sums -> relative Hessian -> raw record.
  using hm::IcMeshSums;
  const glm::vec3 normal = glm::normalize(glm::vec3(0.3f, -0.2f, 1.0f));
  glm::vec3 t, b;
  icvk::gpu::frame_from_normal(normal, t, b);
  struct PathCase {
    const char* name;
    glm::vec3 hess;  // every colour channel's (xx, xy, yy)
    glm::vec3 unit;
    uint32_t mode;
    float mean_y;
  };
  const std::array<PathCase, 5> path_cases = {{
      {"occlusion, rank one", glm::vec3(0.36f, -0.48f, 0.64f), glm::vec3(0.1f, 0.0f, 0.1f), icvk::gpu::k_ic_hessian_occlusion, 2.0f},
      {"occlusion, nearly isotropic", glm::vec3(5.0f, 1e-6f, 5.0f + 4e-6f), glm::vec3(1.0f, 0.0f, 1.0f),
       icvk::gpu::k_ic_hessian_occlusion, 0.5f},
      {"radiometric, indefinite", glm::vec3(-3.0f, 2.0f, 1.0f), glm::vec3(0.5f, 0.5f, -0.2f), icvk::gpu::k_ic_hessian_radiometric,
       1.0f},
      {"geometric", glm::vec3(9.0f, 9.0f, 9.0f), glm::vec3(2.0f, -1.0f, 0.5f), icvk::gpu::k_ic_hessian_geometric, 1.0f},
      {"black (mean 0): geometric", glm::vec3(0.0f), glm::vec3(-2.0f, 0.7f, 4.0f), icvk::gpu::k_ic_hessian_occlusion, 0.0f},
  }};
  for (const PathCase& pc : path_cases) {
    IcMeshSums s = hm::ic_mesh_empty();
    s.hess_r = pc.hess;
    s.hess_g = pc.hess;
    s.hess_b = pc.hess;
    s.hess_unit = pc.unit;
    const glm::vec3 rel = hm::ic_mesh_relative_hessian(s, pc.mode, pc.mean_y);
    // The documented formula, in double.
    const bool geo = pc.mode == icvk::gpu::k_ic_hessian_geometric || !(pc.mean_y > 0.0f);
    const double pi = 3.14159265358979323846;
    dvec3 rel_d = geo ? to_d(pc.unit) / pi
                      : (0.99 / static_cast<double>(pc.mean_y)) * (0.2126 + 0.7152 + 0.0722) * to_d(pc.hess) / pi +
                            (0.01 / pi) * to_d(pc.unit);
    EXPECT_LT(hess_norm(to_d(rel) - rel_d), 1e-6 * hess_norm(rel_d)) << pc.name;
    IcRecord r0{};
    r0.normal = normal;
    r0.level_flags = 2u;
    const IcRecord r = hm::ic_hessian_raw_record(r0, s, pc.mode, pc.mean_y, t, b);
    const dvec3 u = to_d(r.axis_u), n = to_d(normal);
    const dvec3 v = glm::cross(n, u);
    const double unit_err = std::abs(glm::length(u) - 1.0);
    const double ortho_err = std::abs(glm::dot(u, n));
    // H_local from the record's (uu, uv, vv): axes in the local frame (u.t, u.b).
    const dvec2 ul(glm::dot(u, to_d(t)), glm::dot(u, to_d(b)));
    const dvec2 vl(-ul.y, ul.x);
    auto back = [&](const glm::vec3& h) {
      const double uu = h.x, uv = h.y, vv = h.z;
      return dvec3(uu * ul.x * ul.x + 2.0 * uv * ul.x * vl.x + vv * vl.x * vl.x,
                   uu * ul.x * ul.y + uv * (ul.x * vl.y + ul.y * vl.x) + vv * vl.x * vl.y,
                   uu * ul.y * ul.y + 2.0 * uv * ul.y * vl.y + vv * vl.y * vl.y);
    };
    const double recon = hess_norm(back(r.hess_r) - to_d(pc.hess)) / std::max(hess_norm(to_d(pc.hess)), 1e-30);
    // The record's eigenvalues are those of rel, and u is rel's eigenvector of lambda_u.
    const double ru = hess_norm(rel_d);
    const dvec3 relu(rel_d.x * ul.x * ul.x + 2.0 * rel_d.y * ul.x * ul.y + rel_d.z * ul.y * ul.y,
                     -rel_d.x * ul.x * ul.y + rel_d.y * (ul.x * ul.x - ul.y * ul.y) + rel_d.z * ul.x * ul.y,
                     rel_d.x * ul.y * ul.y - 2.0 * rel_d.y * ul.x * ul.y + rel_d.z * ul.x * ul.x);
    const double diag_err = std::abs(relu.y) / ru;
    const double val_err = std::max(std::abs(relu.x - static_cast<double>(r.lambda_u)), std::abs(relu.z - static_cast<double>(r.lambda_v))) / ru;
    const float radius_u = icvk::gpu::ic_hessian_radius(r.lambda_u, 1e-6f, 1e30f);
    const float radius_v = icvk::gpu::ic_hessian_radius(r.lambda_v, 1e-6f, 1e30f);
    std::printf("%-30s lambda (%.7g, %.7g), |u|-1 %.2g, u.n %.2g, H reconstruction %.2g, off-diagonal %.2g, values "
                "%.2g, radii (%.4g, %.4g), flags %u (v.n %.2g)\n",
                pc.name, static_cast<double>(r.lambda_u), static_cast<double>(r.lambda_v), unit_err, ortho_err, recon,
                diag_err, val_err, static_cast<double>(radius_u), static_cast<double>(radius_v), r.level_flags,
                glm::dot(v, n));
    EXPECT_LT(unit_err, 1e-6) << pc.name;
    EXPECT_LT(ortho_err, 1e-6) << pc.name;
    EXPECT_LT(recon, 1e-6) << pc.name;
    EXPECT_LT(diag_err, 1e-6) << pc.name;
    EXPECT_LT(val_err, 1e-6) << pc.name;
    EXPECT_GE(std::abs(r.lambda_u), std::abs(r.lambda_v)) << pc.name;
    EXPECT_TRUE(std::isfinite(radius_u) && radius_u > 0.0f) << pc.name;
    EXPECT_TRUE(std::isfinite(radius_v) && radius_v > 0.0f) << pc.name;
    EXPECT_LE(radius_u, radius_v) << pc.name;
    EXPECT_EQ(r.level_flags & icvk::gpu::k_ic_level_mask, 2u) << pc.name;
    EXPECT_EQ((r.level_flags & icvk::gpu::k_ic_record_geometric) != 0u, geo) << pc.name;
  }
}

// ---------------------------------------------------------------------------------------------
// 6. Shaping: radii from the eigenvalues, the gradient limit's swap, aspect and clamps.

IcRecord raw_record() {
  IcRecord r{};
  r.position = glm::vec3(0.0f);
  r.normal = glm::vec3(0.0f, 0.0f, 1.0f);
  r.axis_u = glm::vec3(1.0f, 0.0f, 0.0f);
  r.irradiance = glm::vec3(1.0f);
  r.lambda_u = 4.0f;
  r.lambda_v = -0.25f;
  r.hess_r = glm::vec3(1.0f, 2.0f, 3.0f);
  r.hess_g = glm::vec3(4.0f, 5.0f, 6.0f);
  r.hess_b = glm::vec3(7.0f, 8.0f, 9.0f);
  r.level_flags = 3u;
  return r;
}

IcPush shape_push(uint32_t flags, float max_aspect) {
  IcPush p{};
  p.metric = icvk::gpu::k_ic_metric_hessian;
  p.error = 1e-4f;
  p.flags = flags;
  p.max_aspect = max_aspect;
  p.accuracy = 1.0f;
  return p;
}

void expect_rel(double got, double want, double tol, const std::string& what) {
  EXPECT_LE(std::abs(got - want), tol * std::abs(want)) << what << ": got " << got << ", want " << want;
}

TEST(IcHessianMesh, ShapedRadiiFollowTheFormula) {
  using icvk::gpu::k_ic_record_aspect_clamped;
  using icvk::gpu::k_ic_record_gradient_limited;
  using icvk::gpu::k_ic_record_max_clamped;
  using icvk::gpu::k_ic_record_min_clamped;
  const double eps = 1e-4;
  const double ru = std::pow(eps / 4.0, 0.25);   // 0.0707
  const double rv = std::pow(eps / 0.25, 0.25);  // 0.1414 = 2 ru
  const double tol = 1e-6;
  const uint32_t fix_ups = k_ic_record_aspect_clamped | k_ic_record_gradient_limited | k_ic_record_max_clamped |
                           k_ic_record_min_clamped | icvk::gpu::k_ic_record_gradient_capped;

  {  // No fix-ups: the formula, axes and Hessians as they were.
    const IcRecord r = icvk::shape_record(raw_record(), shape_push(0u, 64.0f));
    std::printf("plain: radii (%.7g, %.7g), unclamped (%.7g, %.7g), want (%.7g, %.7g)\n", static_cast<double>(r.radius),
                static_cast<double>(r.radius_v), static_cast<double>(r.radius_unclamped),
                static_cast<double>(r.radius_v_unclamped), ru, rv);
    expect_rel(r.radius_unclamped, ru, tol, "plain radius_unclamped");
    expect_rel(r.radius_v_unclamped, rv, tol, "plain radius_v_unclamped");
    expect_rel(r.radius, ru, tol, "plain radius");
    expect_rel(r.radius_v, rv, tol, "plain radius_v");
    EXPECT_EQ(r.axis_u, glm::vec3(1.0f, 0.0f, 0.0f));
    EXPECT_EQ(r.hess_r, glm::vec3(1.0f, 2.0f, 3.0f));
    EXPECT_EQ(r.lambda_u, 4.0f);
    EXPECT_EQ(r.level_flags, 3u);
  }
  {  // Aspect: R_v cut to 1.5 R_u, the unclamped value kept.
    const IcRecord r = icvk::shape_record(raw_record(), shape_push(0u, 1.5f));
    std::printf("aspect 1.5: radii (%.7g, %.7g), unclamped (%.7g, %.7g), flags %u\n", static_cast<double>(r.radius),
                static_cast<double>(r.radius_v), static_cast<double>(r.radius_unclamped),
                static_cast<double>(r.radius_v_unclamped), r.level_flags);
    expect_rel(r.radius, ru, tol, "aspect radius");
    expect_rel(r.radius_v, 1.5 * ru, tol, "aspect radius_v");
    expect_rel(r.radius_v_unclamped, rv, tol, "aspect radius_v_unclamped");
    EXPECT_EQ(r.level_flags & fix_ups, k_ic_record_aspect_clamped);
    EXPECT_EQ(r.level_flags & icvk::gpu::k_ic_level_mask, 3u);
  }
  {  // Gradient limit along v below R_u: the axes swap, (uu, uv, vv) -> (vv, -uv, uu).
    IcRecord raw = raw_record();
    raw.trans_grad_r = glm::vec3(0.0f, 20.0f, 0.0f);  // E / |g . v| = 0.05 < ru
    const IcRecord r = icvk::shape_record(raw, shape_push(icvk::gpu::k_ic_gradient_limit, 64.0f));
    std::printf("gradient limit 0.05 along v: radii (%.7g, %.7g), unclamped (%.7g, %.7g), axis_u (%g, %g, %g), hess_r "
                "(%g, %g, %g), lambda (%g, %g), flags %u\n",
                static_cast<double>(r.radius), static_cast<double>(r.radius_v), static_cast<double>(r.radius_unclamped),
                static_cast<double>(r.radius_v_unclamped), static_cast<double>(r.axis_u.x), static_cast<double>(r.axis_u.y),
                static_cast<double>(r.axis_u.z), static_cast<double>(r.hess_r.x), static_cast<double>(r.hess_r.y),
                static_cast<double>(r.hess_r.z), static_cast<double>(r.lambda_u), static_cast<double>(r.lambda_v),
                r.level_flags);
    expect_rel(r.radius, 0.05, tol, "swap radius");
    expect_rel(r.radius_v, ru, tol, "swap radius_v");
    expect_rel(r.radius_unclamped, 0.05, tol, "swap radius_unclamped");
    expect_rel(r.radius_v_unclamped, ru, tol, "swap radius_v_unclamped");
    EXPECT_EQ(r.axis_u, glm::vec3(0.0f, 1.0f, 0.0f));  // n x u
    EXPECT_EQ(r.hess_r, glm::vec3(3.0f, -2.0f, 1.0f));
    EXPECT_EQ(r.hess_g, glm::vec3(6.0f, -5.0f, 4.0f));
    EXPECT_EQ(r.hess_b, glm::vec3(9.0f, -8.0f, 7.0f));
    EXPECT_EQ(r.lambda_u, -0.25f);
    EXPECT_EQ(r.lambda_v, 4.0f);
    EXPECT_EQ(r.level_flags & fix_ups, k_ic_record_gradient_limited);
    // The same Hessian in world space before and after the swap.
    const IcRecord r0 = raw_record();
    const dvec3 w0 = world_tangent_hessian(r0, r0.hess_r);
    const dvec3 w1 = world_tangent_hessian(r, r.hess_r);
    EXPECT_LT(hess_norm(w1 - w0), 1e-6 * hess_norm(w0));
  }
  {  // Gradient limit along u only: no swap.
    IcRecord raw = raw_record();
    raw.trans_grad_g = glm::vec3(25.0f, 0.0f, 0.0f);  // 0.04 along u
    const IcRecord r = icvk::shape_record(raw, shape_push(icvk::gpu::k_ic_gradient_limit, 64.0f));
    expect_rel(r.radius, 0.04, tol, "limit-u radius");
    expect_rel(r.radius_v, rv, tol, "limit-u radius_v");
    EXPECT_EQ(r.axis_u, glm::vec3(1.0f, 0.0f, 0.0f));
    EXPECT_EQ(r.level_flags & fix_ups, k_ic_record_gradient_limited);
  }
  {  // World clamps: min raises R_u, then aspect (2: no cut), then max lowers R_v.
    IcPush p = shape_push(icvk::gpu::k_ic_world_clamp, 2.0f);
    p.world_min_radius = 0.1f;
    p.world_max_radius = 0.12f;
    const IcRecord r = icvk::shape_record(raw_record(), p);
    std::printf("clamps [0.1, 0.12]: radii (%.7g, %.7g), unclamped (%.7g, %.7g), bounds [%g, %g], flags %u\n",
                static_cast<double>(r.radius), static_cast<double>(r.radius_v), static_cast<double>(r.radius_unclamped),
                static_cast<double>(r.radius_v_unclamped), static_cast<double>(r.radius_min),
                static_cast<double>(r.radius_max), r.level_flags);
    expect_rel(r.radius, 0.1, tol, "clamp radius");
    expect_rel(r.radius_v, 0.12, tol, "clamp radius_v");
    expect_rel(r.radius_unclamped, ru, tol, "clamp radius_unclamped");
    expect_rel(r.radius_v_unclamped, rv, tol, "clamp radius_v_unclamped");
    EXPECT_EQ(r.radius_min, 0.1f);
    EXPECT_EQ(r.radius_max, 0.12f);
    EXPECT_EQ(r.level_flags & fix_ups, k_ic_record_min_clamped | k_ic_record_max_clamped);
  }
  {  // Min clamp then aspect: R_u raised to 0.09, then R_v cut to 1.2 times the raised R_u.
    IcPush p = shape_push(icvk::gpu::k_ic_world_clamp, 1.2f);
    p.world_min_radius = 0.09f;
    p.world_max_radius = 1.0f;
    const IcRecord r = icvk::shape_record(raw_record(), p);
    expect_rel(r.radius, 0.09, tol, "min+aspect radius");
    expect_rel(r.radius_v, 1.2 * 0.09, tol, "min+aspect radius_v");
    EXPECT_EQ(r.level_flags & fix_ups, k_ic_record_min_clamped | k_ic_record_aspect_clamped);
  }
  {  // lambda = 0: the formula's "infinite" radius, clamped to the maximum, finite.
    IcRecord raw = raw_record();
    raw.lambda_u = 0.0f;
    raw.lambda_v = 0.0f;
    IcPush p = shape_push(icvk::gpu::k_ic_world_clamp, 2.0f);
    p.world_min_radius = 0.01f;
    p.world_max_radius = 0.4f;
    const IcRecord r = icvk::shape_record(raw, p);
    EXPECT_EQ(r.radius, 0.4f);
    EXPECT_EQ(r.radius_v, 0.4f);
    EXPECT_TRUE(std::isfinite(r.radius_unclamped));
    EXPECT_EQ(r.level_flags & fix_ups, k_ic_record_max_clamped);
  }
}

}  // namespace
