// Glossy BSDFs projected onto hemispherical harmonics (src/rc/bsdf_projection.cpp, read back
// through shaders/shared/rc_bsdf.h as the shaders will):
//  - table entries against a direct deterministic quadrature of f H, every lobe;
//  - the constant-radiance furnace: L_o equals L times the directional albedo, every lobe, at view
//    directions between the table's samples and at any azimuth;
//  - light reflected from a non-constant L through the table against direct integration, with the
//    error falling with the order;
//  - textured roughness: a table of slices, read between them, matches a table made at that value;
//  - textured albedo and metallic: a table of corners, combined by a pixel's albedo and metallic,
//    matches a table made at that material, every glossy lobe;
//  - the order mapping: truncation error falls with the order, and glossier lobes need more
//    (the mapping is printed; docs/radiance-cache.md has it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "rc/bsdf_projection.h"
#include "rc/record_reads.h"
#include "support/hemisphere_quadrature.h"
#include "support/materials.h"
#include "util/hammersley.h"

namespace {
using namespace icvk;
using namespace icvk::gpu;
using icvk::test::hemisphere_quadrature;
using icvk::test::QuadratureNode;

constexpr uint32_t k_features = k_feature_glossy;

// Phong's exponent is material()'s last argument; these tests leave the specular weight at 1.
GpuMaterial material(uint32_t type, vec3 albedo, vec3 specular, float roughness, float metallic = 0.0f,
                     float exponent = 0.0f) {
  return icvk::test::material(type, albedo, specular, roughness, metallic, 1.0f, exponent);
}

struct Case {
  std::string name;
  GpuMaterial m;
};

std::vector<Case> lobes() {
  return {{"gold GGX r=0.3", material(k_material_conductor, vec3(0.0f), vec3(1.0f, 0.78f, 0.34f), 0.3f)},
          {"steel GGX r=0.6", material(k_material_conductor, vec3(0.0f), vec3(0.56f, 0.57f, 0.58f), 0.6f)},
          {"red plastic r=0.4", material(k_material_plastic, vec3(0.6f, 0.1f, 0.1f), vec3(0.04f), 0.4f)},
          {"half-metal plastic r=0.5", material(k_material_plastic, vec3(0.8f, 0.7f, 0.2f), vec3(0.04f), 0.5f, 0.5f)},
          {"Phong n=20", material(k_material_phong, vec3(0.3f), vec3(0.5f), 0.0f, 0.0f, 20.0f)},
          {"Lambert", material(k_material_diffuse, vec3(0.7f, 0.5f, 0.3f), vec3(0.0f), 0.0f)}};
}

glm::vec3 view(float cos_o, float phi = 0.0f) {
  float s = std::sqrt(1.0f - cos_o * cos_o);
  return {s * std::cos(phi), s * std::sin(phi), cos_o};
}

// Peaked lobes: 16 pieces of 32 Gauss-Legendre nodes in cos theta, 384 in phi.
const std::vector<QuadratureNode>& fine_quadrature() {
  static const std::vector<QuadratureNode> q = hemisphere_quadrature(32, 384, 16);
  return q;
}

TEST(BsdfProjection, EntriesMatchADirectQuadratureForEveryLobe) {
  constexpr uint32_t k_order = 6;
  float h[k_hsh_max_count];
  for (const Case& c : lobes()) {
    Bsdf b = material_bsdf(k_features, c.m);
    for (float cos_o : {0.25f, 0.6f, 0.95f}) {
      glm::vec3 wo = view(cos_o);
      std::vector<glm::dvec3> direct(rc_even_count(k_order), glm::dvec3(0.0));
      for (const QuadratureNode& node : fine_quadrature()) {
        glm::dvec3 g = glm::dvec3(bsdf_eval(b, wo, node.w)) * node.weight;
        hsh_eval(k_order, node.w, h);
        for (int l = 0; l < int(k_order); ++l)
          for (int m = 0; m <= l; ++m) direct[rc_even_index(l, m)] += g * double(h[hsh_index(l, m)]);
      }
      std::vector<glm::vec3> sampled = project_bsdf(b, cos_o, k_order, BsdfTableShape{}.samples);
      // Relative to the largest entry (the lobe's scale): the sampled quadrature's noise.
      double scale = 0.0;
      for (const glm::dvec3& d : direct) scale = std::max(scale, glm::length(d));
      double worst = 0.0;
      for (size_t i = 0; i < direct.size(); ++i)
        worst = std::max(worst, glm::length(glm::dvec3(sampled[i]) - direct[i]) / scale);
      std::printf("%-26s cos_o %.2f: largest entry %.4f, worst difference %.2e of it\n", c.name.c_str(), cos_o, scale,
                  worst);
      EXPECT_LT(worst, 3e-3) << c.name << " cos_o " << cos_o;
    }
  }
}

// Directional albedo by the BSDF's own sampler (the mean of bsdf_sample's weight f cos / pdf, as
// bsdf_test's furnace takes it): 2^16 points, Hammersley in the direction and a random lobe choice.
glm::dvec3 albedo(const Bsdf& b, glm::vec3 wo) {
  constexpr uint32_t k_n = 1u << 16;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  glm::dvec3 a(0.0);
  for (uint32_t i = 0; i < k_n; ++i) {
    glm::vec2 h = icvk::hammersley(i, k_n);
    glm::vec3 u(unit(rng), h.x, h.y);
    a += glm::dvec3(bsdf_sample(b, wo, glm::min(u, glm::vec3(0.99999994f))).weight);
  }
  return a / double(k_n);
}

TEST(BsdfProjection, ConstantRadianceFurnaceGivesTheAlbedoForEveryLobe) {
  BsdfTableShape shape;
  shape.order = 4;
  // L = 2 everywhere: L cos lies in bands 0 and 1.
  glm::vec3 mu[k_hsh_max_count] = {};
  mu[hsh_index(0, 0)] = glm::vec3(2.0f * 0.5f * std::sqrt(k_two_pi));
  mu[hsh_index(1, 0)] = glm::vec3(2.0f * 0.5f / hsh_normalization(1, 0));
  double worst_on = 0.0, worst_between = 0.0;
  for (const Case& c : lobes()) {
    shape.roughness_lo = shape.roughness_hi = c.m.roughness;
    BsdfTable t = tabulate_bsdf(c.m, k_features, shape);
    Bsdf b = material_bsdf(k_features, c.m);
    // At the table's own cosines (i + 0.5) / 32 the projection is all there is to it; between them
    // linear interpolation adds to it. Measured: 0.27 % and 0.29 % at worst, the reference itself
    // noisy to about 0.2 % (Phong at grazing: half its lobe is below the horizon).
    for (float cos_o : {0.109375f, 0.515625f, 0.828125f, 0.12f, 0.5f, 0.83f}) {
      bool on_sample = std::abs(cos_o * 32.0f - 0.5f - std::round(cos_o * 32.0f - 0.5f)) < 1e-4f;
      glm::dvec3 expected = 2.0 * albedo(b, view(cos_o));  // isotropic: the same at every phi
      for (float phi : {0.0f, 2.1f}) {
        glm::vec3 wo = view(cos_o, phi);
        glm::vec3 got = table_reflected(t, c.m.roughness, wo, mu);
        for (int k = 0; k < 3; ++k) {
          EXPECT_NEAR(got[k], expected[k], (on_sample ? 3e-3 : 1e-2) * std::max(1.0, expected[k]))
              << c.name << " cos_o " << cos_o;
          double rel = std::abs(got[k] - expected[k]) / std::max(1e-3, expected[k]);
          (on_sample ? worst_on : worst_between) = std::max(on_sample ? worst_on : worst_between, rel);
        }
      }
    }
  }
  std::printf("furnace: worst relative error %.3f%% at the table's cosines, %.3f%% between them\n", 100.0 * worst_on,
              100.0 * worst_between);
}

TEST(BsdfProjection, ReflectedLightMatchesDirectIntegrationAndImprovesWithOrder) {
  // Incident radiance: a soft bright lobe over a dim constant (indirect light's shape).
  glm::vec3 axis = glm::normalize(glm::vec3(-0.5f, 0.2f, 0.8f));
  auto incident = [axis](glm::vec3 w) { return 0.2 + 3.0 * std::exp(4.0 * (double(glm::dot(w, axis)) - 1.0)); };
  const std::vector<QuadratureNode>& q = fine_quadrature();
  // The record: mu of L cos to order 8, by quadrature (a record of order n: its bands from n on
  // left out).
  glm::vec3 mu_full[k_hsh_max_count] = {};
  float h[k_hsh_max_count];
  for (const QuadratureNode& node : hemisphere_quadrature(48, 96)) {
    hsh_eval(8, node.w, h);
    double v = incident(node.w) * double(node.w.z) * node.weight;
    for (uint32_t i = 0; i < hsh_count(8); ++i) mu_full[i] += glm::vec3(float(v * h[i]));
  }
  for (const Case& c : lobes()) {
    if (c.m.flags == k_material_diffuse || c.m.flags == k_material_phong) continue;
    Bsdf b = material_bsdf(k_features, c.m);
    glm::vec3 wo = view(0.7f, 0.4f);
    double expected = 0.0;
    for (const QuadratureNode& node : q)
      expected += double(luminance(bsdf_eval(b, wo, node.w))) * double(node.w.z) * incident(node.w) * node.weight;
    std::printf("%-26s L_o by quadrature %.4f; through the table:", c.name.c_str(), expected);
    double first = 0.0, last = 0.0;
    BsdfTableShape shape;
    shape.order = 8;
    shape.cos_samples = 16;  // one view is read: half the default's cosines keep the test short
    shape.roughness_lo = shape.roughness_hi = c.m.roughness;
    BsdfTable table = tabulate_bsdf(c.m, k_features, shape);
    for (uint32_t order : {2u, 4u, 6u, 8u}) {
      glm::vec3 mu[k_hsh_max_count] = {};
      for (uint32_t i = 0; i < hsh_count(order); ++i) mu[i] = mu_full[i];
      double got = luminance(table_reflected(table, c.m.roughness, wo, mu));
      double rel = std::abs(got - expected) / expected;
      std::printf(" order %u %.2f%%", order, 100.0 * rel);
      if (order == 2u) first = rel;
      last = rel;
    }
    std::printf("\n");
    EXPECT_LT(last, first) << c.name;
    EXPECT_LT(last, 0.03) << c.name;
  }
}

// Order-6 coefficients of L cos for L = floor + exp(k (w . axis - 1)): a dim floor and a bright lobe.
void lobe_light_mu(glm::vec3 axis, double floor, double k, glm::vec3 (&mu)[k_hsh_max_count]) {
  axis = glm::normalize(axis);
  float h[k_hsh_max_count];
  for (const QuadratureNode& node : hemisphere_quadrature(24, 32)) {
    hsh_eval(6, node.w, h);
    double l = (floor + std::exp(k * (double(glm::dot(node.w, axis)) - 1.0))) * double(node.w.z);
    for (uint32_t i = 0; i < hsh_count(6); ++i) mu[i] += glm::vec3(float(l * node.weight * h[i]));
  }
}

TEST(BsdfProjection, TexturedRoughnessReadsBetweenSlices) {
  GpuMaterial m = material(k_material_conductor, vec3(0.0f), vec3(0.9f, 0.6f, 0.5f), 0.45f);
  BsdfTableShape sliced;
  sliced.order = 6;
  sliced.cos_samples = 16;
  sliced.samples = 8192;
  sliced.slices = 9;
  sliced.roughness_lo = 0.2f;
  sliced.roughness_hi = 1.0f;
  BsdfTable t = tabulate_bsdf(m, k_features, sliced);
  EXPECT_EQ(t.bytes(), size_t(9) * 16 * rc_even_count(6) * 16);
  BsdfTableShape single = sliced;
  single.slices = 1;
  single.roughness_lo = single.roughness_hi = 0.45f;  // halfway between slices 0.4 and 0.5
  BsdfTable exact = tabulate_bsdf(m, k_features, single);
  glm::vec3 mu[k_hsh_max_count] = {};
  lobe_light_mu(glm::vec3(0.3f, -0.2f, 0.9f), 0.5, 3.0, mu);
  for (float cos_o : {0.3f, 0.8f}) {
    glm::vec3 wo = view(cos_o, 1.0f);
    glm::vec3 a = table_reflected(t, 0.45f, wo, mu);
    glm::vec3 b = table_reflected(exact, 0.45f, wo, mu);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 0.02f * b[k]) << cos_o;
    // Clamped outside the slices' span, never extrapolated.
    glm::vec3 below = table_reflected(t, 0.05f, wo, mu);
    glm::vec3 at_lo = table_reflected(t, 0.2f, wo, mu);
    EXPECT_EQ(below, at_lo);
  }
}

