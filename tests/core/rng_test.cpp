// The counter-based generator of shaders/shared/rng.h: a pure function of its key, equal to the
// published pcg4d, uniform, with uncorrelated streams, and mixing its input bits into the bits
// that rng_unit_float consumes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <random>
#include <utility>
#include <vector>

#include "shared/rng.h"
#include "support/chi2.h"

namespace {
using namespace icvk::gpu;

// Uniformity: a correct generator fails a test at this level once in 10^5 runs.
constexpr double k_uniformity_min_p = 1e-5;
// Sample size of the uniformity and correlation tests.
constexpr int k_samples = 1000000;
constexpr int k_uniformity_bins = 256;
// Pearson correlation between supposedly independent streams: 5 standard errors at 1e6 samples.
constexpr double k_max_correlation = 0.005;
// Avalanche: each output bit must flip with probability in this band when one input bit flips
// (10 standard errors at k_avalanche_keys keys).
constexpr double k_avalanche_low = 0.45;
constexpr double k_avalanche_high = 0.55;
constexpr int k_avalanche_keys = 10000;

// pcg4d as printed in Jarzynski & Olano 2020 (JCGT 9(3), listing for pcg4d), in plain uint32_t
// arithmetic without GLM, so that a slip in rng.h's vector code cannot cancel out.
std::array<uint32_t, 4> reference_pcg4d(uint32_t x, uint32_t y, uint32_t z, uint32_t w) {
  x = x * 1664525u + 1013904223u;
  y = y * 1664525u + 1013904223u;
  z = z * 1664525u + 1013904223u;
  w = w * 1664525u + 1013904223u;
  x += y * w;
  y += z * x;
  z += x * y;
  w += y * z;
  x ^= x >> 16;
  y ^= y >> 16;
  z ^= z >> 16;
  w ^= w >> 16;
  x += y * w;
  y += z * x;
  z += x * y;
  w += y * z;
  return {x, y, z, w};
}

// rng_hash: pcg4d plus a final xorshift by 16 (see rng.h).
std::array<uint32_t, 4> reference_rng_hash(uint32_t x, uint32_t y, uint32_t z, uint32_t w) {
  std::array<uint32_t, 4> v = reference_pcg4d(x, y, z, w);
  for (uint32_t& c : v) c ^= c >> 16;
  return v;
}

// Known answers of pcg4d, computed once and confirmed by an independent Python evaluation of the
// paper's listing. They pin the published function that rng_hash builds on.
struct KnownAnswer {
  std::array<uint32_t, 4> key;  // stream, dimension, sample, seed
  std::array<uint32_t, 4> hash;
};
constexpr KnownAnswer k_known_answers[] = {
    {{0u, 0u, 0u, 0u}, {0x0F02F829u, 0x2D568769u, 0x32B0C43Bu, 0xD32548EAu}},
    {{1u, 2u, 3u, 4u}, {0x3622CD16u, 0xF11471D8u, 0xE1109B3Fu, 0x02B94C2Fu}},
    {{0xFFFFFFFFu, 0xFFFFFFFFu, 0xFFFFFFFFu, 0xFFFFFFFFu}, {0x974ED892u, 0xC015DC67u, 0x9F955760u, 0xA1BBA208u}},
    {{12345u, 7u, 1000u, 42u}, {0x295CAF41u, 0xCAC01EBBu, 0x375D3A8Bu, 0xD6630282u}},
    {{0x80000000u, 0u, 0u, 1u}, {0x1F377FE2u, 0xE55273DCu, 0xF94231B2u, 0xA901E650u}},
};

std::array<uint32_t, 4> words(uvec4 v) { return {v.x, v.y, v.z, v.w}; }

TEST(RngHash, KnownAnswers) {
  for (const KnownAnswer& ka : k_known_answers) {
    const auto [s, d, i, seed] = ka.key;
    EXPECT_EQ(words(pcg4d(uvec4(s, d, i, seed))), ka.hash) << "key " << s << "," << d << "," << i << "," << seed;
    EXPECT_EQ(reference_pcg4d(s, d, i, seed), ka.hash);
    std::array<uint32_t, 4> finalized = ka.hash;
    for (uint32_t& c : finalized) c ^= c >> 16;
    EXPECT_EQ(words(rng_hash(s, d, i, seed)), finalized);
  }
}

// rng_hash is pcg4d of (stream, dimension, sample, seed) in that order plus the final xorshift,
// for arbitrary keys.
TEST(RngHash, MatchesIndependentImplementation) {
  std::mt19937 gen(2024u);
  for (int k = 0; k < 100000; ++k) {
    const uint32_t s = gen(), d = gen(), i = gen(), seed = gen();
    ASSERT_EQ(words(rng_hash(s, d, i, seed)), reference_rng_hash(s, d, i, seed));
    ASSERT_EQ(words(pcg4d(uvec4(s, d, i, seed))), reference_pcg4d(s, d, i, seed));
  }
}

// A pure function: the same key gives the same words however often and in whatever order it is
// asked, which is what makes renders reproducible regardless of thread scheduling.
TEST(RngHash, PureFunctionOfKey) {
  std::vector<std::array<uint32_t, 4>> first;
  for (uint32_t i = 0; i < 1000; ++i) first.push_back(words(rng_hash(7u, 3u, i, 99u)));
  for (uint32_t i = 1000; i-- > 0;) EXPECT_EQ(words(rng_hash(7u, 3u, i, 99u)), first[i]);
  const vec2 u = rng_2d(12345u, 7u, 1000u, 42u);
  const uvec4 h = rng_hash(12345u, 7u, 1000u, 42u);
  EXPECT_EQ(u.x, rng_unit_float(h.x));
  EXPECT_EQ(u.y, rng_unit_float(h.y));
}

// rng_unit_float: [0, 1) with 24-bit resolution, exactly (bits >> 8) * 2^-24. The top value
// must stay below 1, or a stratum jitter of 1 would land in the next cell.
TEST(RngUnitFloat, RangeAndExactness) {
  EXPECT_EQ(rng_unit_float(0u), 0.0f);
  EXPECT_EQ(rng_unit_float(0x000000FFu), 0.0f);
  EXPECT_EQ(rng_unit_float(0x80000000u), 0.5f);
  EXPECT_EQ(rng_unit_float(0xFFFFFFFFu), 1.0f - 5.9604644775390625e-8f);
  EXPECT_LT(rng_unit_float(0xFFFFFFFFu), 1.0f);
  float previous = -1.0f;
  for (uint64_t b = 0; b <= 0xFFFFFFFFull; b += 0x10001ull) {
    const uint32_t bits = static_cast<uint32_t>(b);
    const float u = rng_unit_float(bits);
    ASSERT_EQ(static_cast<double>(u), std::ldexp(static_cast<double>(bits >> 8), -24)) << bits;
    ASSERT_GE(u, previous);
    previous = u;
  }
}

icvk::test::Chi2Result uniformity(const std::vector<float>& u, int bins) {
  std::vector<double> observed(static_cast<size_t>(bins), 0.0);
  for (float x : u) observed[static_cast<size_t>(x * static_cast<float>(bins))] += 1.0;
  const std::vector<double> expected(static_cast<size_t>(bins), static_cast<double>(u.size()) / bins);
  return icvk::test::chi2_test(observed, expected);
}

// Uniformity of rng_unit_float along the two axes the renderer walks: consecutive sample
// indices (one pixel's samples) and consecutive streams (one sample across pixels), for both
// words rng_2d uses.
TEST(RngUnitFloat, UniformOverConsecutiveKeys) {
  std::vector<float> by_sample_x, by_sample_y, by_stream_x;
  for (uint32_t i = 0; i < k_samples; ++i) {
    const uvec4 h = rng_hash(5u, 0u, i, 1u);
    by_sample_x.push_back(rng_unit_float(h.x));
    by_sample_y.push_back(rng_unit_float(h.y));
    by_stream_x.push_back(rng_unit_float(rng_hash(i, 0u, 0u, 1u).x));
  }
  for (const auto& [name, u] : {std::pair{"sample index, x", &by_sample_x}, std::pair{"sample index, y", &by_sample_y},
                                std::pair{"stream, x", &by_stream_x}}) {
    const icvk::test::Chi2Result r = uniformity(*u, k_uniformity_bins);
    std::printf("uniformity over %-16s %s\n", name, r.summary.c_str());
    EXPECT_GE(r.p_value, k_uniformity_min_p) << name << ": " << r.summary;
  }
}

// Joint uniformity of rng_2d on a 32 x 32 grid: the two floats of one key must not be
// dependent (sampling maps them to elevation and azimuth together).
TEST(RngUnitFloat, Rng2dJointlyUniform) {
  constexpr int side = 32;
  std::vector<double> observed(side * side, 0.0);
  for (uint32_t i = 0; i < k_samples; ++i) {
    const vec2 u = rng_2d(3u, 4u, i, 9u);
    const int bx = static_cast<int>(u.x * side), by = static_cast<int>(u.y * side);
    observed[static_cast<size_t>(by * side + bx)] += 1.0;
  }
  const std::vector<double> expected(observed.size(), static_cast<double>(k_samples) / (side * side));
  const icvk::test::Chi2Result r = icvk::test::chi2_test(observed, expected);
  std::printf("rng_2d joint uniformity (32x32): %s\n", r.summary.c_str());
  EXPECT_GE(r.p_value, k_uniformity_min_p) << r.summary;
}

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

// Neighbouring keys must give uncorrelated values: neighbouring sample indices, dimensions,
// streams and seeds, and the two words of one key.
TEST(RngHash, NeighbouringKeysUncorrelated) {
  std::vector<double> base, next_sample, next_dim, next_stream, next_seed, other_word;
  for (uint32_t i = 0; i < k_samples; ++i) {
    const uint32_t stream = 17u, dim = 2u, seed = 5u;
    const uvec4 h = rng_hash(stream, dim, i, seed);
    base.push_back(rng_unit_float(h.x));
    other_word.push_back(rng_unit_float(h.y));
    next_sample.push_back(rng_unit_float(rng_hash(stream, dim, i + 1u, seed).x));
    next_dim.push_back(rng_unit_float(rng_hash(stream, dim + 1u, i, seed).x));
    next_stream.push_back(rng_unit_float(rng_hash(stream + 1u, dim, i, seed).x));
    next_seed.push_back(rng_unit_float(rng_hash(stream, dim, i, seed + 1u).x));
  }
  for (const auto& [name, v] : {std::pair{"sample i vs i+1", &next_sample}, std::pair{"dimension d vs d+1", &next_dim},
                                std::pair{"stream s vs s+1", &next_stream}, std::pair{"seed vs seed+1", &next_seed},
                                std::pair{"word x vs word y", &other_word}}) {
    const double r = pearson(base, *v);
    std::printf("correlation %-20s %+.5f\n", name, r);
    EXPECT_LT(std::abs(r), k_max_correlation) << name;
  }
}

// Fraction of keys for which flipping input bit `in_bit` (0..127: word in_bit/32) flips output
// bit `out_bit`, for every pair, over k_avalanche_keys random keys.
std::vector<std::array<double, 128>> avalanche_matrix() {
  std::vector<std::array<double, 128>> flips(128);
  for (auto& row : flips) row.fill(0.0);
  std::mt19937 gen(77u);
  for (int k = 0; k < k_avalanche_keys; ++k) {
    const uvec4 key(gen(), gen(), gen(), gen());
    const uvec4 h = rng_hash(key.x, key.y, key.z, key.w);
    for (int in_bit = 0; in_bit < 128; ++in_bit) {
      uvec4 flipped = key;
      flipped[in_bit / 32] ^= 1u << (in_bit % 32);
      const uvec4 diff = rng_hash(flipped.x, flipped.y, flipped.z, flipped.w) ^ h;
      for (int out_bit = 0; out_bit < 128; ++out_bit)
        flips[static_cast<size_t>(in_bit)][static_cast<size_t>(out_bit)] += (diff[out_bit / 32] >> (out_bit % 32)) & 1u;
    }
  }
  for (auto& row : flips)
    for (double& f : row) f /= k_avalanche_keys;
  return flips;
}

// Avalanche where the renderer depends on it: the 24 low bits of each key word (stream ids of up
// to 16M pixels, sample indices, dimensions, seeds below 2^24) against the bits rng_unit_float
// consumes (bits 8..31 of words x and y, which rng_2d turns into floats): every pair in range.
TEST(RngHash, AvalancheOfConsumedBits) {
  const auto flips = avalanche_matrix();
  double lo = 1.0, hi = 0.0;
  int bad = 0;
  for (int in_bit = 0; in_bit < 128; ++in_bit) {
    if (in_bit % 32 >= 24) continue;
    for (int out_bit = 0; out_bit < 64; ++out_bit) {
      if (out_bit % 32 < 8) continue;
      const double p = flips[static_cast<size_t>(in_bit)][static_cast<size_t>(out_bit)];
      lo = std::min(lo, p);
      hi = std::max(hi, p);
      if (p < k_avalanche_low || p > k_avalanche_high) {
        ++bad;
        ADD_FAILURE() << "input bit " << in_bit << " flips output bit " << out_bit << " with probability " << p;
      }
    }
  }
  std::printf("avalanche, key bits 0..23 -> consumed output bits: flip probability in [%.4f, %.4f]\n", lo, hi);
  EXPECT_EQ(bad, 0);
}

// Avalanche over all 128 x 128 (input bit, output bit) pairs of rng_hash. Plain pcg4d misses
// [0.45, 0.55] for 2236 pairs (a flip of input bit k >= 17 reaches only output bits >= k - 16);
// rng_hash's final xorshift brings that to about 150. The bound keeps it there.
constexpr int k_max_weak_pairs = 200;

TEST(RngHash, AvalancheOfAllBitsWithinBound) {
  const auto flips = avalanche_matrix();
  int bad = 0;
  for (int in_bit = 0; in_bit < 128; ++in_bit)
    for (int out_bit = 0; out_bit < 128; ++out_bit) {
      const double p = flips[static_cast<size_t>(in_bit)][static_cast<size_t>(out_bit)];
      if (p < k_avalanche_low || p > k_avalanche_high) ++bad;
    }
  std::printf("avalanche, all bits: %d of 16384 pairs outside [%.2f, %.2f]\n", bad, k_avalanche_low, k_avalanche_high);
  EXPECT_LE(bad, k_max_weak_pairs);
}

}  // namespace
