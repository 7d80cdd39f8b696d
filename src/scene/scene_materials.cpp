#include "scene/scene_materials.h"

#include <cstdio>
#include <limits>

#include "scene/scene_loader.h"

namespace icvk {
namespace {

std::string format_rgb(const glm::vec3& c) {
  std::string s = "(";
  for (int i = 0; i < 3; ++i) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", double(c[i]));
    s += (i ? ", " : "") + std::string(buffer);
  }
  return s + ")";
}

// Finite bounds, so NaN and infinities are out of range.
bool in_range(const glm::vec3& c, float lo, float hi) {
  for (int i = 0; i < 3; ++i) {
    if (!(c[i] >= lo && c[i] <= hi)) return false;  // false for NaN too
  }
  return true;
}

}  // namespace

void MaterialTable::add_mtl(const std::vector<ObjMaterial>& materials, const std::string& prefix) {
  for (const ObjMaterial& m : materials) {
    const auto [it, inserted] = mtl_.try_emplace(m.name, MtlEntry{m, prefix});
    if (inserted) continue;
    const ObjMaterial& first = it->second.material;
    const auto over = overrides_.find(m.name);
    const bool albedo_fixed = over != overrides_.end() && over->second.albedo;
    const bool emission_fixed = over != overrides_.end() && over->second.emission;
    if ((first.albedo != m.albedo && !albedo_fixed) || (first.emission != m.emission && !emission_fixed)) {
      throw InputError(prefix + m.mtl_file + ": material '" + m.name + "' differs from the one in " +
                       it->second.prefix + first.mtl_file +
                       "; rename one, or set its albedo and emission in the scene's \"materials\"");
    }
  }
}

bool MaterialTable::defines(const std::string& name) const {
  return name == "default" || overrides_.count(name) > 0 || mtl_.count(name) > 0;
}

uint32_t MaterialTable::id(const std::string& name) {
  if (const auto it = ids_.find(name); it != ids_.end()) return it->second;
  Material material;
  material.name = name;
  if (const auto it = mtl_.find(name); it != mtl_.end()) {
    const ObjMaterial& m = it->second.material;
    const std::string where = it->second.prefix + m.mtl_file + ": material '" + name + "': ";
    const auto over = overrides_.find(name);
    const bool albedo_fixed = over != overrides_.end() && over->second.albedo;
    const bool emission_fixed = over != overrides_.end() && over->second.emission;
    if (!albedo_fixed && !in_range(m.albedo, 0.0f, 1.0f)) {
      throw InputError(where + "Kd must be in [0, 1], got " + format_rgb(m.albedo));
    }
    if (!emission_fixed && !in_range(m.emission, 0.0f, std::numeric_limits<float>::max())) {
      throw InputError(where + "Ke must be >= 0 and finite, got " + format_rgb(m.emission));
    }
    material.albedo = m.albedo;
    material.emission = m.emission;
  }
  if (const auto it = overrides_.find(name); it != overrides_.end()) {
    if (const auto& lobe = it->second.lobe) {
      material.type = lobe->type;
      material.specular = lobe->specular;
      material.roughness = lobe->roughness;
      material.metallic = lobe->metallic;
      material.specular_weight = lobe->specular_weight;
      material.exponent = lobe->exponent;
    }
    if (it->second.albedo) material.albedo = *it->second.albedo;
    if (it->second.emission) material.emission = *it->second.emission;
  }
  const uint32_t id = static_cast<uint32_t>(scene_->materials.size());
  scene_->materials.push_back(std::move(material));
  ids_.emplace(name, id);
  return id;
}

}  // namespace icvk
