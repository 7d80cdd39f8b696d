// hsh_rotation.h: the tilt matrices that bring a radiance record's coefficients into another
// frame (shaders/shared/rc_rotate.h reads them; docs/radiance-cache.md, "Frames").
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "rc/bsdf_projection.h"
#include "shared/hsh.h"
#include "shared/rc_layout.h"

namespace icvk {

struct TiltTable {
  gpu::RcTiltTable header{};
  std::vector<float> entries;
  size_t bytes() const { return entries.size() * sizeof(float); }
};

// T(beta) at `samples` tilts over [0, max_tilt] (radians), by a product quadrature of
// cos_nodes x 2 cos_nodes points over the hemisphere.
TiltTable tabulate_tilts(uint32_t order, uint32_t samples, float max_tilt, uint32_t cos_nodes = 64);

// A record's coefficients: mu (L cos), its translational gradients and its rotational gradients
// (L w_x, L w_y), rc_record.h.
struct RecordCoefficients {
  glm::vec3 mu[gpu::k_hsh_max_count] = {};
  glm::vec3 trans_x[gpu::k_hsh_max_count] = {};
  glm::vec3 trans_y[gpu::k_hsh_max_count] = {};
  glm::vec3 rot_x[gpu::k_hsh_max_count] = {};
  glm::vec3 rot_y[gpu::k_hsh_max_count] = {};
};

// rc_reflected_rotated on the CPU: L_o at wo (in the query's frame, columns t, b, n) from a record
// in its frame, `offset` away along its tangent and bitangent.
glm::vec3 rotated_reflected(const BsdfTable& table, const TiltTable& tilts, float roughness, glm::vec3 wo,
                            const RecordCoefficients& record, const glm::mat3& record_frame,
                            const glm::mat3& query_frame, glm::vec2 offset = glm::vec2(0.0f));

}  // namespace icvk
