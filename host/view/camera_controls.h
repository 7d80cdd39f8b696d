// camera_controls.h: the preview's camera. A look-at (position, target, up) becomes a scene Camera
// by the same arithmetic as a JSON scene's camera (src/scene/scene_loader.cpp), so a keyframe and a
// scene file with the same numbers render the same pixels. Orbit turns around the target, fly
// mode turns the view about the position and moves both.
#pragma once
#include <cstdint>
#include <filesystem>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace icvk::view {

struct LookAt {
  glm::vec3 position{0.0f, 0.0f, 1.0f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
};

// `base` with its position and frame from `l` (fov and resolution kept). Throws
// std::invalid_argument when position == target or up is parallel to the view direction.
Camera to_camera(const LookAt& l, const Camera& base);
// A look-at for `c`, its target `distance` ahead.
LookAt look_at_of(const Camera& c, float distance);

class CameraControls {
 public:
  // `scale`: the scene's size, which sets the speed of moving and zooming.
  CameraControls(const LookAt& home, float scale);

  void orbit(float dx_px, float dy_px);  // mouse drag: yaw and pitch about the target
  void look(float dx_px, float dy_px);   // fly: yaw and pitch about the position
  // Fly: moves by (right, up, forward) * speed * seconds, target along.
  void move(const glm::vec3& axes, float seconds);
  void zoom(float steps);  // scroll: dolly towards the target, never onto it
  void reset();
  void set(const LookAt& l);

  const LookAt& look_at() const { return current_; }
  // Changes every time the camera moves: the window restarts the render when it does.
  uint64_t version() const { return version_; }

 private:
  void rotate(const glm::vec3& pivot, float dx_px, float dy_px, bool about_target);

  LookAt home_, current_;
  float scale_;
  uint64_t version_ = 0;
};

// A keyframe of a scripted run: the camera, and optionally the window size to switch to first.
struct Keyframe {
  LookAt camera;
  uint32_t width = 0, height = 0;  // "size": [w, h], 16 to 8192 each; 0: keep the window's size
};
constexpr uint32_t k_min_keyframe_size = 16, k_max_keyframe_size = 8192;

// A camera path: a JSON array of keyframes {"position": [x,y,z], "target": [x,y,z], "up": [x,y,z]
// (optional), "size": [w, h] (optional)}. Throws std::runtime_error naming the file, the keyframe
// and the problem.
std::vector<Keyframe> read_camera_path(const std::filesystem::path& path);

}  // namespace icvk::view
