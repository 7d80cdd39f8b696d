// cos_sin_turns (shaders/shared/trig.h) against double-precision std::cos/std::sin. Sampling
// directions are built from it on every device, so its accuracy bounds every direction's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <numbers>
#include <vector>

#include "shared/trig.h"

namespace {
using namespace icvk::gpu;

// The accuracy trig.h documents, per component.
constexpr double k_max_abs_error = 2.4e-7;
// cos^2 + sin^2 may drift from 1 by about twice the component error.
constexpr double k_max_norm_error = 5.0e-7;
// Dense sweep of [0, 1].
constexpr int k_sweep_points = 1000000;
// Coarser sweep used for the shifted (periodicity) copies.
constexpr int k_periodic_points = 100000;

struct TrigErrors {
  double cos_error = 0;
  double sin_error = 0;
  double norm_error = 0;
  float worst_t = 0;  // t of the largest component error
  int count = 0;

  void add(float t) {
    // Reference from the exact fraction of t (in double, t - floor(t) is exact), so large t
    // costs the reference nothing.
    const double td = t;
    const double angle = 2.0 * std::numbers::pi * (td - std::floor(td));
    const vec2 cs = cos_sin_turns(t);
    const double ec = std::abs(double(cs.x) - std::cos(angle));
    const double es = std::abs(double(cs.y) - std::sin(angle));
    const double en = std::abs(double(cs.x) * cs.x + double(cs.y) * cs.y - 1.0);
    if (std::max(ec, es) > std::max(cos_error, sin_error)) worst_t = t;
    cos_error = std::max(cos_error, ec);
    sin_error = std::max(sin_error, es);
    norm_error = std::max(norm_error, en);
    ++count;
  }

  void expect_within_bounds(const char* what) const {
    std::printf("%-34s %8d points: max |cos err| = %.3g, max |sin err| = %.3g, max |c^2+s^2-1| = %.3g (worst t = %.9g)\n",
                what, count, cos_error, sin_error, norm_error, double(worst_t));
    EXPECT_LE(cos_error, k_max_abs_error) << what << ", worst t = " << worst_t;
    EXPECT_LE(sin_error, k_max_abs_error) << what << ", worst t = " << worst_t;
    EXPECT_LE(norm_error, k_max_norm_error) << what;
  }
};

float sweep_point(int i, int n) { return static_cast<float>(static_cast<double>(i) / n); }

// The whole period, densely: the polynomials and every octant's symmetry.
TEST(CosSinTurns, DenseSweepOfOnePeriod) {
  TrigErrors e;
  for (int i = 0; i <= k_sweep_points; ++i) e.add(sweep_point(i, k_sweep_points));
  e.expect_within_bounds("t in [0, 1]");
}

// Octant boundaries and their float neighbours: where the reduction switches octant, the
// reflection f -> 1 - f and the cos/sin swap must meet without a jump.
TEST(CosSinTurns, OctantBoundaries) {
  TrigErrors e;
  for (int k = 0; k <= 8; ++k) {
    float t = static_cast<float>(k) / 8.0f;
    e.add(t);
    float below = t, above = t;
    for (int step = 0; step < 64; ++step) {
      below = std::nextafter(below, -1.0f);
      above = std::nextafter(above, 2.0f);
      e.add(below);
      e.add(above);
    }
  }
  e.expect_within_bounds("octant boundaries +- 64 ulps");
  // The axes themselves come out exact.
  EXPECT_EQ(cos_sin_turns(0.0f), vec2(1.0f, 0.0f));
  EXPECT_EQ(cos_sin_turns(0.25f), vec2(0.0f, 1.0f));
  EXPECT_EQ(cos_sin_turns(0.5f), vec2(-1.0f, 0.0f));
  EXPECT_EQ(cos_sin_turns(0.75f), vec2(0.0f, -1.0f));
  EXPECT_EQ(cos_sin_turns(1.0f), vec2(1.0f, 0.0f));
}

// Periodicity: t > 1 (exact fraction in float) and negative t (whose reduction t - floor(t)
// rounds in float) must stay within the same bound of the exact value of the input.
TEST(CosSinTurns, PeriodicBeyondOnePeriod) {
  TrigErrors above;
  for (float shift : {1.0f, 2.0f, 7.0f, 100.0f, 1000.0f, 65536.0f})
    for (int i = 0; i <= k_periodic_points; ++i) above.add(sweep_point(i, k_periodic_points) + shift);
  above.expect_within_bounds("t in [1, 65537]");

  TrigErrors negative;
  for (int i = 0; i <= k_sweep_points; ++i) negative.add(-sweep_point(i, k_sweep_points));
  for (float shift : {-1.0f, -2.0f, -7.0f, -100.0f, -1000.0f})
    for (int i = 0; i <= k_periodic_points; ++i) negative.add(sweep_point(i, k_periodic_points) + shift);
  negative.expect_within_bounds("t in [-1000, 0]");

  // Tiny magnitudes on both sides of 0.
  TrigErrors tiny;
  for (float t = 1e-30f; t < 1e-2f; t *= 1.01f) {
    tiny.add(t);
    tiny.add(-t);
  }
  tiny.expect_within_bounds("|t| in [1e-30, 1e-2]");
}

// The worst inputs an exhaustive scan of all floats in [-1, 1] found: the largest error for t >= 0,
// and the one for t < 0 before trig.h reduced |t| (2.43e-7 then: t - floor(t) rounded).
TEST(CosSinTurns, ExhaustiveScanWorstCases) {
  TrigErrors e;
  for (float t : {0.118312396f, -0.118312396f, -0.164802581f}) e.add(t);
  e.expect_within_bounds("worst cases of an exhaustive scan");
}

}  // namespace
