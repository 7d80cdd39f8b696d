#include "scene/scene_geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "scene/scene_loader.h"
#include "scene/tangent_frames.h"

namespace icvk {
namespace {

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string format_vec(const glm::vec3& v) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%g, %g, %g)", double(v.x), double(v.y), double(v.z));
  return buffer;
}

// A corner's tangent through the transform, and the bitangent its frame implies
// (w * cross(normal, tangent), with the triangle's own normal where the corner has none), so that
// the sign can be settled against the corner's final normal.
void transform_tangent(const glm::vec3 local_p[3], const glm::vec3* local_n, const glm::vec4& t, const glm::mat3& linear,
                       glm::vec4& tangent, glm::vec3& bitangent) {
  tangent = glm::vec4(0.0f);
  bitangent = glm::vec3(0.0f);
  const glm::vec3 tw = linear * glm::vec3(t);
  const float len = glm::length(tw);
  if (!(len > 0.0f) || !std::isfinite(len)) return;  // none (a padding zero), or collapsed
  glm::vec3 n = local_n ? *local_n : glm::vec3(0.0f);
  if (n == glm::vec3(0.0f)) n = glm::cross(local_p[1] - local_p[0], local_p[2] - local_p[0]);
  tangent = glm::vec4(tw / len, 1.0f);
  bitangent = linear * ((t.w < 0.0f ? -1.0f : 1.0f) * glm::cross(n, glm::vec3(t)));
}

}  // namespace

bool is_degenerate_triangle(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2) {
  if (!finite(p0) || !finite(p1) || !finite(p2)) return true;
  // The test itself in double, so it measures the triangle rather than rounding in the test.
  const glm::dvec3 a(p0), b(p1), c(p2);
  const glm::dvec3 e1 = b - a, e2 = c - a, e3 = c - b;
  const double twice_area = glm::length(glm::cross(e1, e2));
  const double longest2 = std::max({glm::dot(e1, e1), glm::dot(e2, e2), glm::dot(e3, e3)});
  const double eps = double(std::numeric_limits<float>::epsilon());
  if (!(twice_area > eps * longest2)) return true;
  // The GPU computes the normal in float: it must not underflow or overflow there either.
  const glm::vec3 n = glm::cross(p1 - p0, p2 - p0);
  const float len = glm::length(n);
  return !(len > 0.0f) || !std::isfinite(len);
}

std::vector<glm::vec3> quad_triangles(const glm::vec3 corners[4]) {
  return {corners[0], corners[1], corners[2], corners[0], corners[2], corners[3]};
}

std::vector<glm::vec3> box_triangles(const glm::vec3& lo, const glm::vec3& hi, bool inward) {
  std::vector<glm::vec3> tris;
  for (int axis = 0; axis < 3; ++axis) {
    // u x v = +axis, so (base, base+u, base+u+v, base+v) is counter-clockwise seen from +axis.
    const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
    glm::vec3 u(0.0f), v(0.0f);
    u[ua] = hi[ua] - lo[ua];
    v[va] = hi[va] - lo[va];
    for (int side = 0; side < 2; ++side) {
      glm::vec3 base = lo;
      base[axis] = side == 0 ? lo[axis] : hi[axis];
      glm::vec3 q[4] = {base, base + u, base + u + v, base + v};
      // The face at hi looks along +axis, the one at lo along -axis; inward turns both around.
      if ((side == 0) != inward) std::swap(q[1], q[3]);
      const std::vector<glm::vec3> t = quad_triangles(q);
      tris.insert(tris.end(), t.begin(), t.end());
    }
  }
  return tris;
}

void GeometryBuilder::append(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                             const std::vector<uint32_t>& material_ids, const glm::mat4& transform, bool flip,
                             const std::string& where, const CornerAttributes& attributes) {
  const glm::mat3 linear(transform);
  const glm::mat3 normal_matrix = glm::transpose(glm::inverse(linear));
  // A mirror reverses the winding of every triangle; `flip` reverses it on purpose. Both: neither.
  const bool swap_winding = (glm::determinant(linear) < 0.0f) != flip;
  const float normal_sign = flip ? -1.0f : 1.0f;

  Scene& s = *scene_;
  // The first mesh with UVs (tangents) gives the triangles before it zeros.
  if (attributes.uvs && s.uvs.size() < s.positions.size()) s.uvs.resize(s.positions.size(), glm::vec2(0.0f));
  if (attributes.tangents && s.tangents.size() < s.positions.size()) s.tangents.resize(s.positions.size(), glm::vec4(0.0f));
  const bool keep_uvs = attributes.uvs || !s.uvs.empty();
  const bool keep_tangents = attributes.tangents || !s.tangents.empty();
  for (size_t t = 0; t < material_ids.size(); ++t) {
    glm::vec3 p[3], n[3];
    glm::vec2 uv[3] = {};
    glm::vec4 tangent[3] = {};
    glm::vec3 bitangent[3] = {};
    for (size_t k = 0; k < 3; ++k) {
      p[k] = glm::vec3(transform * glm::vec4(positions[3 * t + k], 1.0f));
      if (!finite(p[k])) {
        throw InputError(where + ": vertex " + format_vec(positions[3 * t + k]) + " is not finite after the transform");
      }
      n[k] = glm::vec3(0.0f);
      if (!normals.empty() && normals[3 * t + k] != glm::vec3(0.0f)) {
        n[k] = normal_sign * glm::normalize(normal_matrix * normals[3 * t + k]);
      }
      if (attributes.uvs) uv[k] = (*attributes.uvs)[3 * t + k];
      if (attributes.tangents) {
        transform_tangent(&positions[3 * t], normals.empty() ? nullptr : &normals[3 * t + k],
                          (*attributes.tangents)[3 * t + k], linear, tangent[k], bitangent[k]);
      }
    }
    if (swap_winding) {
      std::swap(p[1], p[2]);
      std::swap(n[1], n[2]);
      std::swap(uv[1], uv[2]);
      std::swap(tangent[1], tangent[2]);
      std::swap(bitangent[1], bitangent[2]);
    }
    if (is_degenerate_triangle(p[0], p[1], p[2])) {
      ++s.dropped_degenerate;
      continue;
    }
    const glm::vec3 geometric = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
    for (size_t k = 0; k < 3; ++k) {
      s.positions.push_back(p[k]);
      const bool shading = finite(n[k]) && n[k] != glm::vec3(0.0f);
      any_shading_normal_ = any_shading_normal_ || shading;
      s.normals.push_back(shading ? n[k] : geometric);
      if (keep_uvs) s.uvs.push_back(uv[k]);
      if (keep_tangents) {
        // Orthogonal to the final normal (a transform that is not a rotation shears the frame),
        // and w from the side the transformed bitangent lies on: mirrors and `flip` turn it.
        const glm::vec3 nk = shading ? n[k] : geometric;
        glm::vec4 tk = tangent[k];
        if (tk != glm::vec4(0.0f)) {
          const glm::vec3 ortho = glm::vec3(tk) - nk * glm::dot(nk, glm::vec3(tk));
          const float len = glm::length(ortho);
          const glm::vec3 dir = len > 1e-6f ? ortho / len : any_orthogonal(nk);
          tk = glm::vec4(dir, glm::dot(glm::cross(nk, dir), bitangent[k]) < 0.0f ? -1.0f : 1.0f);
        }
        s.tangents.push_back(tk);
      }
    }
    s.material_ids.push_back(material_ids[t]);
  }
}

void GeometryBuilder::finish() {
  if (!any_shading_normal_) {
    scene_->normals.clear();
    scene_->normals.shrink_to_fit();
  }
}

}  // namespace icvk