// A table of corners (albedo 0 / 1 by metallic 0 / 1), read with a pixel's albedo and metallic,
// against a table made at that material: the BSDF is bilinear in them, so the two differ only by
// their quadratures' noise (the corners share one point set, drawn for a lobe that has both of
// theirs, the plain table its own).
TEST(BsdfProjection, TexturedAlbedoAndMetallicCombineCorners) {
  const std::vector<GpuMaterial> textured = {
      material(k_material_plastic, vec3(0.7f, 0.25f, 0.1f), vec3(0.04f), 0.45f, 0.35f),
      material(k_material_plastic, vec3(0.2f, 0.5f, 0.9f), vec3(0.04f, 0.05f, 0.06f), 0.7f, 1.0f),
      material(k_material_plastic, vec3(0.9f), vec3(0.04f), 0.35f, 0.0f),
      material(k_material_phong, vec3(0.35f, 0.2f, 0.6f), vec3(0.4f), 0.0f, 0.0f, 25.0f)};
  glm::vec3 mu[k_hsh_max_count] = {};
  lobe_light_mu(glm::vec3(-0.4f, 0.1f, 0.8f), 0.3, 4.0, mu);
  for (const GpuMaterial& m : textured) {
    BsdfTableShape shape;
    shape.order = 6;
    shape.cos_samples = 16;
    shape.samples = 8192;
    shape.roughness_lo = shape.roughness_hi = m.roughness;
    BsdfTable plain = tabulate_bsdf(m, k_features, shape);
    // The corners are made at one albedo and metallic; the pixel brings its own.
    GpuMaterial other = m;
    other.albedo = vec3(0.5f);
    other.metallic = 0.5f;
    shape.corners = true;
    BsdfTable corners = tabulate_bsdf(other, k_features, shape);
    EXPECT_EQ(corners.header.parts, k_rc_parts_corners);
    EXPECT_EQ(corners.bytes(), 4 * plain.bytes());
    for (float cos_o : {0.25f, 0.6f, 0.95f}) {
      glm::vec3 wo = view(cos_o, 0.7f);
      RcLobe lobe = rc_pixel_lobe(corners.header, m.roughness, m.albedo, m.metallic, true);
      ASSERT_TRUE(lobe.corners);
      glm::vec3 a = table_reflected(corners, lobe, wo, mu);
      glm::vec3 b = table_reflected(plain, m.roughness, wo, mu);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 0.01f * std::max(b[k], 1e-3f)) << m.flags << " " << cos_o;
      // A kernel without textures reads part 0 alone: the corner albedo 0, metallic 0.
      RcLobe plain_read = rc_pixel_lobe(corners.header, m.roughness, m.albedo, m.metallic, false);
      EXPECT_FALSE(plain_read.corners);
    }
  }
}

