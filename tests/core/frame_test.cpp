// frame_from_normal (shaders/shared/frame.h): every sampled direction is taken to world space
// through this frame, so it must be orthonormal and right-handed for every normal, in particular
// at and near -z where the original Frisvad construction breaks down.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <numbers>

#include "shared/frame.h"
#include "shared/rng.h"

namespace {
using namespace icvk::gpu;

// Orthogonality |dot| and unit length |len - 1| of t, b, n.
constexpr double k_orthonormal_tolerance = 1e-6;
// cross(t, b) against n, per component.
constexpr double k_handedness_tolerance = 1e-6;
// frame_to_local(frame_to_world(v)) against v, per component, for unit v.
constexpr double k_round_trip_tolerance = 1e-6;
constexpr int k_random_normals = 1000000;

// A unit vector in float: normalized in double first, so the float input is as close to unit
// length as float allows.
vec3 unit_float(double x, double y, double z) {
  const double len = std::sqrt(x * x + y * y + z * z);
  return vec3(static_cast<float>(x / len), static_cast<float>(y / len), static_cast<float>(z / len));
}

double dot_d(vec3 a, vec3 b) { return double(a.x) * b.x + double(a.y) * b.y + double(a.z) * b.z; }
double len_d(vec3 a) { return std::sqrt(dot_d(a, a)); }

struct FrameErrors {
  double orthonormal = 0;
  double handedness = 0;
  double round_trip = 0;
  vec3 worst_normal = vec3(0.0f);  // normal with the largest of the three errors
  double worst_score = -1.0;
  int count = 0;

  void add(vec3 n, vec3 probe) {
    vec3 t, b;
    frame_from_normal(n, t, b);
    const double ortho = std::max({std::abs(dot_d(t, b)), std::abs(dot_d(t, n)), std::abs(dot_d(b, n)),
                                   std::abs(len_d(t) - 1.0), std::abs(len_d(b) - 1.0), std::abs(len_d(n) - 1.0)});
    // cross(t, b) in double, against n.
    const double cx = double(t.y) * b.z - double(t.z) * b.y;
    const double cy = double(t.z) * b.x - double(t.x) * b.z;
    const double cz = double(t.x) * b.y - double(t.y) * b.x;
    const double hand = std::max({std::abs(cx - n.x), std::abs(cy - n.y), std::abs(cz - n.z)});
    // Round trip in float, as shaders do it.
    const vec3 back = frame_to_local(frame_to_world(probe, t, b, n), t, b, n);
    const double trip = std::max({std::abs(double(back.x) - probe.x), std::abs(double(back.y) - probe.y),
                                  std::abs(double(back.z) - probe.z)});
    const double score = std::max({ortho, hand, trip});
    if (score > worst_score) {
      worst_score = score;
      worst_normal = n;
    }
    orthonormal = std::max(orthonormal, ortho);
    handedness = std::max(handedness, hand);
    round_trip = std::max(round_trip, trip);
    // A NaN must fail loudly rather than vanish in max().
    if (std::isnan(score)) {
      orthonormal = handedness = round_trip = worst_score = std::numeric_limits<double>::quiet_NaN();
      worst_normal = n;
    }
    ++count;
  }

