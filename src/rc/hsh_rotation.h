// hsh_rotation.h: the tilt matrices that bring a radiance record's coefficients into another
// frame (shaders/shared/rc_rotate.h reads them; docs/radiance-cache.md, "Frames").
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "shared/hsh.h"
#include "shared/rc_layout.h"

namespace icvk {

struct TiltTable {
  gpu::RcTiltTable header{};
  std::vector<float> entries;
  size_t bytes() const { return entries.size() * sizeof(float); }
};

// T(beta) at `samples` tilts over [0, max_tilt] (radians, at most pi/2: the weight never lets a
// record serve a query tilted further), by a product quadrature of cos_nodes x 2 cos_nodes points
// over the hemisphere. A max_tilt outside (0, pi/2] throws std::invalid_argument.
TiltTable tabulate_tilts(uint32_t order, uint32_t samples, float max_tilt, uint32_t cos_nodes = 32);

}  // namespace icvk
