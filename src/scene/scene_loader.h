// scene_loader.h: reads a JSON scene (docs/scene-format.md), a bare Wavefront OBJ, or a glTF 2.0
// file (.gltf or .glb).
#pragma once
#include <filesystem>
#include <stdexcept>
#include <string>

#include "scene/scene.h"

namespace icvk {

// A user error in an input file. what() names the file, where in it, and the problem:
//   "scene.json: materials.white.albdo: unknown key (expected one of: type, albedo, emission)"
//   "box.obj: line 17: face refers to vertex 9 of 8"
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads `path`: a .json scene, or a .obj model (its MTL materials, a camera framed automatically
// on its bounds, default settings). Throws InputError for any problem with the input: missing or
// unreadable file, malformed JSON or OBJ, unknown keys, wrong types, out-of-range values, missing
// MTL, no triangles, non-finite vertices. A scene with no light loads (it renders black). Zero-area
// triangles are dropped and counted in Scene::dropped_degenerate. A glTF file's cameras are
// Scene::cameras (the first is the camera; with none it is framed like a bare OBJ's), and what it
// has that icvk does not render is listed in Scene::warnings.
Scene load_scene(const std::filesystem::path& path);

// Makes Scene::cameras[index] the camera (`icvk render --camera N`). An InputError if the scene
// defines no cameras or fewer than index + 1.
void select_camera(Scene& scene, uint32_t index);

// A camera looking at the box [lo, hi] from its front (+z side), the whole box in view.
Camera frame_camera(glm::vec3 lo, glm::vec3 hi, uint32_t width, uint32_t height);
// frame_camera over the scene's bounds: the camera of a bare OBJ or of a JSON scene without one,
// framed again when a render asks for another image shape.
Camera framed_camera(const Scene& scene, uint32_t width, uint32_t height);

}  // namespace icvk
