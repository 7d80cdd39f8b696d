// scene_geometry.h: placing triangle meshes into a Scene: transform, winding, normals, and the
// dropping of degenerate triangles.
#pragma once
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace icvk {

// True for a triangle whose float normal has no reliable direction: twice its area is at most
// float epsilon times its longest edge squared (scale-invariant, so a millimetre-sized scene
// keeps its triangles), or it has a non-finite corner.
bool is_degenerate_triangle(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2);

// The two triangles (0, 1, 2), (0, 2, 3) of a quad given counter-clockwise seen from its front.
std::vector<glm::vec3> quad_triangles(const glm::vec3 corners[4]);
// The 12 triangles of the axis-aligned box [lo, hi], facing out (or in, for a room or a furnace).
std::vector<glm::vec3> box_triangles(const glm::vec3& lo, const glm::vec3& hi, bool inward);

// Per-corner attributes besides position and normal (glTF meshes): each null, or 3 per triangle.
struct CornerAttributes {
  const std::vector<glm::vec2>* uvs = nullptr;
  const std::vector<glm::vec4>* tangents = nullptr;  // xyz tangent, w bitangent sign (zero: none)
};

class GeometryBuilder {
 public:
  explicit GeometryBuilder(Scene& scene) : scene_(&scene) {}

  // Appends triangles (3 positions each, counter-clockwise seen from the front) with optional
  // corner normals (empty, or 3 per triangle with (0, 0, 0) where a corner has none) and one
  // scene material id each. `transform` is affine; a mirroring one (negative determinant) would
  // turn the winding around, so corners are reordered to keep each front face where it was.
  // `flip` then swaps front and back. Normals go through the inverse transpose. Degenerate
  // triangles are dropped and counted. A vertex that is not finite after the transform is an
  // InputError "where: ...".
  // UVs and tangents go with their corners; Scene::uvs and Scene::tangents stay empty until a
  // mesh has them, and are then 3 per triangle (zeros for meshes without). Tangents go through
  // the transform itself, their sign w follows the transformed normal and bitangent.
  void append(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
              const std::vector<uint32_t>& material_ids, const glm::mat4& transform, bool flip,
              const std::string& where, const CornerAttributes& attributes = {});

  // Drops Scene::normals if no triangle had a shading normal (geometric normals fill in for
  // corners without one, so the array is 3 per triangle whenever it is kept).
  void finish();

 private:
  Scene* scene_;
  bool any_shading_normal_ = false;
};

}  // namespace icvk
