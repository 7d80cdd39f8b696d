// The BSDF layer (shaders/shared/bsdf.h), on the CPU with the code the shaders run:
//  - each lobe's sampler draws from the density bsdf_pdf claims (chi-square, several roughness
//    values and incidence angles; expected counts integrate bsdf_pdf over each bin), and its
//    sample's pdf and weight agree with bsdf_pdf and bsdf_eval;
//  - white furnace: the directional albedo (the mean sample weight) is at most 1 everywhere;
//  - GGX: D and the visible-normal density are normalised (Heitz 2014's identities), and the
//    single-scattering albedo at F0 = 1 matches a quadrature of the microfacet integral, so the
//    energy GGX loses at high roughness is the known single-scattering loss, no more, no less;
//  - reciprocity f(wo, wi) = f(wi, wo);
//  - a diffuse scene's BSDF is Lambert whatever the glossy fields say when the features lack the lobe.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "shared/bsdf.h"
#include "shared/rng.h"
#include "support/chi2.h"
#include "support/materials.h"

namespace {
using namespace icvk::gpu;

constexpr uint32_t k_all_lobes = k_feature_glossy;
constexpr int k_theta_bins = 32;
constexpr int k_phi_bins = 64;
constexpr uint32_t k_fit_samples = 400000;
// A correct sampler passes at this level 999 times in 1000 (each test below runs ~30 fits).
constexpr double k_fit_min_p = 1e-4;
constexpr uint32_t k_seed = 7;

using icvk::test::material;

vec3 incident(float theta_deg) {
  const float t = theta_deg * std::numbers::pi_v<float> / 180.0f;
  return vec3(std::sin(t), 0.0f, std::cos(t));
}

vec3 uniform3(uint32_t i, uint32_t stream) {
  const uvec4 h = rng_hash(stream, 1u, i, k_seed);
  return vec3(rng_unit_float(h.x), rng_unit_float(h.y), rng_unit_float(h.z));
}

struct Case {
  std::string name;
  GpuMaterial m;
};

std::vector<Case> glossy_cases() {
  std::vector<Case> c;
  for (float r : {0.2f, 0.5f, 1.0f}) {
    c.push_back({"conductor r=" + std::to_string(r), material(k_material_conductor, vec3(0.0f), vec3(0.9f, 0.6f, 0.3f), r)});
    c.push_back({"plastic r=" + std::to_string(r), material(k_material_plastic, vec3(0.5f, 0.3f, 0.2f), vec3(0.04f), r)});
  }
  c.push_back({"plastic metallic=0.5", material(k_material_plastic, vec3(0.7f), vec3(0.04f), 0.4f, 0.5f)});
  for (float n : {5.0f, 50.0f, 200.0f}) {
    c.push_back({"phong n=" + std::to_string(n),
                 material(k_material_phong, vec3(0.3f), vec3(0.6f), 0.0f, 0.0f, 1.0f, n)});
  }
  return c;
}

// Samples bsdf_sample from wo; every sample's pdf and weight are checked against bsdf_pdf and
// bsdf_eval on the way. A rejected sample (pdf 0) lands in an extra bin whose expected count is
// the probability mass the pdf puts outside the hemisphere (1 - its integral).
icvk::test::Chi2Result fit(const Bsdf& b, vec3 wo, uint32_t stream) {
  std::vector<double> observed(k_theta_bins * k_phi_bins + 1, 0.0);
  for (uint32_t i = 0; i < k_fit_samples; ++i) {
    const BsdfSample s = bsdf_sample(b, wo, uniform3(i, stream));
    if (!(s.pdf > 0.0f)) {
      observed.back() += 1.0;
      continue;
    }
    const float pdf = bsdf_pdf(b, wo, s.wi);
    EXPECT_NEAR(s.pdf, pdf, 1e-4f * pdf) << "sample " << i;
    const vec3 w = bsdf_eval(b, wo, s.wi) * (s.wi.z / pdf);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.weight[c], w[c], 1e-4f * std::max(1.0f, w[c])) << "sample " << i;
    const int bin = icvk::test::hemisphere_bin(s.wi, k_theta_bins, k_phi_bins);
    EXPECT_GE(bin, 0);
    if (bin >= 0) observed[size_t(bin)] += 1.0;
  }
  const auto pdf = [&](const glm::dvec3& d) { return double(bsdf_pdf(b, wo, vec3(d))); };
  std::vector<double> expected = icvk::test::hemisphere_expected_counts(pdf, k_theta_bins, k_phi_bins, k_fit_samples);
  double inside = 0.0;
  for (double e : expected) inside += e;
  expected.push_back(std::max(0.0, double(k_fit_samples) - inside));
  return icvk::test::chi2_test(observed, expected);
}

