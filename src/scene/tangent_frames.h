// tangent_frames.h: tangents for normal mapping where a mesh gives none (glTF 2.0 §3.7.2.1 asks
// for MikkTSpace; this is the per-triangle UV gradient, which agrees with it on the flat and
// gently curved surfaces the scenes here have).
#pragma once
#include <glm/glm.hpp>

namespace icvk {

// The tangent frames of one triangle's corners: xyz the direction of increasing u, made
// orthogonal to each corner's normal (n[k], or the geometric normal where n[k] is zero), w the
// sign of the bitangent (the direction of increasing v) relative to cross(normal, tangent).
// Degenerate UVs (all corners on a line in UV space) give an arbitrary tangent orthogonal to the
// normal, w = 1.
void triangle_tangents(const glm::vec3 p[3], const glm::vec2 uv[3], const glm::vec3 n[3], glm::vec4 out[3]);

// A unit vector orthogonal to the unit vector `v`.
glm::vec3 any_orthogonal(const glm::vec3& v);

}  // namespace icvk
