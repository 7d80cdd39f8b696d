// gltf_materials.h: glTF 2.0 metallic-roughness materials (with KHR_materials_emissive_strength,
// KHR_materials_specular and KHR_texture_transform) as Scene materials, and the textures they use
// as Scene textures, each decoded once. Unsupported features become warnings. Internal to src/scene.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "scene/gltf_accessors.h"
#include "scene/scene.h"

namespace icvk {

class GltfMaterials {
 public:
  // Materials and textures are appended to `scene`; warnings (whole messages) to `warnings`.
  GltfMaterials(const GltfSource& src, Scene& scene, std::vector<std::string>& warnings)
      : src_(src), scene_(scene), warnings_(warnings) {}

  // The scene material id of glTF material `index` (-1: glTF's default material), converted on
  // first use. `where` names the referrer for an index out of range.
  uint32_t id(int index, const std::string& where);

 private:
  Material convert(int index);
  TextureRef texture_ref(int texture, int tex_coord, const tinygltf::ExtensionMap& extensions,
                         const std::string& where, const std::string& material);
  int32_t scene_texture(int texture, const std::string& where);
  void warn(const std::string& text);

  const GltfSource& src_;
  Scene& scene_;
  std::vector<std::string>& warnings_;
  std::map<int, uint32_t> ids_;
  // (image, repeat s, repeat t, nearest) -> scene texture, so textures sharing both share one.
  std::map<std::tuple<int, bool, bool, bool>, int32_t> textures_;
  uint64_t texture_pixels_ = 0;
};

}  // namespace icvk
