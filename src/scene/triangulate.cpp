#include "scene/triangulate.h"

#include <cmath>

namespace icvk {
namespace {

// Newell's normal: robust for non-planar and concave polygons, its length twice the area.
glm::vec3 newell_normal(const std::vector<glm::vec3>& p) {
  glm::vec3 n(0.0f);
  for (size_t i = 0; i < p.size(); ++i) n += glm::cross(p[i], p[(i + 1) % p.size()]);
  return n;
}

bool faces_along(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& n) {
  return glm::dot(glm::cross(b - a, c - a), n) > 0.0f;
}

std::vector<uint32_t> split_quad(const std::vector<glm::vec3>& p) {
  const glm::vec3 n = newell_normal(p);
  // Diagonal 0-2 gives (0,1,2)(0,2,3); diagonal 1-3 gives (0,1,3)(1,2,3). A concave quad has only
  // one diagonal inside it, and only that split keeps both halves facing along n.
  const bool ok02 = faces_along(p[0], p[1], p[2], n) && faces_along(p[0], p[2], p[3], n);
  const bool ok13 = faces_along(p[0], p[1], p[3], n) && faces_along(p[1], p[2], p[3], n);
  const bool shorter02 = glm::dot(p[2] - p[0], p[2] - p[0]) <= glm::dot(p[3] - p[1], p[3] - p[1]);
  const bool use02 = ok02 == ok13 ? shorter02 : ok02;
  if (use02) return {0, 1, 2, 0, 2, 3};
  return {0, 1, 3, 1, 2, 3};
}

std::vector<uint32_t> ear_clip(const std::vector<glm::vec3>& p) {
  const glm::vec3 n = newell_normal(p);
  // Project onto the plane most perpendicular to n, keeping orientation: dropping axis k and
  // using axes (k+1, k+2) maps counter-clockwise about +n to positive signed area when n[k] > 0.
  int k = 0;
  if (std::fabs(n[1]) > std::fabs(n[k])) k = 1;
  if (std::fabs(n[2]) > std::fabs(n[k])) k = 2;
  const int u = (k + 1) % 3, v = (k + 2) % 3;
  const float sign = n[k] < 0.0f ? -1.0f : 1.0f;
  std::vector<glm::vec2> q(p.size());
  for (size_t i = 0; i < p.size(); ++i) q[i] = glm::vec2(p[i][u], sign * p[i][v]);
  const auto area2 = [&](uint32_t a, uint32_t b, uint32_t c) {
    const glm::vec2 e1 = q[b] - q[a], e2 = q[c] - q[a];
    return e1.x * e2.y - e1.y * e2.x;
  };

  std::vector<uint32_t> ring(p.size());
  for (size_t i = 0; i < ring.size(); ++i) ring[i] = static_cast<uint32_t>(i);
  std::vector<uint32_t> tris;
  while (ring.size() > 3) {
    bool clipped = false;
    for (size_t i = 0; i < ring.size() && !clipped; ++i) {
      const uint32_t a = ring[(i + ring.size() - 1) % ring.size()], b = ring[i], c = ring[(i + 1) % ring.size()];
      if (area2(a, b, c) <= 0.0f) continue;  // reflex or flat corner: not an ear
      bool empty = true;
      for (uint32_t r : ring) {
        if (r == a || r == b || r == c || q[r] == q[a] || q[r] == q[b] || q[r] == q[c]) continue;
        if (area2(a, b, r) >= 0.0f && area2(b, c, r) >= 0.0f && area2(c, a, r) >= 0.0f) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      tris.insert(tris.end(), {a, b, c});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) break;  // self-intersecting or degenerate: fan what is left
  }
  for (size_t i = 1; i + 1 < ring.size(); ++i) tris.insert(tris.end(), {ring[0], ring[i], ring[i + 1]});
  return tris;
}

}  // namespace

std::vector<uint32_t> triangulate_polygon(const std::vector<glm::vec3>& corners) {
  if (corners.size() < 3) return {};
  if (corners.size() == 3) return {0, 1, 2};
  if (corners.size() == 4) return split_quad(corners);
  return ear_clip(corners);
}

}  // namespace icvk
