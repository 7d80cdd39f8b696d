// Hemispherical harmonics and BSDF tables on the GPU (shaders/tests/hsh_probe.comp): the basis
// values and the light a record reflects through a table equal the CPU's (the same shared code).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "rc/bsdf_projection.h"
#include "support/gpu_env.h"
#include "support/unit_dispatch.h"

namespace icvk::test {
namespace {
using namespace icvk::gpu;

using HshDispatch = GpuTest;

TEST_F(HshDispatch, BasisAndReflectedLightMatchTheCpu) {
  constexpr uint32_t k_order = 8, k_count = 256;
  GpuMaterial m{};
  m.flags = k_material_conductor;
  m.specular = vec3(0.95f, 0.64f, 0.54f);
  m.roughness = 0.4f;
  BsdfTableShape shape;
  shape.order = k_order;
  shape.cos_samples = 16;
  shape.slices = 3;
  shape.roughness_lo = 0.3f;
  shape.roughness_hi = 0.6f;
  shape.samples = 2048;  // the GPU reads what the CPU reads: accuracy is not under test here
  BsdfTable table = tabulate_bsdf(m, k_feature_glossy, shape);

  std::mt19937 rng(5);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<vec4> input;
  for (uint32_t i = 0; i < k_count; ++i) {
    float z = i == 0 ? 1.0f : unit(rng), phi = 6.2831853f * unit(rng);
    float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    input.emplace_back(r * std::cos(phi), r * std::sin(phi), z, 0.0f);
  }
  vec3 mu[k_hsh_max_count] = {};
  for (uint32_t j = 0; j < hsh_count(k_order); ++j) mu[j] = vec3(unit(rng), unit(rng), unit(rng)) * (1.0f / float(1 + j));
  for (const vec3& c : mu) input.emplace_back(c, 0.0f);
  input.insert(input.end(), table.texels.begin(), table.texels.end());

  UnitDispatchParams p{};
  p.param0 = k_order;
  p.param1 = shape.cos_samples;
  const float roughness = 0.5f;
  p.fparams = vec4(float(shape.slices), shape.roughness_lo, shape.roughness_hi, roughness);
  constexpr uint32_t k_stride = k_hsh_max_count + 4;
  std::vector<float> gpu = unit_dispatch<float, vec4>("tests/hsh_probe", input, k_count, size_t(k_count) * k_stride, p);

  float worst_basis = 0.0f, worst_lo = 0.0f;
  float h[k_hsh_max_count];
  for (uint32_t i = 0; i < k_count; ++i) {
    vec3 w(input[i]);
    hsh_eval(k_order, w, h);
    for (uint32_t j = 0; j < hsh_count(k_order); ++j) {
      float d = std::abs(gpu[i * k_stride + j] - h[j]);
      worst_basis = std::max(worst_basis, d / std::max(1.0f, std::abs(h[j])));
    }
    vec3 lo = table_reflected(table, roughness, w, mu);
    for (int c = 0; c < 3; ++c) {
      float d = std::abs(gpu[i * k_stride + k_hsh_max_count + c] - lo[c]);
      worst_lo = std::max(worst_lo, d / std::max(1e-3f, std::abs(lo[c])));
    }
  }
  std::cerr << "largest |GPU - CPU|: basis " << worst_basis << ", L_o (relative) " << worst_lo << "\n";
  // Float recurrences and sums of up to 100 terms: a few ulp of the largest term.
  EXPECT_LT(worst_basis, 2e-5f);
  EXPECT_LT(worst_lo, 1e-4f);
}

}  // namespace
}  // namespace icvk::test
