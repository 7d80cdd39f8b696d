#include "scene/tangent_frames.h"

#include <cmath>

namespace icvk {

glm::vec3 any_orthogonal(const glm::vec3& v) {
  // Cross with the axis least aligned with v: never near parallel.
  const glm::vec3 a = std::fabs(v.x) < 0.5f ? glm::vec3(1, 0, 0) : std::fabs(v.y) < 0.5f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
  return glm::normalize(glm::cross(v, a));
}

void triangle_tangents(const glm::vec3 p[3], const glm::vec2 uv[3], const glm::vec3 n[3], glm::vec4 out[3]) {
  const glm::vec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
  const glm::vec2 d1 = uv[1] - uv[0], d2 = uv[2] - uv[0];
  glm::vec3 geometric = glm::cross(e1, e2);
  const float glen = glm::length(geometric);
  geometric = glen > 0.0f && std::isfinite(glen) ? geometric / glen : glm::vec3(0, 0, 1);
  const float det = d1.x * d2.y - d2.x * d1.y;
  glm::vec3 t, b;
  // Below this the UV triangle has no area compared with its edges: its gradient is noise.
  const float scale = glm::length(d1) * glm::length(d2);
  if (std::fabs(det) > 1e-8f * scale && std::isfinite(det) && scale > 0.0f) {
    t = (e1 * d2.y - e2 * d1.y) / det;
    b = (e2 * d1.x - e1 * d2.x) / det;
  } else {
    t = any_orthogonal(geometric);
    b = glm::cross(geometric, t);
  }
  for (int k = 0; k < 3; ++k) {
    const glm::vec3 nk = n[k] != glm::vec3(0.0f) ? n[k] : geometric;
    glm::vec3 tk = t - nk * glm::dot(nk, t);
    const float len = glm::length(tk);
    tk = len > 1e-20f && std::isfinite(len) ? tk / len : any_orthogonal(nk);
    const float w = glm::dot(glm::cross(nk, tk), b) < 0.0f ? -1.0f : 1.0f;
    out[k] = glm::vec4(tk, w);
  }
}

}  // namespace icvk
