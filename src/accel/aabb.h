// aabb.h: axis-aligned boxes for the BVH builder.
#pragma once
#include <limits>

#include <glm/glm.hpp>

namespace icvk {

struct Aabb {
  glm::vec3 lo{std::numeric_limits<float>::infinity()};
  glm::vec3 hi{-std::numeric_limits<float>::infinity()};

  void grow(glm::vec3 p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void grow(const Aabb& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
  glm::vec3 extent() const { return empty() ? glm::vec3(0.0f) : hi - lo; }
  glm::vec3 centroid() const { return 0.5f * (lo + hi); }
  float half_area() const {
    glm::vec3 e = extent();
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
};

}  // namespace icvk