TEST(BsdfSampling, EachLobeDrawsFromItsPdf) {
  uint32_t stream = 0;
  for (const Case& c : glossy_cases()) {
    const Bsdf b = material_bsdf(k_all_lobes, c.m);
    for (float theta : {0.0f, 35.0f, 75.0f}) {
      const icvk::test::Chi2Result r = fit(b, incident(theta), ++stream);
      std::printf("%-24s theta_o %4.0f: %s\n", c.name.c_str(), double(theta), r.summary.c_str());
      EXPECT_GE(r.p_value, k_fit_min_p) << c.name << " theta_o " << theta << ": " << r.summary;
    }
  }
}

TEST(BsdfSampling, LambertIsCosineSamplingWithTheAlbedoAsWeight) {
  const Bsdf b = material_bsdf(k_all_lobes, material(k_material_diffuse, vec3(0.2f, 0.5f, 0.8f), vec3(1.0f), 0.3f));
  for (uint32_t i = 0; i < 1000; ++i) {
    const vec3 u = uniform3(i, 99);
    const BsdfSample s = bsdf_sample(b, incident(40.0f), u);
    const vec3 want = sample_cosine_hemisphere(vec2(u.y, u.z));
    EXPECT_EQ(s.wi, want);
    EXPECT_EQ(s.weight, vec3(0.2f, 0.5f, 0.8f));
  }
}

// A negative control: the chi-square fit rejects a pdf that is not the sampler's (the conductor's
// samples against a rougher conductor's pdf).
TEST(BsdfSampling, FitRejectsAWrongPdf) {
  const Bsdf sampled = material_bsdf(k_all_lobes, material(k_material_conductor, vec3(0.0f), vec3(1.0f), 0.5f));
  Bsdf claimed = sampled;
  claimed.alpha *= 1.1f;
  std::vector<double> observed(k_theta_bins * k_phi_bins, 0.0);
  const vec3 wo = incident(35.0f);
  for (uint32_t i = 0; i < k_fit_samples; ++i) {
    const BsdfSample s = bsdf_sample(sampled, wo, uniform3(i, 1234));
    const int bin = s.pdf > 0.0f ? icvk::test::hemisphere_bin(s.wi, k_theta_bins, k_phi_bins) : -1;
    if (bin >= 0) observed[size_t(bin)] += 1.0;
  }
  const auto pdf = [&](const glm::dvec3& d) { return double(bsdf_pdf(claimed, wo, vec3(d))); };
  const std::vector<double> expected =
      icvk::test::hemisphere_expected_counts(pdf, k_theta_bins, k_phi_bins, k_fit_samples);
  const icvk::test::Chi2Result r = icvk::test::chi2_test(observed, expected);
  std::printf("conductor alpha vs alpha * 1.1 pdf: %s\n", r.summary.c_str());
  EXPECT_LT(r.p_value, 1e-6) << r.summary;
}

// Mean and standard error of the sample weight (its max channel): the directional albedo.
struct Albedo {
  double mean = 0.0;
  double std_error = 0.0;
};

Albedo directional_albedo(const Bsdf& b, vec3 wo, uint32_t n, uint32_t stream) {
  double sum = 0.0, sum2 = 0.0;
  for (uint32_t i = 0; i < n; ++i) {
    const BsdfSample s = bsdf_sample(b, wo, uniform3(i, stream));
    const double w = s.pdf > 0.0f ? double(max3(s.weight)) : 0.0;
    sum += w;
    sum2 += w * w;
  }
  Albedo a;
  a.mean = sum / n;
  a.std_error = std::sqrt(std::max(0.0, sum2 / n - a.mean * a.mean) / n);
  return a;
}

