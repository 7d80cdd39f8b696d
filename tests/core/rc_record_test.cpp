// Radiance-record coefficients and their gradients (shaders/shared/rc_record.h) from a stratified
// gather of an analytic scene: a bright square above the record, optionally half hidden by a
// black square nearer (analytic_quads.h, as tests/core/ic_gradient_test.cpp builds them). The
// truth is an area integral over the squares (smooth, so Gauss-Legendre converges fast) and
// its finite differences (to float precision: H is a float):
//  - mu converges to the truth for every coefficient of order 4;
//  - the translational gradients converge to the finite differences of the truth, with and
//    without the occluder, and an occlusion-unaware estimate (the occluder's hits reporting the
//    emitter's distance behind) is measurably worse;
//  - the rotational gradients (the cosine's change with the normal) converge likewise;
//  - coefficient (0, 0) is the irradiance record's E and gradient over sqrt(2 pi);
//  - end to end: records gathered around a tilted query point, read there through a glossy BSDF
//    table in the query's frame (rc_rotate.h) and blended by Ward's weight, give the query's
//    true reflected light, and the gradients are what make them agree.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include <glm/glm.hpp>

#include "rc/bsdf_projection.h"
#include "rc/hsh_rotation.h"
#include "ic/cpu_cache.h"
#include "rc/record_reads.h"
#include "shared/frame.h"
#include "shared/hsh.h"
#include "shared/sampling.h"
#include "support/analytic_quads.h"
#include "support/hemisphere_quadrature.h"

namespace {
// The gather's strata (row-major by ring) and sample directions.
thread_local std::vector<glm::vec4> t_strata;
thread_local std::vector<glm::vec3> t_dirs;
}  // namespace

