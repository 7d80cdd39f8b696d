// frame_setup.h: the per-frame constants (shaders/shared/types.h FrameUniforms) from a scene.
#pragma once
#include "scene/scene.h"
#include "shared/types.h"

namespace icvk {

// Camera and sky from the scene; image size width x height; the path tracer's settings; light
// count and total power from the caller (see src/render/light_table.h).
gpu::FrameUniforms frame_uniforms(const Scene& scene, uint32_t width, uint32_t height);

}  // namespace icvk
