// hammersley.h: the base-2 radical inverse and Hammersley point sets, for the host's
// deterministic quadratures (src/rc/) and the tests' reference integrals.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

namespace icvk {

// The bits of i mirrored about the binary point: van der Corput's sequence, in [0, 1).
inline double radical_inverse2(uint32_t i) {
  i = (i << 16u) | (i >> 16u);
  i = ((i & 0x55555555u) << 1u) | ((i & 0xAAAAAAAAu) >> 1u);
  i = ((i & 0x33333333u) << 2u) | ((i & 0xCCCCCCCCu) >> 2u);
  i = ((i & 0x0F0F0F0Fu) << 4u) | ((i & 0xF0F0F0F0u) >> 4u);
  i = ((i & 0x00FF00FFu) << 8u) | ((i & 0xFF00FF00u) >> 8u);
  return double(i) * (1.0 / 4294967296.0);
}

// Point i of an n-point Hammersley set in [0, 1)^2.
inline glm::vec2 hammersley(uint32_t i, uint32_t n) {
  return {float((double(i) + 0.5) / double(n)), float(radical_inverse2(i))};
}

}  // namespace icvk
