#include "ic/radiance_tables.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <numbers>

#include "rc/bsdf_projection.h"
#include "rc/hsh_rotation.h"
#include "shared/bsdf.h"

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

std::string bsdf_key(const gpu::GpuMaterial& m, uint32_t features, uint32_t order) {
  std::string key(reinterpret_cast<const char*>(&m), sizeof m);
  key.append(reinterpret_cast<const char*>(&features), sizeof features);
  key.append(reinterpret_cast<const char*>(&order), sizeof order);
  return key;
}

BsdfTable bsdf_table(const gpu::GpuMaterial& m, uint32_t features, uint32_t order) {
  const std::string key = bsdf_key(m, features, order);
  {
    std::lock_guard<std::mutex> lock(g_memo_mutex);
    auto it = g_bsdf_memo.find(key);
    if (it != g_bsdf_memo.end()) return it->second;
  }
  BsdfTableShape shape;
  shape.order = order;
  shape.roughness_lo = shape.roughness_hi = m.roughness;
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

// rc_order_for, kept for the process as the tables are (0.75 s for the glossy box's four lobes).
uint32_t lobe_order(const gpu::GpuMaterial& m, uint32_t features, const gpu::Bsdf& b) {
  const std::string key = bsdf_key(m, features, 0u);
  {
    std::lock_guard<std::mutex> lock(g_memo_mutex);
    auto it = g_order_memo.find(key);
    if (it != g_order_memo.end()) return it->second;
  }
  const uint32_t order = rc_order_for(b);
  std::lock_guard<std::mutex> lock(g_memo_mutex);
  return g_order_memo.emplace(key, order).first->second;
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
  if (!tables.features.has_glossy()) return plan;
  for (size_t i = 0; i < tables.materials.size(); ++i) {
    const gpu::GpuMaterial& m = tables.materials[i];
    const gpu::Bsdf b = gpu::material_bsdf(tables.feature_mask, m);
    if (b.type == gpu::k_material_diffuse) {
      plan.why_not[i] = "Lambertian (irradiance records)";
      continue;
    }
    plan.glossy[i] = true;
    if (!settings.radiance_cache) {
      plan.why_not[i] = "--no-radiance-cache";
    } else if (m.texture_block != 0u) {
      // A table holds one albedo and one roughness range; textured lobes keep the path-traced rest.
      plan.why_not[i] = "textured";
    } else {
      plan.material_order[i] = settings.rc_order > 0 ? settings.rc_order : lobe_order(m, tables.feature_mask, b);
      if (plan.material_order[i] == 0) plan.why_not[i] = "too glossy for order " + std::to_string(gpu::k_hsh_max_order);
    }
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
    BsdfTable t = bsdf_table(tables.materials[i], tables.feature_mask, plan.material_order[i]);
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
