// Hemispherical harmonics and BSDF tables on the GPU (shaders/tests/hsh_probe.comp): the basis
// values and the light a record reflects through a table, in its own frame and in another one
// (tests/rc_rotate_probe.comp), equal the CPU's (the same shared code).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "rc/bsdf_projection.h"
#include "rc/hsh_rotation.h"
#include "rc/record_reads.h"
#include "shared/frame.h"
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

TEST_F(HshDispatch, RotatedReadMatchesTheCpu) {
  constexpr uint32_t k_order = 6, k_count = 64;
  GpuMaterial m{};
  m.flags = k_material_plastic;
  m.albedo = vec3(0.7f, 0.2f, 0.1f);
  m.specular = vec3(0.04f);
  m.specular_weight = 1.0f;
  m.roughness = 0.35f;
  BsdfTableShape shape;
  shape.order = k_order;
  shape.cos_samples = 16;
  shape.roughness_lo = shape.roughness_hi = m.roughness;
  shape.samples = 2048;
  BsdfTable table = tabulate_bsdf(m, k_feature_glossy, shape);
  TiltTable tilts = tabulate_tilts(k_order, 8, 0.785398163f, 16);

  std::mt19937 rng(9);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  RecordCoefficients rec;
  for (uint32_t j = 0; j < hsh_count(k_order); ++j) {
    rec.mu[j] = vec3(unit(rng), unit(rng), unit(rng)) / float(1 + j);
    rec.rot_x[j] = 0.3f * vec3(unit(rng) - 0.5f) / float(1 + j);
    rec.rot_y[j] = 0.3f * vec3(unit(rng) - 0.5f) / float(1 + j);
    rec.trans_x[j] = vec3(unit(rng) - 0.5f) / float(1 + j);
    rec.trans_y[j] = vec3(unit(rng) - 0.5f) / float(1 + j);
  }
  const vec2 offset(0.05f, -0.03f);
  glm::mat3 fr(1.0f);
  vec3 nq = glm::normalize(vec3(0.2f, -0.15f, 1.0f)), tq, bq;
  frame_from_normal(nq, tq, bq);
  glm::mat3 fq(tq, bq, nq);

  std::vector<vec4> input;
  for (uint32_t i = 0; i < k_count; ++i) {
    float z = 0.05f + 0.95f * unit(rng), phi = 6.2831853f * unit(rng), r = std::sqrt(1.0f - z * z);
    input.emplace_back(r * std::cos(phi), r * std::sin(phi), z, 0.0f);
  }
  for (int c = 0; c < 3; ++c) input.emplace_back(fr[c], 0.0f);
  for (int c = 0; c < 3; ++c) input.emplace_back(fq[c], 0.0f);
  size_t header = input.size();
  input.emplace_back(0.0f);
  input.emplace_back(offset, 0.0f, 0.0f);
  for (const vec3& c : rec.mu) input.emplace_back(c, 0.0f);
  for (const vec3& c : rec.rot_x) input.emplace_back(c, 0.0f);
  for (const vec3& c : rec.rot_y) input.emplace_back(c, 0.0f);
  for (const vec3& c : rec.trans_x) input.emplace_back(c, 0.0f);
  for (const vec3& c : rec.trans_y) input.emplace_back(c, 0.0f);
  uint32_t texel_base = uint32_t(input.size());
  input.insert(input.end(), table.texels.begin(), table.texels.end());
  uint32_t tilt_base = uint32_t(input.size()) * 4u;
  for (size_t i = 0; i < tilts.entries.size(); i += 4) {
    vec4 v(0.0f);
    for (size_t k = 0; k < 4 && i + k < tilts.entries.size(); ++k) v[int(k)] = tilts.entries[i + k];
    input.push_back(v);
  }
  input[header] = vec4(glm::uintBitsToFloat(texel_base), glm::uintBitsToFloat(tilt_base), float(tilts.header.samples),
                       tilts.header.max_tilt);

  UnitDispatchParams p{};
  p.param0 = k_order;
  p.param1 = shape.cos_samples;
  p.fparams = vec4(1.0f, m.roughness, m.roughness, m.roughness);
  std::vector<vec4> gpu = unit_dispatch<vec4, vec4>("tests/rc_rotate_probe", input, k_count, k_count, p);
  float worst = 0.0f;
  for (uint32_t i = 0; i < k_count; ++i) {
    vec3 cpu = rotated_reflected(table, tilts, m.roughness, vec3(input[i]), rec, fr, fq, offset);
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(gpu[i][c] - cpu[c]) / std::max(1e-3f, std::abs(cpu[c])));
  }
  std::cerr << "largest relative |GPU - CPU| of L_o read in another frame: " << worst << "\n";
  EXPECT_LT(worst, 1e-4f);
}

}  // namespace
}  // namespace icvk::test
