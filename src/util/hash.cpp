#include "util/hash.h"

#include <bit>

namespace icvk {

uint64_t fnv1a(const void* data, size_t size, uint64_t h) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

uint64_t hash_u32(uint32_t v, uint64_t h) {
  uint8_t b[4];
  for (int i = 0; i < 4; ++i) b[i] = static_cast<uint8_t>(v >> (8 * i));
  return fnv1a(b, 4, h);
}

uint64_t hash_vec3(const glm::vec3& v, uint64_t h) {
  for (int i = 0; i < 3; ++i) h = hash_u32(std::bit_cast<uint32_t>(v[i]), h);
  return h;
}

}  // namespace icvk
