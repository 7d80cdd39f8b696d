// Ward & Heckbert irradiance gradients (shaders/shared/ic_gradients.h), through the CPU entry point
// cpu_record_from (src/ic/cpu_cache.h), against Lambert's closed form for polygonal emitters.
//
// Scene: a record at the origin (normal +z, or tilted), a square emitter of side 1 at height 1 off
// to the side, and in half the cases a black square occluder of side 0.2 at height 0.5 whose
// silhouette lies well inside the emitter. The radiance callback ray-casts both squares
// analytically and reports the hit distance. Ground truth:
//   projected solid angle of a convex polygon  Phi = 1/2 |sum_i beta_i (n . Gamma_i)|   (Lambert)
//   E = L (Phi_emitter - Phi_occluder),
// and its exact gradients by central differences of that closed form, in double precision:
//   grad_t E = t dE/dt + b dE/db          (x moved in its tangent plane, n kept),
//   grad_r E = t dE/da_t + b dE/da_b      (n rotated by the angle a about t and about b), so that
//   E(n') ~ E + (n x n') . grad_r E       (the convention ic_gradients.h documents, = int L (n x w) dw).
// IcGradient.TruthConventions checks those conventions of the truth first, by finite differences
// along directions the assembly never used.
//
// (A side-0.3 occluder centred on the line to the emitter's centre, the first scene tried, makes
// the occluder's translational gradient cancel the emitter's to 2% of it, |grad_t| = 0.013: relative
// errors of that case measure nothing. Side 0.2 leaves |grad_t| = 0.30, half the unoccluded 0.60,
// so the occluder's share is large and the occlusion-aware distances matter.)
//
// Every test prints its measured errors (and records them as test properties).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <numbers>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "ic/cpu_cache.h"
#include "shared/frame.h"
#include "shared/types.h"
#include "support/analytic_quads.h"

