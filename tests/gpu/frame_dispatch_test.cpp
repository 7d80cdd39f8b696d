// Orthonormal frames on the GPU: orthonormal to 1e-6 for 10^6 normals (including +-z and near
// +-z), and equal to the CPU's within 2 ulp at unit scale.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "shared/frame.h"
#include "shared/rng.h"
#include "support/gpu_env.h"
#include "support/unit_dispatch.h"

namespace icvk::test {
namespace {
using namespace icvk::gpu;

constexpr float k_orthonormal_tol = 1e-6f;
constexpr float k_max_ulps = 2.0f;

std::vector<vec4> test_normals() {
  std::vector<vec4> ns;
  auto add = [&](double x, double y, double z) {
    double l = std::sqrt(x * x + y * y + z * z);
    ns.push_back(vec4(static_cast<float>(x / l), static_cast<float>(y / l), static_cast<float>(z / l), 0.0f));
  };
  for (double s : {1.0, -1.0}) {
    add(0, 0, s);
    add(s, 0, 0);
    add(0, s, 0);
    add(1e-20, 1e-20, s);
    add(-1e-20, 3e-20, s);
    for (int k = 1; k <= 7; ++k) {
      double e = std::pow(10.0, -k);
      add(e, 0.5 * e, s);
      add(-e, e, s);
    }
  }
  while (ns.size() < 1000000) {  // uniform on the sphere
    uint32_t i = static_cast<uint32_t>(ns.size());
    vec2 u = rng_2d(i, 0u, 0u, 5u);
    double z = 1.0 - 2.0 * u.x, r = std::sqrt(std::max(0.0, 1.0 - z * z)), phi = 2.0 * 3.14159265358979323846 * u.y;
    add(r * std::cos(phi), r * std::sin(phi), z);
  }
  return ns;
}

using FrameDispatch = GpuTest;

TEST_F(FrameDispatch, OrthonormalAndEqualToCpu) {
  std::vector<vec4> normals = test_normals();
  std::vector<FrameSample> gpu =
      unit_dispatch<FrameSample, vec4>("tests/frame_probe", normals, static_cast<uint32_t>(normals.size()), normals.size());
  float worst_ortho = 0, worst_diff = 0;
  size_t bad = 0;
  for (size_t i = 0; i < normals.size(); ++i) {
    vec3 n(normals[i].x, normals[i].y, normals[i].z);
    vec3 t(gpu[i].tangent.x, gpu[i].tangent.y, gpu[i].tangent.z);
    vec3 b(gpu[i].bitangent.x, gpu[i].bitangent.y, gpu[i].bitangent.z);
    float e = std::max({std::fabs(dot(t, b)), std::fabs(dot(t, n)), std::fabs(dot(b, n)), std::fabs(length(t) - 1.0f),
                        std::fabs(length(b) - 1.0f), length(cross(t, b) - n)});
    worst_ortho = std::max(worst_ortho, e);
    vec3 ct, cb;
    frame_from_normal(n, ct, cb);
    for (int c = 0; c < 3; ++c) {
      worst_diff = std::max({worst_diff, std::fabs(t[c] - ct[c]), std::fabs(b[c] - cb[c])});
      if ((!within_ulps(t[c], ct[c], k_max_ulps, 1.0f) || !within_ulps(b[c], cb[c], k_max_ulps, 1.0f)) && ++bad <= 5)
        ADD_FAILURE() << "normal " << i << " (" << n.x << "," << n.y << "," << n.z << ") component " << c;
    }
    if (e > k_orthonormal_tol && ++bad <= 5)
      ADD_FAILURE() << "normal " << i << " (" << n.x << "," << n.y << "," << n.z << "): orthonormality error " << e;
  }
  EXPECT_EQ(bad, 0u);
  std::cerr << normals.size() << " frames: max orthonormality error " << worst_ortho << ", max |GPU - CPU| " << worst_diff << "\n";
}

}  // namespace
}  // namespace icvk::test
