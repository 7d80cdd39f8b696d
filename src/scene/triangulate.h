// triangulate.h: splitting an OBJ polygon into triangles that keep its winding.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace icvk {

// Triangles (3 corner indices each) covering the polygon `corners`, in the polygon's winding.
// Quads are split along the diagonal that keeps both halves facing the polygon's way (the
// shorter one if both do); larger polygons by ear clipping in the plane of their Newell normal,
// so concave polygons work too. A polygon ear clipping cannot finish (self-intersecting) is
// finished as a fan. Degenerate output triangles are left to the caller to drop.
std::vector<uint32_t> triangulate_polygon(const std::vector<glm::vec3>& corners);

}  // namespace icvk
