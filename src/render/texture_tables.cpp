#include "render/texture_tables.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

#include "shared/texture_layout.h"

namespace icvk {
namespace {

static_assert(gpu::k_slot_base_color == 0 && gpu::k_slot_metallic_roughness == 1 && gpu::k_slot_normal == 2 &&
                  gpu::k_slot_emissive == 3 && k_texture_slots == 4,
              "Material::texture's slot order is the shading data's");

uint32_t bits(float f) { return std::bit_cast<uint32_t>(f); }

// One 2x2 box-filtered halving (odd sizes keep their last row or column's weight).
Texture halved(const Texture& t) {
  Texture h = t;
  h.width = std::max(1u, t.width / 2);
  h.height = std::max(1u, t.height / 2);
  h.rgba.assign(size_t{4} * h.width * h.height, 0);
  for (uint32_t y = 0; y < h.height; ++y)
    for (uint32_t x = 0; x < h.width; ++x)
      for (uint32_t c = 0; c < 4; ++c) {
        uint32_t sum = 0, n = 0;
        for (uint32_t dy = 0; dy < 2; ++dy)
          for (uint32_t dx = 0; dx < 2; ++dx) {
            const uint32_t sx = std::min(t.width - 1, 2 * x + dx), sy = std::min(t.height - 1, 2 * y + dy);
            sum += t.rgba[(size_t{sy} * t.width + sx) * 4 + c];
            ++n;
          }
        h.rgba[(size_t{y} * h.width + x) * 4 + c] = static_cast<uint8_t>((sum + n / 2) / n);
      }
  return h;
}

uint64_t texture_bytes(const Texture& t) { return uint64_t{4} * t.width * t.height; }

}  // namespace

std::vector<Texture> fit_texture_budget(std::vector<Texture> textures, uint64_t budget, uint32_t* downscaled) {
  std::vector<bool> halved_once(textures.size(), false);
  for (;;) {
    uint64_t total = 0;
    size_t largest = 0;
    for (size_t i = 0; i < textures.size(); ++i) {
      total += texture_bytes(textures[i]);
      if (texture_bytes(textures[i]) > texture_bytes(textures[largest])) largest = i;
    }
    if (total <= budget || textures.empty() || texture_bytes(textures[largest]) <= 4) break;
    textures[largest] = halved(textures[largest]);
    halved_once[largest] = true;
  }
  if (downscaled) *downscaled = static_cast<uint32_t>(std::count(halved_once.begin(), halved_once.end(), true));
  return textures;
}

uint32_t append_texture_tables(const Scene& scene, const std::vector<uint32_t>& leaf_original, std::vector<glm::uvec4>& texels,
                               std::vector<gpu::GpuMaterial>& materials, TextureTableStats& stats) {
  // Per BVH triangle: (u0, v0, u1, v1), (u2, v2, 0, 0), the three tangents.
  const uint32_t surface_base = static_cast<uint32_t>(texels.size());
  const bool tangents = !scene.tangents.empty();
  for (uint32_t original : leaf_original) {
    const size_t c = 3 * size_t{original};
    const glm::vec2 a = scene.uvs[c], b = scene.uvs[c + 1], d = scene.uvs[c + 2];
    texels.push_back({bits(a.x), bits(a.y), bits(b.x), bits(b.y)});
    texels.push_back({bits(d.x), bits(d.y), 0u, 0u});
    for (uint32_t v = 0; v < 3; ++v) {
      const glm::vec4 t = tangents ? scene.tangents[c + v] : glm::vec4(1.0f, 0.0f, 0.0f, 1.0f);
      texels.push_back({bits(t.x), bits(t.y), bits(t.z), bits(t.w)});
    }
  }

  // The textures materials use, fitted to the budget, each as a header and its pixels.
  std::vector<int32_t> used_index(scene.textures.size(), -1);
  std::vector<Texture> used;
  for (uint32_t id = 0; id < scene.materials.size(); ++id)
    for (uint32_t slot = 0; slot < k_texture_slots; ++slot) {
      const TextureRef& r = scene.materials[id].texture(slot);
      if (!scene.has_texture(r) || used_index[size_t(r.texture)] >= 0) continue;
      used_index[size_t(r.texture)] = static_cast<int32_t>(used.size());
      used.push_back(scene.textures[size_t(r.texture)]);
    }
  stats.budget = uint64_t{scene.settings.texture_budget_mb} << 20;
  const std::vector<Texture> fitted = fit_texture_budget(used, stats.budget, &stats.downscaled);
  std::vector<uint32_t> header(fitted.size());
  stats.textures = static_cast<uint32_t>(fitted.size());
  for (size_t i = 0; i < fitted.size(); ++i) {
    const Texture& t = fitted[i];
    header[i] = static_cast<uint32_t>(texels.size());
    const uint32_t flags = (t.repeat_s ? 0u : gpu::k_texture_clamp_s) | (t.repeat_t ? 0u : gpu::k_texture_clamp_t) |
                           (t.nearest ? gpu::k_texture_nearest : 0u);
    texels.push_back({header[i] + 1u, t.width, t.height, flags});
    const size_t pixels = size_t{t.width} * t.height;
    for (size_t p = 0; p < pixels; p += 4) {
      glm::uvec4 packed(0u);
      for (size_t k = 0; k < 4 && p + k < pixels; ++k) {
        const uint8_t* c = &t.rgba[(p + k) * 4];
        packed[int(k)] = uint32_t{c[0]} | uint32_t{c[1]} << 8 | uint32_t{c[2]} << 16 | uint32_t{c[3]} << 24;
      }
      texels.push_back(packed);
    }
    stats.bytes += texture_bytes(t);
    std::string line = t.name + " " + std::to_string(t.width) + "x" + std::to_string(t.height);
    if (t.width != used[i].width || t.height != used[i].height)
      line += " (from " + std::to_string(used[i].width) + "x" + std::to_string(used[i].height) + ")";
    stats.sizes.push_back(line);
  }
  if (texels.size() > (uint64_t{1} << 31)) throw std::runtime_error("the scene's textures need more than 2^31 texels");

  // Each textured material's block: 2 texels per slot, the UV transform composed.
  for (uint32_t id = 0; id < scene.materials.size(); ++id) {
    const Material& m = scene.materials[id];
    bool any = false;
    for (uint32_t slot = 0; slot < k_texture_slots; ++slot) any = any || scene.has_texture(m.texture(slot));
    if (!any) continue;
    materials[id].texture_block = static_cast<uint32_t>(texels.size());
    for (uint32_t slot = 0; slot < k_texture_slots; ++slot) {
      const TextureRef& r = m.texture(slot);
      const bool on = scene.has_texture(r);
      // uv' = T(offset) R(rotation) S(scale) uv, KHR_texture_transform's order and sign.
      const float c = std::cos(r.rotation), s = std::sin(r.rotation);
      const glm::mat2 rs(glm::vec2(c * r.scale.x, -s * r.scale.x), glm::vec2(s * r.scale.y, c * r.scale.y));
      texels.push_back({on ? header[size_t(used_index[size_t(r.texture)])] : gpu::k_no_texture, bits(r.strength),
                        bits(rs[0][0]), bits(rs[1][0])});
      texels.push_back({bits(rs[0][1]), bits(rs[1][1]), bits(r.offset.x), bits(r.offset.y)});
    }
  }
  return surface_base;
}

}  // namespace icvk
