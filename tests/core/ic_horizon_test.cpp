// Leak control (shaders/shared/ic_horizon.h): the sectors, the packed reaches, and the test the
// splat applies, on hemispheres traced analytically against planes.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "shared/ic_horizon.h"
#include "shared/sampling.h"

namespace {
using namespace icvk::gpu;

TEST(IcHorizon, SectorsAreTheEightOctantsCounterClockwiseFromX) {
  for (uint32_t s = 0; s < 8; ++s) {
    const float phi = (float(s) + 0.5f) * k_pi / 4.0f;
    EXPECT_EQ(ic_horizon_sector(std::cos(phi), std::sin(phi)), s) << "centre of sector " << s;
    const float lo = (float(s) + 0.01f) * k_pi / 4.0f, hi = (float(s) + 0.99f) * k_pi / 4.0f;
    EXPECT_EQ(ic_horizon_sector(std::cos(lo), std::sin(lo)), s);
    EXPECT_EQ(ic_horizon_sector(std::cos(hi), std::sin(hi)), s);
  }
  // Finite for the zero offset (the record itself).
  EXPECT_LT(ic_horizon_sector(0.0f, 0.0f), 8u);
}

TEST(IcHorizon, PackedReachesKeepHalfPrecisionAndNoneStaysNone) {
  IcHorizon h = ic_horizon_empty();
  h.lo = vec4(0.5f, 2.0f, k_ray_far, 1e-3f);
  h.hi = vec4(7.0f, k_ray_far, 3.0f, 1e9f);
  const uvec4 p = ic_horizon_pack_pair(h.lo, h.hi, 2.0f);
  const float want[8] = {0.25f, 1.0f, k_ic_horizon_none, 5e-4f, 3.5f, k_ic_horizon_none, 1.5f, k_ic_horizon_none};
  for (uint32_t s = 0; s < 8; ++s) {
    if (want[s] >= k_ic_horizon_none) {
      EXPECT_GE(ic_horizon_reach(p, s), k_ic_horizon_none) << "sector " << s;
    } else {
      EXPECT_NEAR(ic_horizon_reach(p, s), want[s], 1e-3f * want[s]) << "sector " << s;
    }
  }
  // No scale (a record that saw nothing): nothing blocks.
  const uvec4 q = ic_horizon_pack_pair(h.lo, h.hi, k_ray_far);
  for (uint32_t s = 0; s < 8; ++s) EXPECT_GE(ic_horizon_reach(q, s), k_ic_horizon_none);
  EXPECT_FALSE(ic_horizon_blocks(ic_horizon_open(), ic_horizon_open(), vec3(0, 0, 1), 1.0f, vec3(100, 3, 0.5f)));
}

// A record at the origin, normal +z, under a ceiling-like plane z = gap that covers x > edge only
// (a lamp hung below a ceiling, seen from the ceiling: the record faces the lamp's back). Its
// stratified gather rays are traced against that half-plane; the rest escape.
struct Traced {
  uvec4 horizon, overhead;
  float scale;
};

Traced trace_half_plane(float gap, float edge) {
  IcHorizon h = ic_horizon_empty();
  const uint32_t m = 16, n = 50;
  float inv_sum = 0.0f;
  uint32_t hits = 0;
  for (uint32_t j = 0; j < m; ++j) {
    for (uint32_t k = 0; k < n; ++k) {
      const vec3 d = sample_cosine_stratum(j, k, m, n, vec2(0.5f, 0.5f));
      float t = k_ray_far;
      if (d.z > 0.0f) {
        const float s = gap / d.z;
        if (s * d.x > edge) t = s;
      }
      ic_horizon_add(h, d, t);
      if (t < k_ray_far) {
        inv_sum += 1.0f / t;
        ++hits;
      }
    }
  }
  const float scale = hits ? float(hits) / inv_sum : k_ray_far;
  return {ic_horizon_pack_pair(h.lo, h.hi, scale), ic_horizon_pack_pair(h.up_lo, h.up_hi, scale), scale};
}

TEST(IcHorizon, APlaneInFrontBlocksPointsOnItButNotTheRecordsOwnPlane) {
  // The plane 1 cm in front, covering x > 0.04: the record's own plane stays open up to under it.
  const Traced r = trace_half_plane(0.01f, 0.04f);
  const vec3 n(0, 0, 1);
  // Points on the record's plane towards -x, +-y: nothing there.
  EXPECT_FALSE(ic_horizon_blocks(r.horizon, r.overhead, n, r.scale, vec3(-0.3f, 0.0f, 0.0f)));
  EXPECT_FALSE(ic_horizon_blocks(r.horizon, r.overhead, n, r.scale, vec3(0.0f, 0.2f, 0.0f)));
  // Towards +x, beyond the plane's edge: the low rays hit the plane's underside (ahead of the
  // point), so the record is not used there (the point is under the lamp's back: another hemisphere).
  EXPECT_TRUE(ic_horizon_blocks(r.horizon, r.overhead, n, r.scale, vec3(0.3f, 0.0f, 0.0f)));
  // Close by, before the edge: still the record's own surroundings.
  EXPECT_FALSE(ic_horizon_blocks(r.horizon, r.overhead, n, r.scale, vec3(0.02f, 0.0f, 0.0f)));
}

TEST(IcHorizon, PointsOnAPlaneInFrontPastTheNearestOverheadHitAreBlocked) {
  // The plane 1 cm in front covers x > 0: rays above the low band hit it from about 1 cm on.
  const Traced r = trace_half_plane(0.01f, 0.0f);
  const vec3 n(0, 0, 1);
  // (0.03, 0, 0.01) is 18 degrees up, 3.2 cm away: on the plane, behind its nearest hits.
  EXPECT_TRUE(ic_horizon_blocks(r.horizon, r.overhead, n, r.scale, vec3(0.03f, 0.0f, 0.01f)));
  // Nearer than the nearest overhead hit: kept.
  EXPECT_FALSE(ic_horizon_blocks(r.horizon, r.overhead, n, r.scale, vec3(0.002f, 0.0f, 0.005f)));
  // The open side (x < 0) keeps points in front of the record.
  EXPECT_FALSE(ic_horizon_blocks(r.horizon, r.overhead, n, r.scale, vec3(-0.03f, 0.0f, 0.01f)));
}

TEST(IcHorizon, AnOpenHemisphereBlocksNothing) {
  const Traced r = trace_half_plane(0.01f, 1e9f);  // the plane lies beyond every ray
  for (float x : {-1.0f, 0.01f, 1.0f})
    for (float y : {-1.0f, 0.0f, 1.0f}) {
      EXPECT_FALSE(ic_horizon_blocks(r.horizon, r.overhead, vec3(0, 0, 1), r.scale, vec3(x, y, 0.0f)));
      EXPECT_FALSE(ic_horizon_blocks(r.horizon, r.overhead, vec3(0, 0, 1), r.scale, vec3(x, y, 0.3f)));
    }
}

}  // namespace
