// ic_horizon.h: leak control for irradiance-cache records (issue #15), after Radiance's "corral"
// idea: a record must not be extrapolated past something its own gather rays hit.
//
// Each low gather ray (within about 17 degrees of the tangent plane, cos theta < k_ic_horizon_cos)
// that hits a surface at distance t in local direction d marks an obstacle at horizontal distance
// h = t |d_xy| in its 45-degree sector of the tangent plane. The record keeps, per sector, the
// smallest such h (over its harmonic distance, as a half float: scale-free, 16 bytes a record,
// and as many for the overhead below).
// A point x whose tangential offset from the record lies in sector s and is longer than the
// sector's h lies behind the obstacle, where the record's hemisphere is not the point's: the
// record gets no weight there (ic_horizon_blocks), nor does it count towards x's coverage, so the
// build makes records of its own there. Typical case: the ceiling under a lamp hung 1 cm below it,
// whose records outside the gap would otherwise light the gap's strip of ceiling.
//
// The same rays give a second test for points in front of the record's plane (ic_horizon_blocks).
// What it does not catch: obstacles lower than the lowest rays (their angular height under the
// lowest ring's), and offsets across a sector boundary from an obstacle in the next sector. A
// sector's single minimum also rejects points beside a thin obstacle in the same sector: those
// get records of their own (more records, never a leak).
#ifndef ICVK_SHARED_IC_HORIZON_H
#define ICVK_SHARED_IC_HORIZON_H
#include "prelude.h"
#include "frame.h"
#include "ray.h"

ICVK_BEGIN

// Gather rays with cos theta below this (about 17.5 degrees of elevation) mark obstacles.
const float k_ic_horizon_cos = 0.3f;
// A sector with no obstacle: the largest finite half float (the ratio is clamped to it).
const float k_ic_horizon_none = 65504.0f;

// The 45-degree sector (0..7, counter-clockwise from +x) of tangential offset (x, y).
INLINE uint ic_horizon_sector(float x, float y) {
  uint s = 0u;
  if (y < 0.0f) {  // rotate by 180 degrees
    x = -x;
    y = -y;
    s = 4u;
  }
  if (x <= 0.0f) {  // rotate by -90 degrees: (x, y) -> (y, -x)
    float tx = x;
    x = y;
    y = -tx;
    s += 2u;
  }
  if (y > x) s += 1u;
  return s;
}

// Per-sector minima (sectors 0-3 in .._lo, 4-7 in .._hi): of the low rays' obstacles' horizontal
// distances, and of the other rays' hit distances (the overhead: what lies in front of the record).
struct IcHorizon {
  vec4 lo;
  vec4 hi;
  vec4 up_lo;
  vec4 up_hi;
};

INLINE IcHorizon ic_horizon_empty() {
  IcHorizon h;
  h.lo = vec4(k_ray_far);
  h.hi = vec4(k_ray_far);
  h.up_lo = vec4(k_ray_far);
  h.up_hi = vec4(k_ray_far);
  return h;
}

// Adds gather ray `d` (local frame, unit) that first hit at `distance` (k_ray_far: escaped; < 0:
// no sample).
INLINE void ic_horizon_add(INOUT(IcHorizon) h, vec3 d, float distance) {
  if (distance < 0.0f || distance >= k_ray_far) return;
  uint s = ic_horizon_sector(d.x, d.y);
  if (d.z < k_ic_horizon_cos) {
    float reach = distance * sqrt(max(0.0f, 1.0f - d.z * d.z));
    if (s < 4u) {
      h.lo[s] = min(h.lo[s], reach);
    } else {
      h.hi[s - 4u] = min(h.hi[s - 4u], reach);
    }
  } else if (s < 4u) {
    h.up_lo[s] = min(h.up_lo[s], distance);
  } else {
    h.up_hi[s - 4u] = min(h.up_hi[s - 4u], distance);
  }
}

INLINE void ic_horizon_merge(INOUT(IcHorizon) a, IcHorizon b) {
  a.lo = min(a.lo, b.lo);
  a.hi = min(a.hi, b.hi);
  a.up_lo = min(a.up_lo, b.up_lo);
  a.up_hi = min(a.up_hi, b.up_hi);
}

// Sectors' distances (lo: 0-3, hi: 4-7) packed as eight half floats, each over `scale` (the
// harmonic distance); k_ray_far, or no scale, packs as k_ic_horizon_none.
INLINE uvec4 ic_horizon_pack_pair(vec4 lo, vec4 hi, float scale) {
  float inv = scale > 0.0f && scale < k_ray_far ? 1.0f / scale : 0.0f;
  vec4 a = min(lo * inv, vec4(k_ic_horizon_none));
  vec4 b = min(hi * inv, vec4(k_ic_horizon_none));
  for (uint i = 0u; i < 4u; ++i) {
    if (lo[i] >= k_ray_far || inv == 0.0f) a[i] = k_ic_horizon_none;
    if (hi[i] >= k_ray_far || inv == 0.0f) b[i] = k_ic_horizon_none;
  }
  return uvec4(packHalf2x16(vec2(a.x, a.y)), packHalf2x16(vec2(a.z, a.w)), packHalf2x16(vec2(b.x, b.y)),
               packHalf2x16(vec2(b.z, b.w)));
}

// A horizon that blocks nothing (records made without one: tests, old callers).
INLINE uvec4 ic_horizon_open() {
  uint none = packHalf2x16(vec2(k_ic_horizon_none, k_ic_horizon_none));
  return uvec4(none);
}

// Sector s's reach over the scale (k_ic_horizon_none: no obstacle).
// (Selects, not packed[s >> 1]: a dynamically indexed vector may become a scratch array.)
INLINE float ic_horizon_reach(uvec4 packed, uint s) {
  uint w = s < 4u ? (s < 2u ? packed.x : packed.y) : (s < 6u ? packed.z : packed.w);
  vec2 v = unpackHalf2x16(w);
  return (s & 1u) == 0u ? v.x : v.y;
}

// Whether a packed reach marks an obstacle: none is k_ic_horizon_none, and 0 (a record made
// without a horizon, zero-filled) blocks nothing either.
INLINE bool ic_horizon_is_obstacle(float reach) { return reach > 0.0f && reach < k_ic_horizon_none; }

// Whether offset d (world, from the record) lies behind something the record's rays hit: an
// obstacle of its horizon (d near the tangent plane), or, for d in front of the plane (above the
// low band, as the rays are split), farther than the nearest overhead hit in its sector: another
// surface in front of the record, such as a lamp hung below a ceiling, lies at most there.
INLINE bool ic_horizon_blocks(uvec4 horizon, uvec4 overhead, vec3 normal, float scale, vec3 d) {
  vec3 t;
  vec3 b;
  frame_from_normal(normal, t, b);
  float x = dot(d, t);
  float y = dot(d, b);
  float z = dot(d, normal);
  uint s = ic_horizon_sector(x, y);
  float len2 = x * x + y * y + z * z;
  bool up = z > k_ic_horizon_cos * sqrt(len2);
  float reach = ic_horizon_reach(up ? overhead : horizon, s);
  if (!ic_horizon_is_obstacle(reach)) return false;
  float limit = reach * scale;
  return (up ? len2 : x * x + y * y) > limit * limit;
}

ICVK_END
#endif
