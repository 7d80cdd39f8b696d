#include "view/camera_controls.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace icvk::view {
namespace {

constexpr float k_radians_per_px = 0.005f;
constexpr float k_max_pitch = 1.55f;  // radians, just short of straight up or down
constexpr float k_zoom_step = 0.9f;   // distance factor per scroll step

// Rotates v about the unit axis by `angle` radians (Rodrigues).
glm::vec3 rotate_about(const glm::vec3& v, const glm::vec3& axis, float angle) {
  const float c = std::cos(angle), s = std::sin(angle);
  return v * c + glm::cross(axis, v) * s + axis * glm::dot(axis, v) * (1.0f - c);
}

glm::vec3 read_vec3(const nlohmann::json& k, const char* key, const std::string& where) {
  const auto it = k.find(key);
  if (it == k.end()) throw std::runtime_error(where + ": missing '" + key + "'");
  if (!it->is_array() || it->size() != 3) throw std::runtime_error(where + ": '" + key + "' must be 3 numbers");
  glm::vec3 v;
  for (int i = 0; i < 3; ++i) {
    const nlohmann::json& x = (*it)[static_cast<size_t>(i)];
    if (!x.is_number() || !std::isfinite(x.get<double>()))
      throw std::runtime_error(where + ": '" + key + "' must be 3 finite numbers");
    v[i] = x.get<float>();
  }
  return v;
}

// "size": [w, h], whole numbers in [k_min_keyframe_size, k_max_keyframe_size].
void read_size(const nlohmann::json& k, const std::string& where, Keyframe& key) {
  const auto it = k.find("size");
  if (it == k.end()) return;
  const std::string expected = "'size' must be [width, height], whole numbers from " +
                               std::to_string(k_min_keyframe_size) + " to " + std::to_string(k_max_keyframe_size);
  if (!it->is_array() || it->size() != 2) throw std::runtime_error(where + ": " + expected);
  uint32_t v[2] = {0, 0};
  for (size_t i = 0; i < 2; ++i) {
    const nlohmann::json& x = (*it)[i];
    // 128.0 is accepted (JSON writers may add the fraction), 128.5 is not.
    const double d = x.is_number() ? x.get<double>() : -1.0;
    if (!x.is_number() || d != std::floor(d) || d < k_min_keyframe_size || d > k_max_keyframe_size)
      throw std::runtime_error(where + ": " + expected + " (got " + it->dump() + ")");
    v[i] = static_cast<uint32_t>(d);
  }
  key.width = v[0], key.height = v[1];
}

}  // namespace

Camera to_camera(const LookAt& l, const Camera& base) {
  Camera c = base;
  c.position = l.position;
  const glm::vec3 d = l.target - l.position;
  if (!(glm::length(d) > 0.0f)) throw std::invalid_argument("the camera's target must differ from its position");
  c.forward = glm::normalize(d);
  if (!(glm::length(l.up) > 0.0f)) throw std::invalid_argument("the camera's up must not be zero");
  const glm::vec3 side = glm::cross(c.forward, glm::normalize(l.up));
  // The scene loader's limit: below it the frame would be mostly rounding.
  if (!(glm::length(side) > 1e-4f)) throw std::invalid_argument("the camera's up is parallel to its view direction");
  c.up = glm::normalize(glm::cross(glm::normalize(side), c.forward));
  return c;
}

LookAt look_at_of(const Camera& c, float distance) {
  return {c.position, c.position + c.forward * distance, c.up};
}

CameraControls::CameraControls(const LookAt& home, float scale) : home_(home), current_(home), scale_(scale) {}

void CameraControls::rotate(const glm::vec3& pivot, float dx_px, float dy_px, bool about_target) {
  const glm::vec3 world_up = glm::normalize(home_.up);
  // The view direction, turned by yaw about the world up and by pitch about the side axis;
  // the pitch stays short of the poles so that up never becomes parallel to it.
  const glm::vec3 from_pivot = about_target ? current_.position - pivot : current_.target - pivot;
  const float len = glm::length(from_pivot);
  glm::vec3 dir = glm::normalize(about_target ? -from_pivot : from_pivot);
  dir = rotate_about(dir, world_up, -dx_px * k_radians_per_px);
  const float pitch = std::asin(std::clamp(glm::dot(dir, world_up), -1.0f, 1.0f));
  const float wanted = std::clamp(pitch - dy_px * k_radians_per_px, -k_max_pitch, k_max_pitch);
  const glm::vec3 side = glm::cross(dir, world_up);
  if (glm::length(side) > 1e-6f) dir = glm::normalize(rotate_about(dir, glm::normalize(side), wanted - pitch));
  if (about_target) current_.position = pivot - dir * len;
  else current_.target = pivot + dir * len;
  current_.up = world_up;
  ++version_;
}

void CameraControls::orbit(float dx_px, float dy_px) { rotate(current_.target, dx_px, dy_px, true); }

void CameraControls::look(float dx_px, float dy_px) { rotate(current_.position, dx_px, dy_px, false); }

void CameraControls::move(const glm::vec3& axes, float seconds) {
  if (axes == glm::vec3(0.0f) || !(seconds > 0.0f)) return;
  const glm::vec3 forward = glm::normalize(current_.target - current_.position);
  const glm::vec3 side = glm::normalize(glm::cross(forward, glm::normalize(home_.up)));
  const glm::vec3 up = glm::cross(side, forward);
  const glm::vec3 step = (side * axes.x + up * axes.y + forward * axes.z) * (0.5f * scale_ * seconds);
  current_.position += step;
  current_.target += step;
  ++version_;
}

void CameraControls::zoom(float steps) {
  const glm::vec3 offset = current_.position - current_.target;
  const float len = glm::length(offset);
  const float wanted = std::max(len * std::pow(k_zoom_step, steps), 1e-3f * scale_);
  current_.position = current_.target + offset * (wanted / len);
  ++version_;
}

void CameraControls::reset() { set(home_); }

void CameraControls::set(const LookAt& l) {
  current_ = l;
  ++version_;
}

std::vector<Keyframe> read_camera_path(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open the camera path");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": not valid JSON (" + e.what() + ")");
  }
  if (!doc.is_array() || doc.empty())
    throw std::runtime_error(path.string() + ": expected a non-empty JSON array of keyframes");
  std::vector<Keyframe> keys;
  for (size_t i = 0; i < doc.size(); ++i) {
    const std::string where = path.string() + ": keyframe " + std::to_string(i);
    const nlohmann::json& k = doc[i];
    if (!k.is_object()) throw std::runtime_error(where + ": expected an object with 'position' and 'target'");
    for (const auto& item : k.items())
      if (item.key() != "position" && item.key() != "target" && item.key() != "up" && item.key() != "size")
        throw std::runtime_error(where + ": unknown key '" + item.key() + "' (expected position, target, up, size)");
    Keyframe key;
    LookAt& l = key.camera;
    l.position = read_vec3(k, "position", where);
    l.target = read_vec3(k, "target", where);
    if (k.contains("up")) l.up = read_vec3(k, "up", where);
    try {
      (void)to_camera(l, Camera{});
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(where + ": " + e.what());
    }
    read_size(k, where, key);
    keys.push_back(key);
  }
  return keys;
}

}  // namespace icvk::view
