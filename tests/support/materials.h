#pragma once
// A GpuMaterial from its lobe's parameters, for the BSDF tests.
#include <cstdint>

#include "shared/types.h"

namespace icvk::test {

inline gpu::GpuMaterial material(uint32_t type, glm::vec3 albedo, glm::vec3 specular, float roughness,
                                 float metallic = 0.0f, float weight = 1.0f, float exponent = 0.0f) {
  gpu::GpuMaterial m{};
  m.flags = type;
  m.albedo = albedo;
  m.specular = specular;
  m.roughness = roughness;
  m.metallic = metallic;
  m.specular_weight = weight;
  m.exponent = exponent;
  return m;
}

}  // namespace icvk::test