namespace {
using namespace icvk::gpu;
using glm::dvec3;
using icvk::test::Quad;
using icvk::test::horizontal_square;
using icvk::test::intersect;

constexpr uint32_t k_order = 4;
constexpr uint32_t k_seeds = 8;
constexpr double k_fd_step = 1e-4;
constexpr float k_escaped = 1e30f;

const Quad k_emitter = horizontal_square(dvec3(0.4, 0.2, 1.0), 1.0);
const Quad k_occluder = horizontal_square(dvec3(0.2, 0.1, 0.5), 0.2);  // silhouette inside the emitter
const glm::vec3 k_radiance(1.0f, 0.5f, 0.25f);

struct Site {
  dvec3 x, t, b, n;
};

Site make_site(dvec3 normal) {
  glm::vec3 nf = glm::vec3(glm::normalize(normal)), tf, bf;
  frame_from_normal(nf, tf, bf);
  Site s;
  s.x = dvec3(0.0);
  s.n = glm::normalize(dvec3(nf));
  s.t = glm::normalize(dvec3(tf) - glm::dot(dvec3(tf), s.n) * s.n);
  s.b = glm::cross(s.n, s.t);
  return s;
}

// Calls visit(w, g) for the nodes of the solid-angle integral over quad q seen from x: w the unit
// direction, g = |w . n_q| / r^2 dA (pieces x pieces pieces of 12 x 12 Gauss-Legendre nodes; the
// integrand is smooth over a quad well above x, so the rule converges fast: the truths are good to
// about the float precision of H).
template <typename Visit>
void for_each_quad_node(const Quad& q, const dvec3& x, int pieces, Visit visit) {
  std::vector<double> gx, gw;
  icvk::gauss_legendre(12, gx, gw);
  const dvec3 e1 = q.v[1] - q.v[0], e2 = q.v[3] - q.v[0];
  const dvec3 nq = glm::cross(e1, e2);
  const double area = glm::length(nq);
  for (int pi = 0; pi < pieces; ++pi)
    for (int pj = 0; pj < pieces; ++pj)
      for (size_t a = 0; a < gx.size(); ++a)
        for (size_t c = 0; c < gx.size(); ++c) {
          double s = (pi + 0.5 * (gx[a] + 1.0)) / pieces, u = (pj + 0.5 * (gx[c] + 1.0)) / pieces;
          dvec3 d = q.v[0] + s * e1 + u * e2 - x;
          double r2 = glm::dot(d, d);
          dvec3 w = d / std::sqrt(r2);
          visit(w, std::abs(glm::dot(w, nq / area)) / r2 * 0.25 * gw[a] * gw[c] / (pieces * pieces) * area);
        }
}

glm::vec3 local_of(const Site& f, const dvec3& w) {
  return {float(glm::dot(w, f.t)), float(glm::dot(w, f.b)), float(glm::dot(w, f.n))};
}

// Truth: the coefficients in the frame (t, b, n) of (unit radiance) x (w . nc) over a quad seen
// from x. nc = n is mu itself; nc tilted gives the rotational truth.
std::vector<double> quad_mu(const Quad& q, const dvec3& x, const Site& f, const dvec3& nc) {
  std::vector<double> mu(hsh_count(k_order), 0.0);
  float h[k_hsh_max_count];
  for_each_quad_node(q, x, 4, [&](const dvec3& w, double g) {
    hsh_eval(k_order, local_of(f, w), h);
    for (uint32_t i = 0; i < mu.size(); ++i) mu[i] += glm::dot(w, nc) * g * double(h[i]);
  });
  return mu;
}

// The occluder's silhouette lies inside the emitter's: what it hides is its own integral.
std::vector<double> truth_mu(bool occluded, const dvec3& x, const Site& f, const dvec3& nc) {
  std::vector<double> mu = quad_mu(k_emitter, x, f, nc);
  if (occluded) {
    std::vector<double> o = quad_mu(k_occluder, x, f, nc);
    for (size_t i = 0; i < mu.size(); ++i) mu[i] -= o[i];
  }
  return mu;
}

struct Truth {
  std::vector<double> mu, tx, ty, rx, ry;
};

std::vector<double> central_difference(const std::vector<double>& plus, const std::vector<double>& minus, double h) {
  std::vector<double> d(plus.size());
  for (size_t i = 0; i < plus.size(); ++i) d[i] = (plus[i] - minus[i]) / (2.0 * h);
  return d;
}

Truth truth_of(bool occluded, const Site& s) {
  const double h = k_fd_step;
  Truth tr;
  tr.mu = truth_mu(occluded, s.x, s, s.n);
  tr.tx = central_difference(truth_mu(occluded, s.x + h * s.t, s, s.n), truth_mu(occluded, s.x - h * s.t, s, s.n), h);
  tr.ty = central_difference(truth_mu(occluded, s.x + h * s.b, s, s.n), truth_mu(occluded, s.x - h * s.b, s, s.n), h);
  auto tilt = [&](const dvec3& axis, double a) { return std::cos(a) * s.n + std::sin(a) * axis; };
  tr.rx = central_difference(truth_mu(occluded, s.x, s, tilt(s.t, h)), truth_mu(occluded, s.x, s, tilt(s.t, -h)), h);
  tr.ry = central_difference(truth_mu(occluded, s.x, s, tilt(s.b, h)), truth_mu(occluded, s.x, s, tilt(s.b, -h)), h);
  return tr;
}

// The gather: cell (j, k)'s sample direction and what its ray sees (the occluder first, black;
// with `naive` its hits report the distance to the emitter's plane behind, as an
// occlusion-unaware estimate would).
void gather(bool occluded, bool naive, const Site& s, uint32_t m, uint32_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  t_strata.assign(size_t(m) * n, glm::vec4(0.0f));
  t_dirs.assign(size_t(m) * n, glm::vec3(0.0f));
  for (uint32_t j = 0; j < m; ++j)
    for (uint32_t k = 0; k < n; ++k) {
      glm::vec3 d = sample_cosine_stratum(j, k, m, n, vec2(unit(rng), unit(rng)));
      dvec3 w = glm::normalize(s.t * double(d.x) + s.b * double(d.y) + s.n * double(d.z));
      glm::vec4 v(0.0f, 0.0f, 0.0f, k_escaped);
      double e = intersect(k_emitter, s.x, w);
      double o = occluded ? intersect(k_occluder, s.x, w) : -1.0;
      if (o > 0.0) {
        double behind = glm::dot(k_emitter.v[0] - s.x, dvec3(0, 0, 1)) / glm::dot(w, dvec3(0, 0, 1));
        v = glm::vec4(0.0f, 0.0f, 0.0f, float(naive ? behind : o));
      } else if (e > 0.0) {
        v = glm::vec4(k_radiance, float(e));
      }
      t_strata[j * n + k] = v;
      t_dirs[j * n + k] = d;
    }
}

struct Estimate {
  std::vector<double> mu, tx, ty, rx, ry;  // the green channel over L's green (0.5)
};

Estimate mean_estimate(bool occluded, bool naive, const Site& s, uint32_t m, uint32_t n) {
  uint32_t count = hsh_count(k_order);
  Estimate e{std::vector<double>(count), std::vector<double>(count), std::vector<double>(count),
             std::vector<double>(count), std::vector<double>(count)};
  for (uint32_t seed = 1; seed <= k_seeds; ++seed) {
    gather(occluded, naive, s, m, n, seed);
    for (int l = 0; l < int(k_order); ++l)
      for (int mm = -l; mm <= l; ++mm) {
        RcCoefficient c = icvk::cpu_rc_coefficient(t_strata, t_dirs, m, n, l, mm);
        uint32_t i = hsh_index(l, mm);
        double g = 1.0 / (double(k_seeds) * double(k_radiance.y));
        e.mu[i] += double(c.mu.y) * g;
        e.tx[i] += double(c.trans_x.y) * g;
        e.ty[i] += double(c.trans_y.y) * g;
        e.rx[i] += double(c.rot_x.y) * g;
        e.ry[i] += double(c.rot_y.y) * g;
      }
  }
  return e;
}

// |est - truth| / |truth| over all coefficients (and both axes for gradients).
double rel(const std::vector<double>& ea, const std::vector<double>& eb, const std::vector<double>& ta,
           const std::vector<double>& tb) {
  double num = 0.0, den = 0.0;
  for (size_t i = 0; i < ta.size(); ++i) {
    num += (ea[i] - ta[i]) * (ea[i] - ta[i]) + (eb[i] - tb[i]) * (eb[i] - tb[i]);
    den += ta[i] * ta[i] + tb[i] * tb[i];
  }
  return std::sqrt(num / den);
}

struct Case {
  const char* name;
  dvec3 normal;
  bool occluded;
};
const std::array<Case, 4> k_cases = {{{"up", {0, 0, 1}, false},
                                     {"tilted", {0.3, -0.2, 1.0}, false},
                                     {"up occluded", {0, 0, 1}, true},
                                     {"tilted occluded", {0.3, -0.2, 1.0}, true}}};
struct Strata {
  uint32_t m, n;
};
const std::array<Strata, 4> k_strata = {{{8, 25}, {16, 50}, {32, 100}, {64, 200}}};

TEST(RcRecord, CoefficientsAndGradientsConvergeToTheTruth) {
  for (const Case& cs : k_cases) {
    const Site s = make_site(cs.normal);
    const Truth t = truth_of(cs.occluded, s);
    std::array<double, 3> first{}, last{};
    for (size_t i = 0; i < k_strata.size(); ++i) {
      const Estimate e = mean_estimate(cs.occluded, false, s, k_strata[i].m, k_strata[i].n);
      std::array<double, 3> err = {rel(e.mu, e.mu, t.mu, t.mu), rel(e.tx, e.ty, t.tx, t.ty), rel(e.rx, e.ry, t.rx, t.ry)};
      std::printf("  %-16s %2u x %3u: mu %.4f  trans %.4f  rot %.4f (relative, order %u)\n", cs.name, k_strata[i].m,
                  k_strata[i].n, err[0], err[1], err[2], k_order);
      if (i == 0) first = err;
      last = err;
    }
    // Measured at 64 x 200 (8 seeds) when set: mu <= 0.23 %, trans <= 1.8 %, rot <= 0.33 %.
    EXPECT_LT(last[0], 0.005) << cs.name;
    EXPECT_LT(last[1], 0.06) << cs.name;
    EXPECT_LT(last[2], 0.03) << cs.name;
    EXPECT_LT(last[1], 0.5 * first[1]) << cs.name;
  }
}

TEST(RcRecord, TranslationalGradientsAreOcclusionAware) {
  for (const Case& cs : k_cases) {
    if (!cs.occluded) continue;
    const Site s = make_site(cs.normal);
    const Truth t = truth_of(true, s);
    const Estimate aware = mean_estimate(true, false, s, 32, 100);
    const Estimate naive = mean_estimate(true, true, s, 32, 100);
    double ea = rel(aware.tx, aware.ty, t.tx, t.ty), en = rel(naive.tx, naive.ty, t.tx, t.ty);
    std::printf("  %-16s trans error %.4f with the occluder's distances, %.4f with the emitter's\n", cs.name, ea, en);
    EXPECT_GT(en, 3.0 * ea) << cs.name;
  }
}

TEST(RcRecord, FirstCoefficientIsTheIrradianceOverSqrt2Pi) {
  // Against Lambert's closed form for E and its finite difference: the record's E / sqrt(2 pi).
  const Site s = make_site({0.3, -0.2, 1.0});
  const double e = icvk::test::projected_solid_angle(k_emitter, s.x, s.n);
  const double h = k_fd_step;
  const double ex = (icvk::test::projected_solid_angle(k_emitter, s.x + h * s.t, s.n) -
                     icvk::test::projected_solid_angle(k_emitter, s.x - h * s.t, s.n)) / (2.0 * h);
  const Truth t = truth_of(false, s);
  const double root = std::sqrt(2.0 * std::numbers::pi);
  EXPECT_NEAR(t.mu[0] * root, e, 1e-6 * e);  // H_0^0 is a float
  EXPECT_NEAR(t.tx[0] * root, ex, 1e-5 * std::abs(ex) + 1e-9);
  const Estimate est = mean_estimate(false, false, s, 64, 200);
  EXPECT_NEAR(hsh_irradiance(float(est.mu[0])), e, 0.005 * e);
}

// Coefficient (0, 0) against the irradiance record's own sums (ic_gradients.h, through the CPU twin)
// over the same strata: E, the translational gradient and the rotational gradient, each over sqrt(2 pi).
TEST(RcRecord, FirstCoefficientEqualsTheIrradianceRecordsSums) {
  constexpr uint32_t k_m = 16, k_n = 50;
  const Site s = make_site({0.3, -0.2, 1.0});
  gather(true, false, s, k_m, k_n, 3);
  const icvk::StrataSums sums = icvk::cpu_ic_sums(t_strata, t_dirs, k_m, k_n);
  const RcCoefficient c = icvk::cpu_rc_coefficient(t_strata, t_dirs, k_m, k_n, 0, 0);
  const float root = std::sqrt(k_two_pi), scale = k_pi / float(k_m * k_n);
  auto near = [](float a, float b) { EXPECT_NEAR(a, b, 1e-5f * std::max(1.0f, std::abs(b))); };
  for (int ch = 0; ch < 3; ++ch) {
    near(c.mu[ch] * root, sums.irradiance[ch] * scale);
    glm::vec3 trans = sums.trans[ch];
    glm::vec3 rot = sums.rot[ch] * scale;
    near(c.trans_x[ch] * root, trans.x);
    near(c.trans_y[ch] * root, trans.y);
    // The irradiance record's rotational gradient is int L (n x w) = (-int L w_y, int L w_x, 0).
    near(-c.rot_y[ch] * root, rot.x);
    near(c.rot_x[ch] * root, rot.y);
  }
  EXPECT_GT(std::abs(sums.trans[1].x) + std::abs(sums.trans[1].y), 0.01f);  // the occluder makes it non-trivial
}

// The true light a glossy BSDF reflects towards wo (query frame f) at x: the area integral over the
// emitter, less the occluder's (its silhouette lies inside the emitter's), of L f cos_x cos_y / r^2.
double truth_reflected(bool occluded, const dvec3& x, const Site& f, const Bsdf& b, glm::vec3 wo) {
  auto over = [&](const Quad& q) {
    double sum = 0.0;
    for_each_quad_node(q, x, 8, [&](const dvec3& w, double g) {
      glm::vec3 local = local_of(f, w);
      if (local.z > 0.0f) sum += double(luminance(bsdf_eval(b, wo, local) * k_radiance)) * double(local.z) * g;
    });
    return sum;
  };
  double l = over(k_emitter);
  if (occluded) l -= over(k_occluder);
  return l;
}

TEST(RcRecord, InterpolatedRecordsGiveTheReflectedLight) {
  constexpr uint32_t k_m = 32, k_n = 100, k_order6 = 6;
  GpuMaterial mat{};
  mat.flags = k_material_conductor;
  mat.specular = vec3(0.95f, 0.64f, 0.54f);
  mat.roughness = 0.5f;
  icvk::BsdfTableShape shape;
  shape.order = k_order6;
  shape.roughness_lo = shape.roughness_hi = mat.roughness;
  const icvk::BsdfTable table = icvk::tabulate_bsdf(mat, k_feature_glossy, shape);
  const icvk::TiltTable tilts = icvk::tabulate_tilts(k_order6, 16, 0.785398163f, 32);
  const Bsdf b = material_bsdf(k_feature_glossy, mat);

  // The query: below the emitter's edge, its normal 8 degrees off the records'; four records
  // around it 0.082-0.126 away, normals up.
  const dvec3 xq(0.02, 0.04, 0.0);
  const Site q = make_site({std::sin(0.14), 0.0, std::cos(0.14)});
  const glm::vec3 wo = glm::normalize(glm::vec3(-0.4f, 0.3f, 0.8f));
  const std::array<dvec3, 4> sites = {{{0.1, 0.0, 0.0}, {-0.1, 0.0, 0.0}, {0.0, 0.12, 0.0}, {0.0, -0.08, 0.0}}};
  for (bool occluded : {false, true}) {
    const double truth = truth_reflected(occluded, xq, Site{xq, q.t, q.b, q.n}, b, wo);
    double sum_w = 0.0, with_all = 0.0, without_trans = 0.0, without_any = 0.0;
    for (const dvec3& p : sites) {
      Site r = make_site({0.0, 0.0, 1.0});
      r.x = p;
      // Coefficients from the mean of 4 gathers (the test is of the interpolation, not the noise).
      icvk::RecordCoefficients rec;
      constexpr uint32_t k_gathers = 4;
      for (uint32_t seed = 1; seed <= k_gathers; ++seed) {
        gather(occluded, false, r, k_m, k_n, seed);
        for (int l = 0; l < int(k_order6); ++l)
          for (int mm = -l; mm <= l; ++mm) {
            RcCoefficient c = icvk::cpu_rc_coefficient(t_strata, t_dirs, k_m, k_n, l, mm);
            uint32_t i = hsh_index(l, mm);
            float g = 1.0f / float(k_gathers);
            rec.mu[i] += c.mu * g;
            rec.trans_x[i] += c.trans_x * g;
            rec.trans_y[i] += c.trans_y * g;
            rec.rot_x[i] += c.rot_x * g;
            rec.rot_y[i] += c.rot_y * g;
          }
      }
      const glm::mat3 fr(glm::vec3(r.t), glm::vec3(r.b), glm::vec3(r.n));
      const glm::mat3 fq(glm::vec3(q.t), glm::vec3(q.b), glm::vec3(q.n));
      const glm::vec2 offset(float(glm::dot(xq - p, r.t)), float(glm::dot(xq - p, r.b)));
      // No gradients at all: the record's mu as it is (rc_cosine_mu scales it by n_z, hence the
      // division), turned into the query's frame.
      icvk::RecordCoefficients bare = rec;
      const float nz = float(glm::dot(r.n, q.n));
      for (uint32_t i = 0; i < k_hsh_max_count; ++i) {
        bare.trans_x[i] = bare.trans_y[i] = bare.rot_x[i] = bare.rot_y[i] = glm::vec3(0.0f);
        bare.mu[i] = rec.mu[i] / nz;
      }
      icvk::RecordCoefficients no_trans = rec;  // the cosine's change, no extrapolation
      for (uint32_t i = 0; i < k_hsh_max_count; ++i) no_trans.trans_x[i] = no_trans.trans_y[i] = glm::vec3(0.0f);
      // Ward's weight with the record's harmonic-mean distance ~ the emitter's height.
      const double w = 1.0 / (glm::length(xq - p) / 1.0 + std::sqrt(std::max(0.0, 1.0 - glm::dot(q.n, r.n))));
      sum_w += w;
      with_all += w * luminance(icvk::rotated_reflected(table, tilts, mat.roughness, wo, rec, fr, fq, offset));
      without_trans += w * luminance(icvk::rotated_reflected(table, tilts, mat.roughness, wo, no_trans, fr, fq, offset));
      without_any += w * luminance(icvk::rotated_reflected(table, tilts, mat.roughness, wo, bare, fr, fq, offset));
    }
    with_all /= sum_w;
    without_trans /= sum_w;
    without_any /= sum_w;
    std::printf("  %s: truth %.5f; interpolated with both gradients %+.2f%%, rotational only %+.2f%%, none %+.2f%%\n",
                occluded ? "half occluded" : "open", truth, 100.0 * (with_all - truth) / truth,
                100.0 * (without_trans - truth) / truth, 100.0 * (without_any - truth) / truth);
    EXPECT_LT(std::abs(with_all - truth), 0.03 * truth) << occluded;
    EXPECT_LT(std::abs(with_all - truth), 0.5 * std::abs(without_any - truth)) << occluded;
  }
}

}  // namespace