TEST(BsdfEnergy, WhiteFurnaceReflectsAtMostOne) {
  const std::vector<Case> white = {
      {"lambert", material(k_material_diffuse, vec3(1.0f), vec3(1.0f), 0.5f)},
      {"conductor r=0.05", material(k_material_conductor, vec3(0.0f), vec3(1.0f), 0.05f)},
      {"conductor r=0.5", material(k_material_conductor, vec3(0.0f), vec3(1.0f), 0.5f)},
      {"conductor r=1", material(k_material_conductor, vec3(0.0f), vec3(1.0f), 1.0f)},
      {"plastic r=0.1", material(k_material_plastic, vec3(1.0f), vec3(0.04f), 0.1f)},
      {"plastic r=0.6", material(k_material_plastic, vec3(1.0f), vec3(0.04f), 0.6f)},
      {"plastic r=0.6 f0=1", material(k_material_plastic, vec3(1.0f), vec3(1.0f), 0.6f)},
      {"plastic metallic 0.5", material(k_material_plastic, vec3(1.0f), vec3(0.04f), 0.3f, 0.5f)},
      {"phong n=1", material(k_material_phong, vec3(0.5f), vec3(0.5f), 0.0f, 0.0f, 1.0f, 1.0f)},
      {"phong n=100", material(k_material_phong, vec3(0.0f), vec3(1.0f), 0.0f, 0.0f, 1.0f, 100.0f)},
  };
  uint32_t stream = 500;
  for (const Case& c : white) {
    const Bsdf b = material_bsdf(k_all_lobes, c.m);
    for (float theta : {0.0f, 30.0f, 60.0f, 80.0f, 89.0f}) {
      const Albedo a = directional_albedo(b, incident(theta), 200000, ++stream);
      std::printf("%-22s theta_o %4.0f: albedo %.4f +- %.4f\n", c.name.c_str(), double(theta), a.mean, a.std_error);
      EXPECT_LE(a.mean, 1.0 + 4.0 * a.std_error + 1e-4) << c.name << " theta_o " << theta;
    }
  }
}

// Heitz 2014 ("Understanding the Masking-Shadowing Function"), eqs. 4 and 18: the projected
// normal distribution and the visible normals both integrate to 1.
TEST(BsdfGgx, DistributionAndVisibleNormalsAreNormalised) {
  for (float alpha : {0.05f, 0.3f, 1.0f}) {
    for (float theta : {0.0f, 45.0f, 80.0f}) {
      const vec3 wo = incident(theta);
      const int nt = 2048, np = 256;
      double projected = 0.0, visible = 0.0;
      for (int i = 0; i < nt; ++i) {
        const double th = (i + 0.5) * (std::numbers::pi / 2) / nt;
        for (int j = 0; j < np; ++j) {
          const double ph = (j + 0.5) * 2 * std::numbers::pi / np;
          const vec3 h(float(std::sin(th) * std::cos(ph)), float(std::sin(th) * std::sin(ph)), float(std::cos(th)));
          const double dw = std::sin(th) * (std::numbers::pi / 2 / nt) * (2 * std::numbers::pi / np);
          const double d = ggx_d(alpha, h.z);
          projected += d * h.z * dw;
          const double g1 = 1.0 / (1.0 + ggx_lambda(alpha, wo.z));
          visible += g1 * std::max(0.0f, dot(wo, h)) * d / wo.z * dw;
        }
      }
      EXPECT_NEAR(projected, 1.0, 2e-3) << "alpha " << alpha;
      EXPECT_NEAR(visible, 1.0, 2e-3) << "alpha " << alpha << " theta_o " << theta;
    }
  }
}

