#include "rc/bsdf_projection.h"

#include <atomic>
#include <thread>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "util/hammersley.h"

namespace icvk {
namespace {

// Calls visit(wi, weight) with weight = 1 / (sum of N_k p_k(wi)) for a deterministic quadrature of
// `samples` points over three strategies: the BSDF's specular lobe, its cosine lobe (split by
// bsdf_specular_chance) and the uniform hemisphere (a quarter of the points, so that
// sum f H weight has bounded variance even for H / cos-like integrands). Multiple importance
// sampling with the balance heuristic: sum over points of g(wi) weight estimates the integral of g.
template <typename Visit>
void sample_hemisphere_mis(const gpu::Bsdf& b, glm::vec3 wo, uint32_t samples, Visit visit) {
  float p = gpu::bsdf_specular_chance(b, wo);
  uint32_t n_uniform = std::max(samples / 4u, 1u);
  uint32_t rest = samples - std::min(samples, n_uniform);
  uint32_t n_spec = p >= 1.0f ? rest : (p <= 0.0f ? 0u : std::clamp(uint32_t(std::lround(p * float(rest))), rest / 16u, rest - rest / 16u));
  uint32_t n_cos = rest - n_spec;
  auto density = [&](glm::vec3 wi) {
    double cos_pdf = double(gpu::cosine_hemisphere_pdf(wi.z));
    double spec_pdf = 0.0;
    if (n_spec > 0) {
      double mix = double(gpu::bsdf_pdf(b, wo, wi));
      spec_pdf = p >= 1.0f ? mix : std::max(0.0, (mix - (1.0 - double(p)) * cos_pdf) / double(p));
    }
    return double(n_spec) * spec_pdf + double(n_cos) * cos_pdf + double(n_uniform) / (2.0 * std::numbers::pi);
  };
  auto emit = [&](glm::vec3 wi) {
    if (!(wi.z > 0.0f)) return;
    double d = density(wi);
    if (d > 0.0) visit(wi, 1.0 / d);
  };
  for (uint32_t i = 0; i < n_spec; ++i) {
    glm::vec2 u = hammersley(i, n_spec);
    gpu::BsdfSample s = gpu::bsdf_sample(b, wo, glm::vec3(0.0f, u.x, u.y));  // u.x = 0: the specular lobe
    if (s.pdf > 0.0f) emit(s.wi);
  }
  for (uint32_t i = 0; i < n_cos; ++i) emit(gpu::sample_cosine_hemisphere(hammersley(i, n_cos)));
  for (uint32_t i = 0; i < n_uniform; ++i) {
    glm::vec2 u = hammersley(i, n_uniform);
    float z = 1.0f - u.x;  // (0, 1]
    glm::vec2 cs = gpu::cos_sin_turns(u.y);
    float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    emit(glm::vec3(r * cs.x, r * cs.y, z));
  }
}

glm::vec3 view_direction(float cos_o) {
  float c = std::clamp(cos_o, 0.0f, 1.0f);
  return {std::sqrt(std::max(0.0f, 1.0f - c * c)), 0.0f, c};
}

}  // namespace

std::vector<std::vector<glm::vec3>> project_bsdfs(const std::vector<gpu::Bsdf>& parts, const gpu::Bsdf& sampler,
                                                  float cos_o, uint32_t order, uint32_t samples) {
  std::vector<std::vector<glm::dvec3>> sum(parts.size(), std::vector<glm::dvec3>(gpu::rc_even_count(order), glm::dvec3(0.0)));
  float h[gpu::k_hsh_max_count];
  glm::vec3 wo = view_direction(cos_o);
  sample_hemisphere_mis(sampler, wo, samples, [&](glm::vec3 wi, double weight) {
    gpu::hsh_eval(order, wi, h);
    for (size_t p = 0; p < parts.size(); ++p) {
      glm::dvec3 f = glm::dvec3(gpu::bsdf_eval(parts[p], wo, wi)) * weight;
      for (int l = 0; l < static_cast<int>(order); ++l) {
        for (int m = 0; m <= l; ++m) sum[p][gpu::rc_even_index(l, m)] += f * double(h[gpu::hsh_index(l, m)]);
      }
    }
  });
  std::vector<std::vector<glm::vec3>> out(parts.size());
  for (size_t p = 0; p < parts.size(); ++p) out[p].assign(sum[p].begin(), sum[p].end());
  return out;
}

std::vector<glm::vec3> project_bsdf(const gpu::Bsdf& b, float cos_o, uint32_t order, uint32_t samples) {
  return project_bsdfs({b}, b, cos_o, order, samples).front();
}

gpu::Bsdf bsdf_with_roughness(const gpu::GpuMaterial& m, uint32_t features, float roughness) {
  gpu::GpuMaterial r = m;
  r.roughness = roughness;
  return gpu::material_bsdf(features, r);
}

gpu::Bsdf bsdf_corner(const gpu::GpuMaterial& m, uint32_t features, float roughness, uint32_t part) {
  gpu::GpuMaterial c = m;
  c.albedo = glm::vec3(float(part & 1u));
  c.metallic = float(part >> 1u);
  return bsdf_with_roughness(c, features, roughness);
}

BsdfTable tabulate_bsdf(const gpu::GpuMaterial& m, uint32_t features, const BsdfTableShape& shape) {
  BsdfTable t;
  t.header.base = 0;
  t.header.order = std::clamp(shape.order, 1u, gpu::k_hsh_max_order);
  t.header.cos_samples = std::max(shape.cos_samples, 2u);
  t.header.slices = std::max(shape.slices, 1u);
  t.header.roughness_lo = shape.roughness_lo;
  t.header.roughness_hi = t.header.slices > 1 ? shape.roughness_hi : shape.roughness_lo;
  t.header.parts = shape.corners ? gpu::k_rc_parts_corners : gpu::k_rc_parts_plain;
  t.header.min_roughness = shape.min_roughness;
  const uint32_t even = gpu::rc_even_count(t.header.order);
  const uint32_t parts = t.header.parts;
  const uint32_t rows = t.header.slices * t.header.cos_samples;
  t.texels.assign(size_t(rows) * even * parts, glm::vec4(0.0f));
  // Rows (slice, cos theta_o) are independent: spread over the host's threads.
  std::atomic<uint32_t> next{0};
  const auto work = [&] {
    for (uint32_t row; (row = next.fetch_add(1)) < rows;) {
      const uint32_t s = row / t.header.cos_samples, i = row % t.header.cos_samples;
      const float f = t.header.slices > 1 ? float(s) / float(t.header.slices - 1) : 0.0f;
      const float roughness = t.header.roughness_lo + f * (t.header.roughness_hi - t.header.roughness_lo);
      const float cos_o = (float(i) + 0.5f) / float(t.header.cos_samples);
      // The corners from one point set, drawn for a lobe that has both of theirs (albedo 1,
      // metallic 1/2): a quarter of the work of four, and errors that cancel in their mix.
      std::vector<gpu::Bsdf> lobes;
      for (uint32_t p = 0; p < parts; ++p)
        lobes.push_back(shape.corners ? bsdf_corner(m, features, roughness, p) : bsdf_with_roughness(m, features, roughness));
      gpu::Bsdf sampler = lobes.front();
      if (shape.corners) {
        sampler.albedo = glm::vec3(1.0f);
        sampler.metallic = 0.5f;
      }
      const std::vector<std::vector<glm::vec3>> c = project_bsdfs(lobes, sampler, cos_o, t.header.order, shape.samples);
      for (uint32_t p = 0; p < parts; ++p)
        for (uint32_t e = 0; e < even; ++e) t.texels[(size_t(row) * even + e) * parts + p] = glm::vec4(c[p][e], 0.0f);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned w = 1; w < std::max(1u, std::thread::hardware_concurrency()); ++w) pool.emplace_back(work);
  work();
  for (std::thread& th : pool) th.join();
  return t;
}

std::vector<float> rc_reflection_errors(const gpu::Bsdf& b) {
  constexpr uint32_t order = gpu::k_hsh_max_order;
  constexpr int k_views = 8;
  constexpr uint32_t k_samples = 16384;
  const float cap_cos = std::cos(20.0f * std::numbers::pi_v<float> / 180.0f);
  // Cap centres: the pole, and rings at 30 and 60 degrees (six azimuths each, so every view's
  // mirror side and its opposite are covered).
  std::vector<glm::vec3> centres{{0.0f, 0.0f, 1.0f}};
  for (float theta : {30.0f, 60.0f}) {
    float t = theta * std::numbers::pi_v<float> / 180.0f;
    for (int k = 0; k < 6; ++k) {
      float phi = float(k) * std::numbers::pi_v<float> / 3.0f;
      centres.emplace_back(std::sin(t) * std::cos(phi), std::sin(t) * std::sin(phi), std::cos(t));
    }
  }
  // Per view: the squared errors of each order, over its caps and under uniform light (views
  // are independent: spread over the host's threads, summed in view order afterwards).
  struct ViewErrors {
    std::vector<double> caps2, uniform2;
    int caps = 0;
    bool used = false;
  };
  std::vector<ViewErrors> per_view(k_views);
  const uint32_t n = gpu::hsh_count(order);
  const auto view_errors = [&](int v) {
    ViewErrors& out = per_view[size_t(v)];
    out.caps2.assign(order, 0.0);
    out.uniform2.assign(order, 0.0);
    float h[gpu::k_hsh_max_count];
    glm::vec3 wo = view_direction((float(v) + 0.5f) / float(k_views));
    // From one point set: the lobe's coefficients (all m: the caps are not symmetric about the
    // view's plane), each cap's mu, and both L_o.
    std::vector<double> f_lm(n, 0.0);
    std::vector<std::vector<double>> mu(centres.size(), std::vector<double>(n, 0.0));
    std::vector<double> exact(centres.size(), 0.0);
    std::vector<double> mu_uniform(n, 0.0);
    double reflectance = 0.0;
    sample_hemisphere_mis(b, wo, k_samples, [&](glm::vec3 wi, double weight) {
      double f = double(gpu::luminance(gpu::bsdf_eval(b, wo, wi))) * weight;
      reflectance += f * double(wi.z);
      gpu::hsh_eval(order, wi, h);
      for (uint32_t i = 0; i < n; ++i) {
        f_lm[i] += f * double(h[i]);
        mu_uniform[i] += double(wi.z) * weight * double(h[i]);
      }
      for (size_t c = 0; c < centres.size(); ++c) {
        if (glm::dot(wi, centres[c]) < cap_cos) continue;
        exact[c] += f * double(wi.z);
        for (uint32_t i = 0; i < n; ++i) mu[c][i] += double(wi.z) * weight * double(h[i]);
      }
    });
    if (!(reflectance > 0.0)) return;
    out.used = true;
    // Uniform light (the furnace): L cos theta is no constant, so a low order misses whatever of
    // the lobe weights grazing light apart from cos theta (a plastic's Fresnel-weighted base:
    // -12 % at order 1, measured in an image).
    double approx_uniform = 0.0;
    for (uint32_t l = 0; l < order; ++l) {
      for (uint32_t i = l * l; i < (l + 1) * (l + 1); ++i) approx_uniform += mu_uniform[i] * f_lm[i];
      double e = (approx_uniform - reflectance) / reflectance;
      out.uniform2[l] += e * e;
    }
    for (size_t c = 0; c < centres.size(); ++c) {
      // Orders 1, 2, ...: band l's terms added to order l's sum give order l + 1's.
      double approx = 0.0;
      for (uint32_t l = 0; l < order; ++l) {
        for (uint32_t i = l * l; i < (l + 1) * (l + 1); ++i) approx += mu[c][i] * f_lm[i];
        double e = (approx - exact[c]) / reflectance;
        out.caps2[l] += e * e;
      }
      ++out.caps;
    }
  };
  std::atomic<int> next{0};
  const auto work = [&] {
    for (int v; (v = next.fetch_add(1)) < k_views;) view_errors(v);
  };
  std::vector<std::thread> pool;
  for (unsigned w = 1; w < std::min(unsigned(k_views), std::max(1u, std::thread::hardware_concurrency())); ++w)
    pool.emplace_back(work);
  work();
  for (std::thread& th : pool) th.join();
  std::vector<double> sum2(order, 0.0), uniform2(order, 0.0);
  int count = 0, views = 0;
  for (const ViewErrors& e : per_view) {
    if (!e.used) continue;
    ++views;
    count += e.caps;
    for (uint32_t l = 0; l < order; ++l) sum2[l] += e.caps2[l], uniform2[l] += e.uniform2[l];
  }
  std::vector<float> errors(order, 0.0f);
  for (uint32_t l = 0; l < order && count > 0; ++l)
    errors[l] = float(std::max(std::sqrt(sum2[l] / count), std::sqrt(uniform2[l] / views)));
  return errors;
}



uint32_t rc_order_for(const gpu::Bsdf& b, float tolerance) {
  std::vector<float> errors = rc_reflection_errors(b);
  for (uint32_t order = 1; order <= errors.size(); ++order) {
    if (errors[order - 1] <= tolerance) return order;
  }
  return 0;
}

}  // namespace icvk
