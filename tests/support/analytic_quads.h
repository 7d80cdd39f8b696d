// analytic_quads.h: planar quads in double precision for the CPU tests' analytic truths: Lambert's
// projected solid angle, and ray casts against them (tests/core/ic_gradient_test.cpp and
// ic_hessian_mesh_test.cpp build emitters and occluders from them).
#pragma once
#include <array>
#include <cmath>
#include <cstddef>

#include <glm/glm.hpp>

namespace icvk::test {

struct Quad {
  std::array<glm::dvec3, 4> v;  // convex, planar, in order
};

inline Quad horizontal_square(const glm::dvec3& centre, double side) {
  const double h = 0.5 * side;
  return {{{centre + glm::dvec3(-h, -h, 0.0), centre + glm::dvec3(h, -h, 0.0), centre + glm::dvec3(h, h, 0.0),
            centre + glm::dvec3(-h, h, 0.0)}}};
}

// Lambert's formula: the projected solid angle of q seen from x with unit normal n (q entirely
// above x's horizon); edge angles by atan2, accurate for short edges too.
inline double projected_solid_angle(const Quad& q, const glm::dvec3& x, const glm::dvec3& n) {
  double sum = 0.0;
  for (size_t i = 0; i < q.v.size(); ++i) {
    const glm::dvec3 a = glm::normalize(q.v[i] - x);
    const glm::dvec3 b = glm::normalize(q.v[(i + 1) % q.v.size()] - x);
    const glm::dvec3 c = glm::cross(a, b);
    sum += std::atan2(glm::length(c), glm::dot(a, b)) * glm::dot(n, glm::normalize(c));
  }
  return std::abs(0.5 * sum);
}

// Ray from x along unit w against q: the distance, or < 0 for a miss.
inline double intersect(const Quad& q, const glm::dvec3& x, const glm::dvec3& w) {
  const glm::dvec3 nq = glm::cross(q.v[1] - q.v[0], q.v[2] - q.v[0]);
  const double denom = glm::dot(w, nq);
  if (denom == 0.0) return -1.0;
  const double s = glm::dot(q.v[0] - x, nq) / denom;
  if (s <= 0.0) return -1.0;
  const glm::dvec3 p = x + s * w;
  for (size_t i = 0; i < q.v.size(); ++i)
    if (glm::dot(glm::cross(q.v[(i + 1) % q.v.size()] - q.v[i], p - q.v[i]), nq) < 0.0) return -1.0;
  return s;
}

}  // namespace icvk::test
