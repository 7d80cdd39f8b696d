// gltf_reader.h: glTF 2.0 scenes (.gltf with its buffers and images, or .glb), docs/scene-format.md
// "glTF 2.0". Triangle meshes reached from the default scene's nodes (transforms applied),
// metallic-roughness materials with their textures, and perspective cameras; what icvk does not
// render is reported as a warning, an extension the file requires but icvk lacks is refused.
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>

#include <glm/glm.hpp>

#include "scene/scene.h"
#include "scene/scene_geometry.h"

namespace icvk {

// The most triangles one glTF file may expand to (node instancing included), checked before the
// triangles are built: a small file must not be able to ask for gigabytes.
constexpr size_t k_max_gltf_triangles = size_t{1} << 24;

// Appends the glTF file `file` (`display` names it in messages) to `scene` under `transform`:
// triangles through `builder`, and its materials, textures, cameras (Scene::cameras, in node
// order) and warnings (Scene::warnings, whole lines naming the file). Throws InputError
// "display: where: problem" for any problem with the file, its buffers or its images.
void append_gltf(Scene& scene, GeometryBuilder& builder, const std::filesystem::path& file, const std::string& display,
                 const glm::mat4& transform);

}  // namespace icvk