// E(mu) of the conductor at F0 = 1, by quadrature of f cos over the hemisphere of wi (not using
// the sampler), against the sampler's mean weight G2 / G1: one curve from two computations. The
// quadrature table is the single-scattering loss 1 - E that Kulla & Conty (2017) compensate.
TEST(BsdfGgx, SingleScatteringAlbedoAtF0OneMatchesQuadrature) {
  std::printf("GGX single-scattering albedo E(mu) at F0 = 1 (quadrature | sampled)\n");
  uint32_t stream = 900;
  for (float r : {0.25f, 0.5f, 0.75f, 1.0f}) {
    const Bsdf b = material_bsdf(k_all_lobes, material(k_material_conductor, vec3(0.0f), vec3(1.0f), r));
    std::printf("  roughness %.2f:", double(r));
    for (float mu : {1.0f, 0.7f, 0.4f, 0.15f}) {
      const vec3 wo(std::sqrt(1.0f - mu * mu), 0.0f, mu);
      const int nt = 1024, np = 512;
      double e = 0.0;
      for (int i = 0; i < nt; ++i) {
        const double th = (i + 0.5) * (std::numbers::pi / 2) / nt;
        for (int j = 0; j < np; ++j) {
          const double ph = (j + 0.5) * 2 * std::numbers::pi / np;
          const vec3 wi(float(std::sin(th) * std::cos(ph)), float(std::sin(th) * std::sin(ph)), float(std::cos(th)));
          const double dw = std::sin(th) * (std::numbers::pi / 2 / nt) * (2 * std::numbers::pi / np);
          e += double(bsdf_eval(b, wo, wi).x) * wi.z * dw;
        }
      }
      const Albedo a = directional_albedo(b, wo, 400000, ++stream);
      std::printf("  mu %.2f: %.4f | %.4f", double(mu), e, a.mean);
      EXPECT_NEAR(a.mean, e, 4.0 * a.std_error + 3e-3) << "roughness " << r << " mu " << mu;
      EXPECT_LE(e, 1.0 + 1e-3);
    }
    std::printf("\n");
  }
  // Two points of the known curve in closed form. At alpha = 1, D = 1/pi and G1 = 2 cos / (1 + cos),
  // and at normal incidence the integral is 4 int_{1/sqrt2}^1 (c - 1 / (2c)) dc = 1 - ln 2.
  // Smooth metal loses nothing: E -> 1 as alpha -> 0.
  const Bsdf rough = material_bsdf(k_all_lobes, material(k_material_conductor, vec3(0.0f), vec3(1.0f), 1.0f));
  const Albedo at_normal = directional_albedo(rough, incident(0.0f), 400000, 2);
  EXPECT_NEAR(at_normal.mean, 1.0 - std::numbers::ln2, 4.0 * at_normal.std_error);
  const Bsdf smooth = material_bsdf(k_all_lobes, material(k_material_conductor, vec3(0.0f), vec3(1.0f), 0.1f));
  EXPECT_GT(directional_albedo(smooth, incident(0.0f), 100000, 1).mean, 0.999);
}

TEST(BsdfEval, IsReciprocal) {
  uint32_t stream = 1500;
  for (const Case& c : glossy_cases()) {
    const Bsdf b = material_bsdf(k_all_lobes, c.m);
    for (uint32_t i = 0; i < 2000; ++i) {
      const vec3 u = uniform3(i, ++stream);
      const vec3 wo = sample_cosine_hemisphere(vec2(u.x, u.y));
      const vec3 wi = sample_cosine_hemisphere(vec2(u.z, rng_unit_float(rng_hash(stream, 2u, i, k_seed).x)));
      const vec3 a = bsdf_eval(b, wo, wi);
      const vec3 r = bsdf_eval(b, wi, wo);
      for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(a[ch], r[ch], 1e-4f * std::max(1.0f, a[ch])) << c.name;
    }
  }
}

TEST(BsdfEval, BelowTheSurfaceIsZero) {
  for (const Case& c : glossy_cases()) {
    const Bsdf b = material_bsdf(k_all_lobes, c.m);
    EXPECT_EQ(bsdf_eval(b, incident(30.0f), vec3(0.0f, 0.6f, -0.8f)), vec3(0.0f)) << c.name;
    EXPECT_EQ(bsdf_pdf(b, incident(30.0f), vec3(0.0f, 0.6f, -0.8f)), 0.0f) << c.name;
    EXPECT_EQ(bsdf_eval(b, vec3(0.0f, 0.6f, -0.8f), incident(30.0f)), vec3(0.0f)) << c.name;
  }
}

