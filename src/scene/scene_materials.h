// scene_materials.h: the scene's material table, merged from MTL files and the scene JSON's
// "materials" (which override MTL materials of the same name field by field, or define new ones).
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/obj_reader.h"
#include "scene/scene.h"

namespace icvk {

// What the scene JSON says about one material; a field left out keeps the MTL's value (or the
// default: albedo 0.8, no emission). Values are already checked.
struct MaterialOverride {
  std::optional<glm::vec3> albedo;
  std::optional<glm::vec3> emission;
  // With "type": the lobe and its parameters (type, specular, roughness, metallic,
  // specular_weight, exponent), replacing the MTL's diffuse lobe.
  std::optional<Material> lobe;
};

class MaterialTable {
 public:
  MaterialTable(Scene& scene, std::map<std::string, MaterialOverride> overrides)
      : scene_(&scene), overrides_(std::move(overrides)) {}

  // Adds the materials one OBJ's MTL files define; `prefix` goes in front of messages. A name an
  // earlier OBJ defined with other values is an error unless the scene overrides the fields in
  // which they differ: one name must mean one material.
  void add_mtl(const std::vector<ObjMaterial>& materials, const std::string& prefix);

  // "default" (white, albedo 0.8, for faces without a material) always is.
  bool defines(const std::string& name) const;

  // The id of a defined material in Scene::materials, adding it on first use (so the table holds
  // only what triangles use). An MTL value out of range is an InputError naming the MTL file.
  uint32_t id(const std::string& name);

 private:
  struct MtlEntry {
    ObjMaterial material;
    std::string prefix;
  };

  Scene* scene_;
  std::map<std::string, MaterialOverride> overrides_;
  std::map<std::string, MtlEntry> mtl_;
  std::map<std::string, uint32_t> ids_;
};

}  // namespace icvk
