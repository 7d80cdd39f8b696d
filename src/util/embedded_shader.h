#pragma once
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace icvk {
// A SPIR-V module compiled at build time and linked into the binary (cmake/EmbedShaders.cmake).
struct EmbeddedShader {
  std::string_view name;  // path under shaders/ without extension, e.g. "tests/rng_probe"
  const uint32_t* words;
  size_t word_count;
};
}  // namespace icvk
