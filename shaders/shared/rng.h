// rng.h: counter-based random numbers. A value is a pure function of its key
// (stream: pixel or record id; dimension; sample index; seed), never of thread order, so every
// result is reproducible for a given seed on any device and on the CPU.
//
// Hash: pcg4d from Jarzynski & Olano, "Hash Functions for GPU Rendering", JCGT 9(3), 2020: a
// 4-in/4-out PCG-style permutation at the cost of a few multiplies, followed by one more
// xorshift. pcg4d alone lets a flip of key bit k >= 17 reach only output bits >= k - 16 (2236 of
// the 16384 input/output bit pairs miss [0.45, 0.55] flip probability); the final xorshift carries
// high bits down (154 pairs miss), which matters for seeds and ids with high bits set.
#ifndef ICVK_SHARED_RNG_H
#define ICVK_SHARED_RNG_H
#include "prelude.h"

ICVK_BEGIN

INLINE uvec4 pcg4d(uvec4 v) {
  v = v * 1664525u + uvec4(1013904223u);
  v.x += v.y * v.w;
  v.y += v.z * v.x;
  v.z += v.x * v.y;
  v.w += v.y * v.z;
  v = v ^ (v >> uvec4(16u));
  v.x += v.y * v.w;
  v.y += v.z * v.x;
  v.z += v.x * v.y;
  v.w += v.y * v.z;
  return v;
}

// Four independent 32-bit random words for (stream, dimension, sample, seed).
INLINE uvec4 rng_hash(uint stream, uint dimension, uint sample_index, uint seed) {
  uvec4 v = pcg4d(uvec4(stream, dimension, sample_index, seed));
  return v ^ (v >> uvec4(16u));
}

// Uniform float in [0, 1) from the top 24 bits: exactly representable, never 1.
INLINE float rng_unit_float(uint bits) {
  return float(bits >> 8u) * 5.9604644775390625e-8f;  // 2^-24
}

// Two uniform floats in [0, 1)^2 for one (stream, dimension, sample, seed) key.
INLINE vec2 rng_2d(uint stream, uint dimension, uint sample_index, uint seed) {
  uvec4 h = rng_hash(stream, dimension, sample_index, seed);
  return vec2(rng_unit_float(h.x), rng_unit_float(h.y));
}

ICVK_END
#endif