  void expect_within_bounds(const char* what) const {
    std::printf("%-28s %8d normals: max orthonormality err %.3g, max |cross(t,b)-n| %.3g, max round-trip err %.3g"
                " (worst n = %.9g, %.9g, %.9g)\n",
                what, count, orthonormal, handedness, round_trip, double(worst_normal.x), double(worst_normal.y),
                double(worst_normal.z));
    EXPECT_LE(orthonormal, k_orthonormal_tolerance) << what;
    EXPECT_LE(handedness, k_handedness_tolerance) << what;
    EXPECT_LE(round_trip, k_round_trip_tolerance) << what;
  }
};

// A unit vector to push through the frame and back, from two random floats.
vec3 probe_direction(uint32_t i) {
  const vec2 u = rng_2d(1u, 9u, i, 3u);
  const double z = 2.0 * u.x - 1.0, r = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double phi = 2.0 * std::numbers::pi * u.y;
  return unit_float(r * std::cos(phi), r * std::sin(phi), z);
}

// Normals uniform on the sphere: z uniform in [-1, 1], phi uniform, from the project's rng.
TEST(FrameFromNormal, RandomNormals) {
  FrameErrors e;
  for (uint32_t i = 0; i < k_random_normals; ++i) {
    const vec2 u = rng_2d(0u, 8u, i, 1u);
    const double z = 2.0 * u.x - 1.0, r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = 2.0 * std::numbers::pi * u.y;
    e.add(unit_float(r * std::cos(phi), r * std::sin(phi), z), probe_direction(i));
  }
  e.expect_within_bounds("uniform on the sphere");
}

// The axes, exactly.
TEST(FrameFromNormal, Axes) {
  FrameErrors e;
  const vec3 axes[] = {vec3(0, 0, 1), vec3(0, 0, -1), vec3(1, 0, 0), vec3(-1, 0, 0), vec3(0, 1, 0), vec3(0, -1, 0),
                       vec3(1, 0, -0.0f), vec3(0, -1, -0.0f)};  // z = -0 too: s must still be +-1
  for (vec3 n : axes)
    for (uint32_t i = 0; i < 100; ++i) e.add(n, probe_direction(i));
  e.expect_within_bounds("axes");
  // At +z the frame is the identity.
  vec3 t, b;
  frame_from_normal(vec3(0, 0, 1), t, b);
  EXPECT_EQ(t, vec3(1, 0, 0));
  EXPECT_EQ(b, vec3(0, 1, 0));
}

// Near the poles, where 1/(s + z) and the n.x*n.x*a terms are most sensitive: z = +-(1 - 10^-k)
// with the remaining length spread over x and y in several directions, and poles offset by
// tiny x, y (down to 1e-20, and subnormal squares).
TEST(FrameFromNormal, NearThePoles) {
  FrameErrors e;
  uint32_t probe = 0;
  for (double sign : {1.0, -1.0}) {
    for (int k = 1; k <= 7; ++k) {
      const double z = sign * (1.0 - std::pow(10.0, -k));
      const double r = std::sqrt(1.0 - z * z);
      for (int a = 0; a < 16; ++a) {
        const double phi = 2.0 * std::numbers::pi * (a + 0.25) / 16.0;
        e.add(unit_float(r * std::cos(phi), r * std::sin(phi), z), probe_direction(probe++));
      }
    }
    for (double tiny : {1e-4, 1e-8, 1e-12, 1e-20, 1e-30, 1e-38, 1e-44}) {
      for (double sx : {1.0, -1.0})
        for (double sy : {1.0, -1.0}) e.add(unit_float(sx * tiny, sy * tiny, sign), probe_direction(probe++));
      e.add(unit_float(tiny, 0.0, sign), probe_direction(probe++));
      e.add(unit_float(0.0, tiny, sign), probe_direction(probe++));
    }
  }
  e.expect_within_bounds("near +-z");
}

// Around the equator, where the sign s switches: z = +-10^-k and z = +-0.
TEST(FrameFromNormal, NearTheEquator) {
  FrameErrors e;
  uint32_t probe = 0;
  for (double z : {1e-1, 1e-3, 1e-7, 1e-20, 1e-40, 0.0, -0.0, -1e-40, -1e-20, -1e-7, -1e-3, -1e-1}) {
    for (int a = 0; a < 16; ++a) {
      const double phi = 2.0 * std::numbers::pi * (a + 0.25) / 16.0;
      const double r = std::sqrt(1.0 - z * z);
      e.add(unit_float(r * std::cos(phi), r * std::sin(phi), z), probe_direction(probe++));
    }
  }
  e.expect_within_bounds("near z = 0");
}

}  // namespace
