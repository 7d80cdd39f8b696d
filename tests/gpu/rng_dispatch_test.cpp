// The counter-based RNG on the GPU is bit-identical to the CPU: same hash words, same floats.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "shared/rng.h"
#include "support/gpu_env.h"
#include "support/unit_dispatch.h"

namespace icvk::test {
namespace {
using namespace icvk::gpu;

using RngDispatch = GpuTest;

TEST_F(RngDispatch, BitwiseEqualToCpu) {
  std::vector<uvec4> keys;
  // Structured keys as the renderer uses them, plus the extremes of every word.
  for (uint32_t s = 0; s < 64; ++s)
    for (uint32_t d = 0; d < 8; ++d)
      for (uint32_t i = 0; i < 16; ++i) keys.push_back(uvec4(s * 7919u, d, i, 1234u));
  for (uint32_t x : {0u, 1u, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu})
    for (uint32_t y : {0u, 0xFFFFFFFFu}) keys.push_back(uvec4(x, y, x ^ y, ~x));
  for (uint32_t i = 0; i < 4096; ++i) keys.push_back(pcg4d(uvec4(i, 99u, 7u, 3u)));  // scattered keys

  std::vector<uvec4> gpu = unit_dispatch<uvec4, uvec4>("tests/rng_probe", keys, static_cast<uint32_t>(keys.size()), 2 * keys.size());
  size_t mismatches = 0;
  for (size_t i = 0; i < keys.size(); ++i) {
    uvec4 h = rng_hash(keys[i].x, keys[i].y, keys[i].z, keys[i].w);
    uvec4 f;
    for (int c = 0; c < 4; ++c) {
      float v = rng_unit_float(h[c]);
      std::memcpy(&f[c], &v, 4);
    }
    if (gpu[2 * i] != h || gpu[2 * i + 1] != f) {
      if (++mismatches <= 5)
        ADD_FAILURE() << "key " << i << " (" << keys[i].x << "," << keys[i].y << "," << keys[i].z << "," << keys[i].w
                      << "): GPU hash " << gpu[2 * i].x << " vs CPU " << h.x;
    }
  }
  EXPECT_EQ(mismatches, 0u) << "of " << keys.size() << " keys";
}

}  // namespace
}  // namespace icvk::test
