#include "ic/radiance_tables.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <numbers>

#include "rc/bsdf_projection.h"
#include "rc/hsh_rotation.h"
#include "render/texture_ranges.h"
#include "shared/bsdf.h"
#include "shared/texture_layout.h"

namespace icvk {
namespace {

// The tilt matrices span the tilts a record may serve: 45 degrees, beyond the normal term's
// reach at a <= 0.5 (sqrt(1 - cos beta) < a), in 16 steps (rc_rotate_test: within 0.07 % of
// brute-force re-projection up to 40 degrees).
constexpr uint32_t k_tilt_samples = 16;
constexpr float k_max_tilt = 0.25f * std::numbers::pi_v<float>;

// The tables depend only on the material (and the lobes compiled in) and the order, and making
// them is host work of about a second (the glossy box at order 8 on 2 cores): they are kept for the
// process, so the study's sweep and the preview's rebuilds make each once.
std::mutex g_memo_mutex;
std::map<std::string, BsdfTable> g_bsdf_memo;
std::map<uint32_t, TiltTable> g_tilt_memo;
std::map<std::string, uint32_t> g_order_memo;

template <typename T>
void append_bytes(std::string& key, const T& value) {
  key.append(reinterpret_cast<const char*>(&value), sizeof value);
}

// A table depends on the material, the lobes compiled in and its shape alone.
BsdfTable bsdf_table(const gpu::GpuMaterial& m, uint32_t features, const BsdfTableShape& shape) {
  std::string key;
  append_bytes(key, m);
  append_bytes(key, features);
  for (uint32_t v : {shape.order, shape.cos_samples, shape.slices, shape.samples, uint32_t(shape.corners)}) append_bytes(key, v);
  for (float v : {shape.roughness_lo, shape.roughness_hi, shape.min_roughness}) append_bytes(key, v);
  {
    std::lock_guard<std::mutex> lock(g_memo_mutex);
    auto it = g_bsdf_memo.find(key);
    if (it != g_bsdf_memo.end()) return it->second;
  }
  BsdfTable t = tabulate_bsdf(m, features, shape);
  std::lock_guard<std::mutex> lock(g_memo_mutex);
  return g_bsdf_memo.emplace(key, std::move(t)).first->second;
}

TiltTable tilt_table(uint32_t order) {
  {
    std::lock_guard<std::mutex> lock(g_memo_mutex);
    auto it = g_tilt_memo.find(order);
    if (it != g_tilt_memo.end()) return it->second;
  }
  TiltTable t = tabulate_tilts(order, k_tilt_samples, k_max_tilt);
  std::lock_guard<std::mutex> lock(g_memo_mutex);
  return g_tilt_memo.emplace(order, std::move(t)).first->second;
}

// rc_order_for, kept for the process as the tables are (0.34 s for the glossy box's four lobes).
uint32_t lobe_order(const gpu::Bsdf& b) {
  std::string key;
  append_bytes(key, b);
  {
    std::lock_guard<std::mutex> lock(g_memo_mutex);
    auto it = g_order_memo.find(key);
    if (it != g_order_memo.end()) return it->second;
  }
  const uint32_t order = rc_order_for(b);
  std::lock_guard<std::mutex> lock(g_memo_mutex);
  return g_order_memo.emplace(key, order).first->second;
}

// What a material's lobe takes over its surface: the factors times its textures' ranges
// (shared/textures.h textured_material: roughness and metallic times G and B of the
// metallic-roughness texture, albedo times the linear base colour).
struct LobeSpan {
  float roughness_lo = 0.0f, roughness_hi = 0.0f;
  glm::vec3 albedo_lo{0.0f};  // the darkest albedo: the lobe at its least diffuse
  float metallic_hi = 0.0f;
  bool textured = false;      // roughness, albedo or metallic vary
};
LobeSpan lobe_span(const SceneTables& tables, const gpu::GpuMaterial& m) {
  LobeSpan s{m.roughness, m.roughness, m.albedo, m.metallic, false};
  if ((tables.feature_mask & gpu::k_feature_textures) == 0u || m.texture_block == 0u) return s;
  if (auto mr = material_texture_range(tables, m.texture_block, gpu::k_slot_metallic_roughness)) {
    s.roughness_lo = m.roughness * mr->lo.y;
    s.roughness_hi = m.roughness * mr->hi.y;
    s.metallic_hi = m.metallic * mr->hi.z;
    s.textured = true;
  }
  if (auto base = material_texture_range(tables, m.texture_block, gpu::k_slot_base_color)) {
    s.albedo_lo = m.albedo * base_color_to_linear(glm::vec3(base->lo));
    s.textured = true;
  }
  return s;
}

// Slices of a textured roughness: at most this far apart (perceptual roughness), which keeps a
// read between slices within 2 % of a table made at that roughness (bsdf_projection_test).
constexpr float k_slice_step = 0.1f;
uint32_t slices_over(float lo, float hi) {
  return hi > lo ? uint32_t(std::ceil((hi - lo) / k_slice_step - 1e-4f)) + 1u : 1u;
}

// The lobe an order is chosen for: the surface's glossiest, at roughness r with its darkest albedo
// and its largest metallic.
gpu::Bsdf order_lobe(const gpu::GpuMaterial& m, uint32_t features, const LobeSpan& span, float r) {
  gpu::GpuMaterial g = m;
  g.albedo = span.albedo_lo;
  g.metallic = span.metallic_hi;
  return bsdf_with_roughness(g, features, r);
}

vk::Buffer device_buffer(vk::Context& ctx, size_t bytes, const char* name) {
  return vk::Buffer(ctx, std::max<size_t>(bytes, 16), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                    vk::MemoryUse::DeviceLocal, name);
}

static_assert(sizeof(gpu::RcTiltTable) == 4 * sizeof(float), "rc_splat.comp reads the tilt header as 4 words");

}  // namespace

RadiancePlan plan_radiance_records(const SceneTables& tables, const IcSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  RadiancePlan plan;
  plan.material_order.assign(tables.materials.size(), 0u);
  plan.why_not.assign(tables.materials.size(), "");
  plan.glossy.assign(tables.materials.size(), false);
  plan.shapes.assign(tables.materials.size(), BsdfTableShape{});
  plan.roughness_lo.assign(tables.materials.size(), 0.0f);
  plan.roughness_hi.assign(tables.materials.size(), 0.0f);
  plan.textured.assign(tables.materials.size(), false);
  if (!tables.features.has_glossy()) return plan;
  for (size_t i = 0; i < tables.materials.size(); ++i) {
    const gpu::GpuMaterial& m = tables.materials[i];
    const gpu::Bsdf b = gpu::material_bsdf(tables.feature_mask, m);
    if (b.type == gpu::k_material_diffuse) {
      plan.why_not[i] = "Lambertian (irradiance records)";
      continue;
    }
    plan.glossy[i] = true;
    const LobeSpan span = lobe_span(tables, m);
    plan.roughness_lo[i] = span.roughness_lo;
    plan.roughness_hi[i] = span.roughness_hi;
    plan.textured[i] = span.textured;
    BsdfTableShape& shape = plan.shapes[i];
    // Phong's lobe has no roughness: one slice, every pixel served.
    const bool rough = b.type != gpu::k_material_phong;
    shape.roughness_lo = shape.roughness_hi = m.roughness;
    shape.corners = span.textured && b.type != gpu::k_material_conductor;  // a conductor's F0 is not textured
    if (!settings.radiance_cache) {
      plan.why_not[i] = "--no-radiance-cache";
    } else if (settings.rc_order > 0) {
      plan.material_order[i] = settings.rc_order;
      if (rough) shape.roughness_lo = span.roughness_lo, shape.roughness_hi = span.roughness_hi;
    } else if (!rough) {
      plan.material_order[i] = lobe_order(order_lobe(m, tables.feature_mask, span, m.roughness));
    } else {
      // The order of the glossiest roughness it serves: the slices from the texture's lowest
      // roughness up, the first an order up to 10 serves (the error falls with roughness).
      const uint32_t n = slices_over(span.roughness_lo, span.roughness_hi);
      for (uint32_t k = 0; k < n && plan.material_order[i] == 0; ++k) {
        const float r = n > 1 ? span.roughness_lo + (span.roughness_hi - span.roughness_lo) * float(k) / float(n - 1) : span.roughness_lo;
        plan.material_order[i] = lobe_order(order_lobe(m, tables.feature_mask, span, r));
        if (plan.material_order[i] > 0) shape.roughness_lo = shape.min_roughness = r;
      }
      shape.roughness_hi = span.roughness_hi;
      if (plan.material_order[i] == 0)
        plan.why_not[i] = "too glossy for order " + std::to_string(gpu::k_hsh_max_order);
      else if (shape.min_roughness > span.roughness_lo)
        plan.any_unserved_glossy = true;  // its texels glossier than min_roughness keep the rest
    }
    shape.order = plan.material_order[i];
    shape.slices = slices_over(shape.roughness_lo, shape.roughness_hi);
    if (plan.material_order[i] == 0) plan.any_unserved_glossy = true;
    plan.order = std::max(plan.order, plan.material_order[i]);
  }
  plan.plan_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

RadianceTables::RadianceTables(vk::Context& ctx, const SceneTables& tables, const RadiancePlan& plan) : order(plan.order) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<gpu::RcBsdfTable> headers(std::max<size_t>(tables.materials.size(), 1), gpu::RcBsdfTable{});
  std::vector<glm::vec4> all_texels;
  const TiltTable tilt = tilt_table(std::max(order, 1u));  // (each table spreads over the host's threads)
  for (size_t i = 0; i < tables.materials.size(); ++i) {
    if (plan.material_order[i] == 0) continue;
    BsdfTable t = bsdf_table(tables.materials[i], tables.feature_mask, plan.shapes[i]);
    t.header.base = static_cast<uint32_t>(all_texels.size());
    headers[i] = t.header;
    all_texels.insert(all_texels.end(), t.texels.begin(), t.texels.end());
  }
  // The tilt buffer: its header (4 words), then the matrices' floats (RcTilts in rc_splat.comp).
  std::vector<float> tilt_words(4 + tilt.entries.size());
  std::memcpy(tilt_words.data(), &tilt.header, sizeof tilt.header);
  std::copy(tilt.entries.begin(), tilt.entries.end(), tilt_words.begin() + 4);
  tabulate_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  table_bytes = all_texels.size() * sizeof(glm::vec4);
  tilt_bytes = tilt.bytes();
  materials = device_buffer(ctx, headers.size() * sizeof(gpu::RcBsdfTable), "rc materials");
  materials.upload(ctx, std::span<const gpu::RcBsdfTable>(headers));
  texels = device_buffer(ctx, table_bytes, "rc texels");
  if (!all_texels.empty()) texels.upload(ctx, std::span<const glm::vec4>(all_texels));
  tilts = device_buffer(ctx, tilt_words.size() * sizeof(float), "rc tilts");
  tilts.upload(ctx, std::span<const float>(tilt_words));
}

}  // namespace icvk