// Without the feature bits (a diffuse scene's kernels), every material is Lambert: the glossy code
// is folded away and a material's lobe fields are never read.
TEST(BsdfFeatures, LobesOutsideTheFeatureMaskAreLambert) {
  const Bsdf b = material_bsdf(0u, material(k_material_conductor, vec3(0.4f), vec3(1.0f), 0.2f));
  EXPECT_EQ(b.type, k_material_diffuse);
  EXPECT_EQ(bsdf_eval(b, incident(10.0f), incident(20.0f)), vec3(0.4f) * k_inv_pi);
  EXPECT_EQ(material_bsdf(k_feature_phong, material(k_material_plastic, vec3(0.4f), vec3(1.0f), 0.2f)).type,
            k_material_diffuse);
}

// The Lambertian part the cache serves never exceeds what the BSDF reflects diffusely, and is
// all of a Lambert or Phong kd, none of a conductor.
TEST(BsdfLambertPart, MatchesEachLobe) {
  const vec3 wo = incident(30.0f);
  EXPECT_EQ(bsdf_lambert_part(material_bsdf(k_all_lobes, material(k_material_diffuse, vec3(0.3f), vec3(1.0f), 0.5f)), wo),
            vec3(0.3f));
  EXPECT_EQ(bsdf_lambert_part(material_bsdf(k_all_lobes, material(k_material_conductor, vec3(0.3f), vec3(1.0f), 0.5f)), wo),
            vec3(0.0f));
  EXPECT_EQ(bsdf_lambert_part(
                material_bsdf(k_all_lobes, material(k_material_phong, vec3(0.3f), vec3(0.5f), 0.0f, 0.0f, 1.0f, 10.0f)), wo),
            vec3(0.3f));
  const vec3 k = bsdf_lambert_part(material_bsdf(k_all_lobes, material(k_material_plastic, vec3(0.5f), vec3(0.04f), 0.5f)), wo);
  EXPECT_GT(k.x, 0.45f);
  EXPECT_LT(k.x, 0.5f);
}

}  // namespace

namespace {
using namespace icvk::gpu;

// Why plastic departs from glTF appendix B (shared/bsdf.h): its base weight 1 - max(Fd(v.h))
// makes a white plastic reflect more than it receives at grazing incidence. Estimated here with
// the plastic's own sampler (any density positive where f is works).
TEST(BsdfEnergy, GltfAppendixBWeightingReflectsMoreThanOneAtGrazing) {
  const Bsdf b = material_bsdf(k_feature_glossy, [] {
    GpuMaterial m{};
    m.flags = k_material_plastic;
    m.albedo = vec3(1.0f);
    m.specular = vec3(0.04f);
    m.roughness = 0.1f;
    m.specular_weight = 1.0f;
    return m;
  }());
  const vec3 wo(std::sin(1.4f), 0.0f, std::cos(1.4f));  // 80 degrees
  double sum = 0.0;
  const uint32_t n = 200000;
  for (uint32_t i = 0; i < n; ++i) {
    const uvec4 h = rng_hash(3u, 1u, i, 11u);
    const BsdfSample s = bsdf_sample(b, wo, vec3(rng_unit_float(h.x), rng_unit_float(h.y), rng_unit_float(h.z)));
    if (!(s.pdf > 0.0f)) continue;
    const vec3 hv = normalize(wo + s.wi);
    const float fd = max3(schlick_fresnel(b.specular, dot(wo, hv)));
    const float f = (1.0f - fd) * k_inv_pi + fd * ggx_specular(b.alpha, wo, s.wi, hv);
    sum += double(f * s.wi.z / s.pdf);
  }
  std::printf("glTF appendix B white plastic, roughness 0.1, theta_o 80: albedo %.3f\n", sum / n);
  EXPECT_GT(sum / n, 1.2);
}

}  // namespace
