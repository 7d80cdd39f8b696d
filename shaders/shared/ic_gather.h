// ic_gather.h: the radiance one gather ray of a cache record brings back, the same code in the
// record kernel (cache_sample.comp) and the CPU reference (src/ic/cpu_cache.cpp).
//
// The ray leaves the record's surface in stratum (j, k) and continues as a path (path_tracer.h,
// with its next-event estimation and MIS): with K bounces it follows up to K more diffuse
// vertices, so max_depth = 1 + K counted from the record. What it returns is the light that has
// bounced at least once on the way (the path's "indirect" part): the per-pixel direct pass adds
// emission and one-bounce light, so the cache must not hold them again. With k_ic_cache_direct
// the records hold total irradiance instead (emission and sky the ray sees, unweighted, included)
// and the resolve adds no direct pass.
//
// Random numbers: rng_hash(site pixel, dimension, stratum, seed ^ k_ic_seed_salt): dimension 0
// the jitter in the cell, the path's own dimensions (3d + 1 .. 3d + 3 at vertex d >= 1) after.
// The salt keeps the record rays independent of the direct pass at the same pixel.
#ifndef ICVK_SHARED_IC_GATHER_H
#define ICVK_SHARED_IC_GATHER_H
#include "prelude.h"
#include "ic_common.h"
#include "path_tracer.h"

ICVK_BEGIN

const uint k_ic_seed_salt = 0x5bd1e995u;

struct IcGatherSample {
  vec3 local_dir;  // in the record's frame, z along its normal
  vec3 radiance;
  float distance;  // first hit (k_ray_far: escaped)
  uint rays;
};

// The frame the gather paths run with: their depth limit and roulette start, and the salted seed.
INLINE FrameUniforms ic_gather_frame(FrameUniforms f, uint bounces) {
  FrameUniforms g = f;
  g.max_depth = 1u + bounces;
  // Russian roulette one vertex later than on a camera path through the record's surface (whose
  // depths the gather's match: the record is vertex 0, its first hit depth 1). Unbiased either way;
  // measured on the Cornell box, it lowers the cache's error at a = 0.3 from 2.54 % to 2.35 % for
  // 17 % more rays, since each record's noise is what limits the interpolated result.
  g.rr_start_depth = f.rr_start_depth + 1u;
  g.seed = f.seed ^ k_ic_seed_salt;
  return g;
}

// The bits of i in reverse order (the radical inverse in base 2, times 2^32).
INLINE uint ic_reverse_bits(uint i) {
  i = ((i & 0x55555555u) << 1u) | ((i >> 1u) & 0x55555555u);
  i = ((i & 0x33333333u) << 2u) | ((i >> 2u) & 0x33333333u);
  i = ((i & 0x0f0f0f0fu) << 4u) | ((i >> 4u) & 0x0f0f0f0fu);
  i = ((i & 0x00ff00ffu) << 8u) | ((i >> 8u) & 0x00ff00ffu);
  return (i << 16u) | (i >> 16u);
}

// The first vertex's light sample of a record's stratum (issue #15): point i of a Hammersley set
// of `count` points, i = 7919 stratum mod count (a prime above any stratum count, so a bijection,
// and neighbouring strata get distant points), shifted by the record's random offset
// (Cranley-Patterson). Each point is uniform, so the estimate stays unbiased, and the set covers
// the lights' area evenly, so the gather's direct light at its first hits is stratified too.
INLINE vec2 ic_light_point(uint stratum, uint count, vec2 shift) {
  uint i = (stratum * 7919u) % count;
  vec2 p = vec2((float(i) + 0.5f) / float(count), float(ic_reverse_bits(i) >> 8u) * 5.9604644775390625e-8f);
  p += shift;
  return p - floor(p);
}

// The random-number index of sample `sample_index` of stratum (j, k): 0 is the stratum's first
// (pilot) sample, 1, 2, ... the super-samples of ic_refine.h.
INLINE uint ic_sample_index(uint j, uint k, uint m, uint n, uint sample_index) { return j * n + k + sample_index * m * n; }

// That sample's direction in the record's frame; `seed` is the gather's (salted) seed.
INLINE vec3 ic_sample_dir(uint site, uint j, uint k, uint m, uint n, uint sample_index, uint seed) {
  return sample_cosine_stratum(j, k, m, n, rng_2d(site, 0u, ic_sample_index(j, k, m, n, sample_index), seed));
}

INLINE IcGatherSample ic_gather_sample(FrameUniforms g, uint features, uint flags, uint site, uint j, uint k, uint m,
                                       uint n, uint sample_index, vec3 position, vec3 ng, vec3 t, vec3 b, vec3 ns) {
  uint stratum = ic_sample_index(j, k, m, n, sample_index);
  IcGatherSample s;
  s.local_dir = ic_sample_dir(site, j, k, m, n, sample_index, g.seed);
  s.radiance = vec3(0.0f);
  s.distance = k_ray_far;
  s.rays = 0u;
  vec3 wi = frame_to_world(s.local_dir, t, b, ns);
  // Below the geometric surface (shading normals): no sample at all. The distance k_ic_no_sample
  // tells the sums to leave the stratum out of the harmonic mean and of the walls next to it
  // (that horizon does not move when the record does, so its walls carry no gradient).
  if (dot(wi, ng) <= 0.0f) {
    s.distance = k_ic_no_sample;
    return s;
  }
  PathSample ps = empty_path_sample();
#ifdef ICVK_LIGHT_STRATA
  if ((flags & k_ic_light_strata) != 0u && sample_index == 0u)
    ps.first_light = ic_light_point(j * n + k, m * n, rng_2d(site, 0u, 0xffffffffu, g.seed));
#endif
  // bsdf_pdf 0: nothing at the record samples lights, so whatever the ray sees counts whole.
  continue_path(g, features, site, stratum, offset_ray_origin(position, ng), wi, vec3(1.0f), 0.0f, 1u, ps);
  s.radiance = (flags & k_ic_cache_direct) != 0u ? ps.color : ps.indirect;
  s.distance = ps.first_hit_t;
  s.rays = ps.rays;
  return s;
}

INLINE IcGatherSample ic_gather(FrameUniforms g, uint features, uint flags, uint site, uint j, uint k, uint m, uint n,
                                vec3 position, vec3 ng, vec3 t, vec3 b, vec3 ns) {
  return ic_gather_sample(g, features, flags, site, j, k, m, n, 0u, position, ng, t, b, ns);
}

ICVK_END
#endif