namespace {
using glm::dvec3;
using icvk::test::Quad;
using icvk::test::horizontal_square;
using icvk::test::intersect;
using icvk::test::projected_solid_angle;

// ---------------------------------------------------------------------------------------------
// Tolerances. The errors measured when they were set (16 seeds averaged, the finest stratification
// 64 x 200) are in the comments; every test prints its own.

// Irradiance against Lambert at the finest stratification (measured <= 0.12%).
constexpr double k_irradiance_rel_tolerance = 0.01;
// Rotational gradient, |est - truth| / |truth| at the finest stratification (measured <= 0.2%).
constexpr double k_rot_rel_tolerance = 0.02;
// Translational gradient, |est - truth| / |truth| at the finest stratification (measured <= 2.3%).
// First order; the worst case (tilted+occluder) measured 13% at 8 x 25, 8.1% at 16 x 50, 4.3% at
// 40 x 40, 6.0% at 32 x 100, 2.3% at 64 x 200 (and, with 64 seeds, 1.0% at 128 x 400).
constexpr double k_trans_rel_tolerance = 0.05;
// The finest translational error is at most this fraction of the coarsest (measured <= 0.17).
constexpr double k_trans_convergence_ratio = 0.5;
// An occlusion-unaware estimate (occluder hits report the emitter's distance behind them) is off by
// at least this much (measured 0.46 to 0.55 at every stratification): the test can tell.
constexpr double k_naive_min_rel_error = 0.3;
// Direction traps: dot(est, truth) > k_direction_cos |est| |truth|.
constexpr double k_direction_cos = 0.9;
// The ring-wall trap at coarse M (2 x 25 unoccluded, 8 x 25 all cases): the estimate within this
// of the truth (measured <= 0.15), the ring sum from j = 2 (Mitsuba) beyond k_ring_bug_min_rel_error
// (measured >= 0.39).
constexpr double k_coarse_trans_rel_tolerance = 0.25;
constexpr double k_ring_bug_min_rel_error = 0.35;
// The double-precision transcription of eqs. 9 and 11 against the record's float sums (measured
// <= 1.3e-6).
constexpr double k_transcription_rel_tolerance = 1e-4;
// Constant radiance: E = pi L (float sums of MN ones are exact; pi / (MN) and the product round).
constexpr double k_constant_irradiance_rel_tolerance = 1e-5;
// Constant radiance: |grad_t| < this times E (the L differences are all exactly 0).
constexpr double k_constant_trans_rel_tolerance = 1e-4;
// Constant radiance: the normal component of grad_r, relative to |grad_r| (float frame rounding).
constexpr double k_constant_rot_normal_tolerance = 1e-5;
// Constant radiance: the median over k_constant_seeds records of |grad_r| / E, and |grad_r| / E of
// their mean. Not ~1e-4: eq. 9 weights each jittered sample by tan(theta), the jitter breaks the
// azimuthal symmetry that would cancel the terms, and the top ring's tan(theta) (cos^2 theta uniform
// in (0, 1/M)) has unbounded variance. Measured: median 1.7% (64 x 200) to 6.2% (8 x 25), single
// records up to 99% (8 x 25), 29% (40 x 40), 6% (64 x 200); the mean of 64 records <= 1.7%.
// Without the top ring's radiance a record's RMS drops to 0.1% - 1%: the horizon ring dominates.
constexpr double k_constant_rot_median_tolerance = 0.1;
constexpr double k_constant_rot_mean_tolerance = 0.03;
constexpr uint32_t k_constant_seeds = 64;

// Finite-difference step of the truth (truncation ~h^2 = 1e-8, rounding ~1e-16 / h = 1e-12).
constexpr double k_fd_step = 1e-4;
// The truth's convention checks: a first-order prediction over a step k_check_step agrees with the
// closed form to O(k_check_step) relative (measured <= 0.25%).
constexpr double k_check_step = 1e-3;
constexpr double k_check_rel_tolerance = 1e-2;

constexpr float k_escaped = 1e30f;
// Records averaged per estimate (jitter noise; the bias is what converges).
constexpr uint32_t k_seeds = 16;

struct Strata {
  uint32_t m, n;
};
// Coarse to fine by number of strata (the kernel holds at most 1600; the CPU has no limit).
constexpr std::array<Strata, 5> k_strata = {{{8, 25}, {16, 50}, {40, 40}, {32, 100}, {64, 200}}};

// ---------------------------------------------------------------------------------------------
// Geometry.


// Distance from x along w to the plane of q (no bounds).
double plane_distance(const Quad& q, const dvec3& x, const dvec3& w) {
  const dvec3 nq = glm::cross(q.v[1] - q.v[0], q.v[2] - q.v[0]);
  return glm::dot(q.v[0] - x, nq) / glm::dot(w, nq);
}

const dvec3 k_emitter_centre(0.4, 0.2, 1.0);
const Quad k_emitter = horizontal_square(k_emitter_centre, 1.0);
// Its silhouette from the origin: the square of side 0.4 about (0.4, 0.2, 1), 0.3 inside the emitter.
const Quad k_occluder = horizontal_square(dvec3(0.2, 0.1, 0.5), 0.2);

struct Scene {
  bool occluded = false;
  glm::vec3 radiance{1.0f, 0.5f, 0.25f};
};

// E / L: the projected solid angle of the emitter less the occluder's.
double coverage(const Scene& sc, const dvec3& x, const dvec3& n) {
  double phi = projected_solid_angle(k_emitter, x, n);
  if (sc.occluded) phi -= projected_solid_angle(k_occluder, x, n);
  return phi;
}

// ---------------------------------------------------------------------------------------------
// The record's frame and the truth.

struct Site {
  glm::vec3 position;
  glm::vec3 normal;  // unit, float: the record's own normal
  dvec3 x, n, t, b;  // the same in double, with the record's tangent frame
};

Site make_site(const dvec3& normal) {
  Site s;
  s.position = glm::vec3(0.0f);
  s.normal = glm::vec3(glm::normalize(normal));
  glm::vec3 t, b;
  icvk::gpu::frame_from_normal(s.normal, t, b);
  s.x = dvec3(s.position);
  s.n = glm::normalize(dvec3(s.normal));
  // The record's frame, re-orthonormalized in double (frame_from_normal is orthonormal to ~1e-7).
  s.t = glm::normalize(dvec3(t) - glm::dot(dvec3(t), s.n) * s.n);
  s.b = glm::cross(s.n, s.t);
  return s;
}

// n rotated by the angle a about the unit axis k (k perpendicular to n).
dvec3 rotate(const dvec3& n, const dvec3& k, double a) { return std::cos(a) * n + std::sin(a) * glm::cross(k, n); }

// Truth per unit radiance.
struct Truth {
  double phi;   // E / L
  dvec3 trans;  // grad_t (E / L)
  dvec3 rot;    // grad_r (E / L)
};

Truth truth_of(const Scene& sc, const Site& s) {
  const double h = k_fd_step;
  auto d_move = [&](const dvec3& axis) {
    return (coverage(sc, s.x + h * axis, s.n) - coverage(sc, s.x - h * axis, s.n)) / (2.0 * h);
  };
  auto d_turn = [&](const dvec3& axis) {
    return (coverage(sc, s.x, rotate(s.n, axis, h)) - coverage(sc, s.x, rotate(s.n, axis, -h))) / (2.0 * h);
  };
  Truth t;
  t.phi = coverage(sc, s.x, s.n);
  t.trans = s.t * d_move(s.t) + s.b * d_move(s.b);
  t.rot = s.t * d_turn(s.t) + s.b * d_turn(s.b);
  return t;
}

// ---------------------------------------------------------------------------------------------
// The estimator.

using Radiance = std::function<glm::vec4(const glm::vec3&)>;

// Ray-casts the scene from the site: the occluder first (black, nearer), then the emitter, else
// escaped. With `naive_distances` an occluder hit reports the distance to the emitter's plane
// behind it instead of its own, as an occlusion-unaware estimator would see the walls.
Radiance scene_radiance(const Scene& sc, const Site& s, bool naive_distances = false) {
  return [sc, s, naive_distances](const glm::vec3& local) {
    const dvec3 w = glm::normalize(s.t * double(local.x) + s.b * double(local.y) + s.n * double(local.z));
    if (sc.occluded) {
      const double d = intersect(k_occluder, s.x, w);
      if (d > 0.0) return glm::vec4(0.0f, 0.0f, 0.0f, float(naive_distances ? plane_distance(k_emitter, s.x, w) : d));
    }
    const double d = intersect(k_emitter, s.x, w);
    if (d > 0.0) return glm::vec4(sc.radiance, float(d));
    return glm::vec4(0.0f, 0.0f, 0.0f, k_escaped);
  };
}

icvk::gpu::IcPush raw_push() {
  icvk::gpu::IcPush p{};
  p.accuracy = 0.2f;
  p.flags = 0;  // no radius fix-ups, no gradient cap: the gradients come back raw
  return p;
}

icvk::gpu::IcRecord record_of(const Radiance& radiance, const Site& s, Strata st, uint32_t seed) {
  return icvk::cpu_record_from(radiance, st.m, st.n, s.position, s.normal, 0u, seed, raw_push());
}

// A record's estimates, per channel, in double.
struct Estimate {
  std::array<double, 3> e{};
  std::array<dvec3, 3> rot{};
  std::array<dvec3, 3> trans{};
};

// The mean of the records of seeds 1 .. `seeds`.
Estimate mean_estimate(const Radiance& radiance, const Site& s, Strata st, uint32_t seeds) {
  Estimate mean;
  for (uint32_t seed = 1; seed <= seeds; ++seed) {
    const icvk::gpu::IcRecord r = record_of(radiance, s, st, seed);
    const std::array<double, 3> e = {r.irradiance.x, r.irradiance.y, r.irradiance.z};
    const std::array<dvec3, 3> rot = {dvec3(r.rot_grad_r), dvec3(r.rot_grad_g), dvec3(r.rot_grad_b)};
    const std::array<dvec3, 3> trans = {dvec3(r.trans_grad_r), dvec3(r.trans_grad_g), dvec3(r.trans_grad_b)};
    for (int c = 0; c < 3; ++c) {
      mean.e[c] += e[c] / double(seeds);
      mean.rot[c] += rot[c] / double(seeds);
      mean.trans[c] += trans[c] / double(seeds);
    }
  }
  return mean;
}

double rel_scalar(double est, double truth) { return std::abs(est - truth) / std::abs(truth); }
double rel_vector(const dvec3& est, const dvec3& truth) { return glm::length(est - truth) / glm::length(truth); }
double cosine(const dvec3& a, const dvec3& b) { return glm::dot(a, b) / (glm::length(a) * glm::length(b)); }

// Largest relative error over the three channels (the truth scaled by each channel's radiance).
double max_rel_e(const Estimate& e, const Truth& t, const glm::vec3& l) {
  double r = 0.0;
  for (int c = 0; c < 3; ++c) r = std::max(r, rel_scalar(e.e[c], l[c] * t.phi));
  return r;
}
double max_rel_rot(const Estimate& e, const Truth& t, const glm::vec3& l) {
  double r = 0.0;
  for (int c = 0; c < 3; ++c) r = std::max(r, rel_vector(e.rot[c], double(l[c]) * t.rot));
  return r;
}
double max_rel_trans(const Estimate& e, const Truth& t, const glm::vec3& l) {
  double r = 0.0;
  for (int c = 0; c < 3; ++c) r = std::max(r, rel_vector(e.trans[c], double(l[c]) * t.trans));
  return r;
}

struct Case {
  const char* name;
  dvec3 normal;
  bool occluded;
};
// The tilted normal keeps both squares well above the horizon (every vertex within 45 degrees of it).
const std::array<Case, 4> k_cases = {{{"flat", {0.0, 0.0, 1.0}, false},
                                      {"tilted", {0.2, -0.1, 1.0}, false},
                                      {"flat+occluder", {0.0, 0.0, 1.0}, true},
                                      {"tilted+occluder", {0.2, -0.1, 1.0}, true}}};

std::string strata_name(Strata st) { return std::to_string(st.m) + "x" + std::to_string(st.n); }

void report(const std::string& key, double value) { ::testing::Test::RecordProperty(key, std::to_string(value)); }

// Relative error of one quantity at every stratification, coarse to fine.
using ErrorFn = double (*)(const Estimate&, const Truth&, const glm::vec3&);
std::array<double, k_strata.size()> errors_per_strata(const Case& cs, ErrorFn fn, const char* what) {
  const Scene sc{cs.occluded};
  const Site s = make_site(cs.normal);
  const Truth t = truth_of(sc, s);
  const Radiance radiance = scene_radiance(sc, s);
  std::array<double, k_strata.size()> err{};
  for (size_t i = 0; i < k_strata.size(); ++i) {
    const Strata st = k_strata[i];
    err[i] = fn(mean_estimate(radiance, s, st, k_seeds), t, sc.radiance);
    std::printf("  %-6s %-16s M=%2u N=%3u (%5u strata): rel err %.5f\n", what, cs.name, st.m, st.n, st.m * st.n,
                err[i]);
    report(std::string(what) + "." + cs.name + "." + strata_name(st), err[i]);
  }
  return err;
}

// ---------------------------------------------------------------------------------------------
// A double-precision transcription of W&H eqs. 9 and 11 on the strata a record saw, with the two
// peer bugs as switches: the ring sum from j = first_ring (1: the paper; 2: Mitsuba's `j > 1`), and
// the rotational sign (+1: int L (n x w) dw; -1: the rtx-pathtracer sign). Red channel only.

struct Captured {
  std::vector<glm::vec3> dirs;
  std::vector<glm::vec4> strata;
};

// The record of `radiance`, with the strata it saw (cpu_record_from asks in order s = j N + k).
icvk::gpu::IcRecord record_capturing(const Radiance& radiance, const Site& s, Strata st, uint32_t seed, Captured& cap) {
  cap.dirs.clear();
  cap.strata.clear();
  const Radiance wrapped = [&](const glm::vec3& d) {
    const glm::vec4 v = radiance(d);
    cap.dirs.push_back(d);
    cap.strata.push_back(v);
    return v;
  };
  return record_of(wrapped, s, st, seed);
}

struct Transcribed {
  dvec3 rot;
  dvec3 trans;
};

Transcribed transcribe(const Captured& cap, const Site& s, Strata st, uint32_t first_ring, double rot_sign) {
  const uint32_t m = st.m, n = st.n;
  const double pi = std::numbers::pi;
  auto l = [&](uint32_t j, uint32_t k) { return double(cap.strata[j * n + k].x); };
  auto r = [&](uint32_t j, uint32_t k) { return double(cap.strata[j * n + k].w); };
  dvec3 rot(0.0), trans(0.0);
  for (uint32_t i = 0; i < m * n; ++i) {
    const dvec3 d(cap.dirs[i]);
    rot += rot_sign * double(cap.strata[i].x) * dvec3(-d.y, d.x, 0.0) / d.z;
  }
  rot *= pi / double(m * n);
  for (uint32_t k = 0; k < n; ++k) {
    const double phi_c = 2.0 * pi * (k + 0.5) / n, phi_lo = 2.0 * pi * k / n;
    const dvec3 u(std::cos(phi_c), std::sin(phi_c), 0.0);
    const dvec3 v(-std::sin(phi_lo), std::cos(phi_lo), 0.0);
    const uint32_t kl = k == 0 ? n - 1 : k - 1;
    for (uint32_t j = first_ring; j < m; ++j) {
      const double sin_lo = std::sqrt(double(j) / m), cos2_lo = 1.0 - double(j) / m;
      trans += u * (2.0 * pi / n) * sin_lo * cos2_lo * (l(j, k) - l(j - 1, k)) / std::min(r(j, k), r(j - 1, k));
    }
    for (uint32_t j = 0; j < m; ++j) {
      const double sin_lo = std::sqrt(double(j) / m), sin_hi = std::sqrt(double(j + 1) / m);
      trans += v * (sin_hi - sin_lo) * (l(j, k) - l(j, kl)) / std::min(r(j, k), r(j, kl));
    }
  }
  return {s.t * rot.x + s.b * rot.y + s.n * rot.z, s.t * trans.x + s.b * trans.y + s.n * trans.z};
}

// ---------------------------------------------------------------------------------------------

// The truth's conventions: E(n') - E(n) against (n x n') . grad_r and E(x + d) - E(x) against
// d . grad_t, along directions that are neither t nor b; and the sign: tilting n toward the
// emitter raises E, and (n x n') . grad_r says so.
TEST(IcGradient, TruthConventions) {
  for (const Case& cs : k_cases) {
    const Scene sc{cs.occluded};
    const Site s = make_site(cs.normal);
    const Truth t = truth_of(sc, s);
    const dvec3 axis = glm::normalize(0.6 * s.t - 0.8 * s.b);
    const dvec3 n2 = rotate(s.n, axis, k_check_step);
    const double d_rot = coverage(sc, s.x, n2) - t.phi;
    const double pred_rot = glm::dot(glm::cross(s.n, n2), t.rot);
    const dvec3 d = k_check_step * glm::normalize(0.3 * s.t + 0.9 * s.b);
    const double d_trans = coverage(sc, s.x + d, s.n) - t.phi;
    const double pred_trans = glm::dot(d, t.trans);
    std::printf("  %-16s E/L=%.6f |grad_r|/L=%.5f |grad_t|/L=%.5f  turn: dE=%.4e pred=%.4e  move: dE=%.4e pred=%.4e\n",
                cs.name, t.phi, glm::length(t.rot), glm::length(t.trans), d_rot, pred_rot, d_trans, pred_trans);
    EXPECT_NEAR(pred_rot, d_rot, k_check_rel_tolerance * std::abs(d_rot)) << cs.name;
    EXPECT_NEAR(pred_trans, d_trans, k_check_rel_tolerance * std::abs(d_trans)) << cs.name;
    const dvec3 c = glm::normalize(k_emitter_centre - s.x);
    const dvec3 toward = glm::normalize(c - glm::dot(c, s.n) * s.n);
    const dvec3 n3 = rotate(s.n, glm::cross(s.n, toward), k_check_step);  // n turned toward the emitter
    EXPECT_GT(coverage(sc, s.x, n3), t.phi) << cs.name;
    EXPECT_GT(glm::dot(glm::cross(s.n, n3), t.rot), 0.0) << cs.name;
  }
}

TEST(IcGradient, IrradianceConvergesToLambert) {
  for (const Case& cs : k_cases) {
    const auto err = errors_per_strata(cs, max_rel_e, "E");
    EXPECT_LT(err.back(), k_irradiance_rel_tolerance) << cs.name;
  }
}

TEST(IcGradient, RotationalGradientConverges) {
  for (const Case& cs : k_cases) {
    const auto err = errors_per_strata(cs, max_rel_rot, "grad_r");
    EXPECT_LT(err.back(), k_rot_rel_tolerance) << cs.name;
    EXPECT_LT(err.back(), err.front()) << cs.name;
  }
}

TEST(IcGradient, TranslationalGradientConverges) {
  for (const Case& cs : k_cases) {
    const auto err = errors_per_strata(cs, max_rel_trans, "grad_t");
    EXPECT_LT(err.back(), k_trans_rel_tolerance) << cs.name;
    EXPECT_LT(err.back(), k_trans_convergence_ratio * err.front()) << cs.name;
  }
}

// The min of neighbouring distances moves the occluder's silhouette with the occluder: with the
// occluder's own distances the estimate matches the truth, with the emitter's distance behind it
// (what an occlusion-unaware estimator sees) it is off by about the occluder's share.
TEST(IcGradient, TranslationalGradientIsOcclusionAware) {
  for (const Case& cs : k_cases) {
    if (!cs.occluded) continue;
    const Scene sc{cs.occluded};
    const Site s = make_site(cs.normal);
    const Truth t = truth_of(sc, s);
    const Radiance aware = scene_radiance(sc, s);
    const Radiance naive = scene_radiance(sc, s, true);
    for (const Strata st : k_strata) {
      const double e_aware = max_rel_trans(mean_estimate(aware, s, st, k_seeds), t, sc.radiance);
      const double e_naive = max_rel_trans(mean_estimate(naive, s, st, k_seeds), t, sc.radiance);
      std::printf("  grad_t %-16s M=%2u N=%3u: rel err %.5f with the occluder's distances, %.5f with the emitter's\n",
                  cs.name, st.m, st.n, e_aware, e_naive);
      report(std::string("aware.") + cs.name + "." + strata_name(st), e_aware);
      report(std::string("naive.") + cs.name + "." + strata_name(st), e_naive);
      EXPECT_GT(e_naive, k_naive_min_rel_error) << cs.name << " " << strata_name(st);
      if (st.m == k_strata.back().m && st.n == k_strata.back().n) {
        EXPECT_LT(e_aware, k_trans_rel_tolerance) << cs.name;
      }
    }
  }
}

// Trap for the rtx-pathtracer sign: the rotational gradient points along +truth (every single record
// at 8 x 25 and 32 x 100, the mean of k_seeds records at 2 x 25, where one record of the occluded
// scene is too coarse to point anywhere in particular), and extrapolating E to a normal turned
// toward the emitter raises it; the flipped sign (transcription, rot_sign = -1) points the other way.
TEST(IcGradient, TrapRotationalGradientSign) {
  for (const Case& cs : k_cases) {
    const Scene sc{cs.occluded};
    const Site s = make_site(cs.normal);
    const Truth t = truth_of(sc, s);
    const Radiance radiance = scene_radiance(sc, s);
    const dvec3 c = glm::normalize(k_emitter_centre - s.x);
    const dvec3 toward = glm::normalize(c - glm::dot(c, s.n) * s.n);
    const dvec3 n2 = rotate(s.n, glm::cross(s.n, toward), 0.05);
    const double true_change = coverage(sc, s.x, n2) - t.phi;
    ASSERT_GT(true_change, 0.0) << cs.name;
    for (const Strata st : {Strata{2, 25}, Strata{8, 25}, Strata{32, 100}}) {
      const bool per_record = st.m > 2;
      double worst = 1.0;
      dvec3 mean(0.0), mean_flipped(0.0);
      for (uint32_t seed = 1; seed <= k_seeds; ++seed) {
        Captured cap;
        const icvk::gpu::IcRecord r = record_capturing(radiance, s, st, seed, cap);
        const dvec3 est(r.rot_grad_r);
        mean += est / double(k_seeds);
        mean_flipped += transcribe(cap, s, st, 1, -1.0).rot / double(k_seeds);
        worst = std::min(worst, cosine(est, t.rot));
        if (per_record) {
          EXPECT_GT(cosine(est, t.rot), k_direction_cos) << cs.name << " " << strata_name(st) << " seed " << seed;
          EXPECT_GT(glm::dot(glm::cross(s.n, n2), est), 0.0) << cs.name << " " << strata_name(st) << " seed " << seed;
        }
      }
      std::printf(
          "  grad_r %-16s M=%2u N=%3u: cos(est, truth) %.5f for the mean of %u records, worst single %.5f; "
          "flipped sign %.5f\n",
          cs.name, st.m, st.n, cosine(mean, t.rot), k_seeds, worst, cosine(mean_flipped, t.rot));
      report(std::string("rot_cos.") + cs.name + "." + strata_name(st), cosine(mean, t.rot));
      EXPECT_GT(cosine(mean, t.rot), k_direction_cos) << cs.name << " " << strata_name(st);
      EXPECT_GT(glm::dot(glm::cross(s.n, n2), mean), 0.0) << cs.name << " " << strata_name(st);
      EXPECT_LT(cosine(mean_flipped, t.rot), -k_direction_cos) << cs.name << " " << strata_name(st);
    }
  }
}

// Trap for Mitsuba's `j > 1`: the record matches a double transcription of eq. 11 whose ring sum
// starts at j = 1; at coarse M (where the j = 1 wall crosses the emitter) that estimate has the
// right direction and size, and the same transcription from j = 2 does not.
TEST(IcGradient, TrapFirstRingWall) {
  struct Trap {
    Strata st;
    bool with_occluder;  // at 2 x 25 the occluder and the emitter's edges share cells: too coarse
  };
  for (const Trap trap : {Trap{{2, 25}, false}, Trap{{8, 25}, true}}) {
    for (const Case& cs : k_cases) {
      if (cs.occluded && !trap.with_occluder) continue;
      const Scene sc{cs.occluded};
      const Site s = make_site(cs.normal);
      const Truth t = truth_of(sc, s);
      const Radiance radiance = scene_radiance(sc, s);
      const Strata st = trap.st;
      dvec3 rec(0.0), from1(0.0), from2(0.0);
      double agree = 0.0;
      for (uint32_t seed = 1; seed <= k_seeds; ++seed) {
        Captured cap;
        const icvk::gpu::IcRecord r = record_capturing(radiance, s, st, seed, cap);
        const Transcribed a = transcribe(cap, s, st, 1, 1.0);
        const Transcribed b = transcribe(cap, s, st, 2, 1.0);
        agree = std::max({agree, rel_vector(dvec3(r.trans_grad_r), a.trans), rel_vector(dvec3(r.rot_grad_r), a.rot)});
        rec += dvec3(r.trans_grad_r) / double(k_seeds);
        from1 += a.trans / double(k_seeds);
        from2 += b.trans / double(k_seeds);
      }
      const double err = rel_vector(rec, t.trans), err2 = rel_vector(from2, t.trans);
      std::printf(
          "  grad_t %-16s M=%u N=%u: record vs transcription %.2e; record cos %.5f err %.4f; "
          "ring sum from j=2: cos %.5f err %.4f\n",
          cs.name, st.m, st.n, agree, cosine(rec, t.trans), err, cosine(from2, t.trans), err2);
      report(std::string("ring_trap.") + cs.name + "." + strata_name(st), err);
      report(std::string("ring_trap_j2.") + cs.name + "." + strata_name(st), err2);
      EXPECT_LT(agree, k_transcription_rel_tolerance) << cs.name << " " << strata_name(st);
      EXPECT_GT(cosine(rec, t.trans), k_direction_cos) << cs.name << " " << strata_name(st);
      EXPECT_LT(err, k_coarse_trans_rel_tolerance) << cs.name << " " << strata_name(st);
      EXPECT_GT(err2, k_ring_bug_min_rel_error) << cs.name << " " << strata_name(st);
    }
  }
}

// A uniform sky (every ray escapes): E = pi L, no translational gradient, and a rotational
// gradient in the tangent plane that is only jitter noise (see k_constant_rot_median_tolerance).
TEST(IcGradient, ConstantRadiance) {
  const glm::vec3 l(1.0f, 0.5f, 0.25f);
  const Radiance sky = [l](const glm::vec3&) { return glm::vec4(l, k_escaped); };
  for (const Case& cs : k_cases) {
    if (cs.occluded) continue;
    const Site s = make_site(cs.normal);
    for (const Strata st : k_strata) {
      double e_err = 0.0, trans = 0.0, rot_normal = 0.0;
      std::vector<double> rot;  // |grad_r| / E per record and channel
      std::array<dvec3, 3> rot_mean{};
      for (uint32_t seed = 1; seed <= k_constant_seeds; ++seed) {
        const icvk::gpu::IcRecord r = record_of(sky, s, st, seed);
        const std::array<glm::vec3, 3> g_rot = {r.rot_grad_r, r.rot_grad_g, r.rot_grad_b};
        const std::array<glm::vec3, 3> g_trans = {r.trans_grad_r, r.trans_grad_g, r.trans_grad_b};
        for (int c = 0; c < 3; ++c) {
          const double e = std::numbers::pi * l[c];
          e_err = std::max(e_err, rel_scalar(r.irradiance[c], e));
          trans = std::max(trans, glm::length(dvec3(g_trans[c])) / e);
          rot.push_back(glm::length(dvec3(g_rot[c])) / e);
          rot_normal = std::max(rot_normal, std::abs(glm::dot(dvec3(g_rot[c]), s.n)) / glm::length(dvec3(g_rot[c])));
          rot_mean[c] += dvec3(g_rot[c]) / (e * k_constant_seeds);
        }
      }
      std::sort(rot.begin(), rot.end());
      const double rot_median = rot[rot.size() / 2], rot_max = rot.back();
      const double rot_of_mean =
          std::max({glm::length(rot_mean[0]), glm::length(rot_mean[1]), glm::length(rot_mean[2])});
      std::printf(
          "  %-6s M=%2u N=%3u: E rel err %.2e, |grad_t|/E %.2e; |grad_r|/E median %.4f max %.4f over %u records, "
          "of their mean %.4f, normal part %.1e\n",
          cs.name, st.m, st.n, e_err, trans, rot_median, rot_max, k_constant_seeds, rot_of_mean, rot_normal);
      report(std::string("constant_rot_median.") + cs.name + "." + strata_name(st), rot_median);
      report(std::string("constant_rot_max.") + cs.name + "." + strata_name(st), rot_max);
      EXPECT_LT(e_err, k_constant_irradiance_rel_tolerance) << cs.name << " " << strata_name(st);
      EXPECT_LT(trans, k_constant_trans_rel_tolerance) << cs.name << " " << strata_name(st);
      EXPECT_LT(rot_normal, k_constant_rot_normal_tolerance) << cs.name << " " << strata_name(st);
      EXPECT_LT(rot_median, k_constant_rot_median_tolerance) << cs.name << " " << strata_name(st);
      EXPECT_LT(rot_of_mean, k_constant_rot_mean_tolerance) << cs.name << " " << strata_name(st);
    }
  }
}

}  // namespace
