// pass_shaders.h: the renderer's embedded kernels (shaders/passes/), by name ("passes/trace_rays").
#pragma once
#include <stdexcept>
#include <string>
#include <string_view>

#include "util/embedded_shader.h"

namespace icvk::pass_shaders {
const EmbeddedShader* find(std::string_view name);
}

namespace icvk {

inline const EmbeddedShader& pass_shader(std::string_view name) {
  const EmbeddedShader* s = pass_shaders::find(name);
  if (!s) throw std::logic_error("no embedded kernel '" + std::string(name) + "'");
  return *s;
}

}  // namespace icvk