TEST(RcOrder, GlossierLobesNeedHigherOrders) {
  std::printf("reflection error by order (cap of 20 degrees; RMS over caps and views, of the lobe's reflectance):\n%-26s", "lobe");
  for (uint32_t n = 1; n <= k_hsh_max_order; ++n) std::printf(" %5u", n);
  std::printf("\n");
  std::vector<std::pair<std::string, GpuMaterial>> rows;
  for (float r : {0.2f, 0.3f, 0.4f, 0.6f, 0.8f, 1.0f}) {
    char name[64];
    std::snprintf(name, sizeof(name), "GGX conductor r=%.1f", double(r));
    rows.emplace_back(name, material(k_material_conductor, vec3(0.0f), vec3(0.9f), r));
  }
  for (float n : {5.0f, 20.0f, 80.0f}) {
    char name[64];
    std::snprintf(name, sizeof(name), "Phong ks=0.5 n=%.0f", double(n));
    rows.emplace_back(name, material(k_material_phong, vec3(0.3f), vec3(0.5f), 0.0f, 0.0f, n));
  }
  rows.emplace_back("plastic r=1.0 (glTF white)", material(k_material_plastic, vec3(0.8f), vec3(0.04f), 1.0f));
  rows.emplace_back("plastic r=0.5", material(k_material_plastic, vec3(0.6f, 0.1f, 0.1f), vec3(0.04f), 0.5f));
  rows.emplace_back("Lambert", material(k_material_diffuse, vec3(0.7f), vec3(0.0f), 0.0f));
  std::vector<float> first, last;
  std::vector<uint32_t> chosen;
  for (const auto& [name, m] : rows) {
    Bsdf b = material_bsdf(k_features, m);
    std::printf("%-26s", name.c_str());
    std::vector<float> e = rc_reflection_errors(b);
    for (float x : e) std::printf(" %5.3f", double(x));
    chosen.push_back(rc_order_for(b, k_rc_order_tolerance));
    std::printf("  -> order %u\n", chosen.back());
    // Not monotone in the order (truncating a product's sum need not be), but order 10 holds the
    // lobe far better than order 1, and never worse than order 4 by more than noise.
    first.push_back(e.front());
    last.push_back(e.back());
    if (e.front() > 1e-3f) {
      EXPECT_LT(e.back(), 0.25f * e.front()) << name;
    }
    EXPECT_LT(e.back(), e[3] + 2e-3f) << name;
  }
  // GGX rows 0-5 rougher and rougher: each needs no higher an order than the glossier one before,
  // the glossiest none that a record can serve, the roughest few; Lambert is an irradiance
  // record (order 1: f is constant, so only mu_0^0 reflects light).
  for (size_t i = 1; i < 6; ++i) {
    EXPECT_LT(last[i], last[i - 1]) << rows[i].first;
    if (chosen[i - 1] != 0) {
      EXPECT_LE(chosen[i], chosen[i - 1]) << rows[i].first;
    }
  }
  EXPECT_EQ(chosen[0], 0u);
  EXPECT_GE(chosen[1], 6u);
  EXPECT_LE(chosen[5], 3u);
  // A rough white plastic's base is weighted by 1 - Fresnel at the light's end: under uniform light
  // order 1 reflects 12 % too little (the ceiling of the glTF room was 10.7 % dark), so the
  // furnace part of the measure asks for more.
  EXPECT_GE(chosen[9], 2u) << rows[9].first;
  EXPECT_EQ(chosen.back(), 1u);
}

}  // namespace
