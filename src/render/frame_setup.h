// frame_setup.h: the per-frame constants (shaders/shared/types.h FrameUniforms) of a render.
#pragma once
#include "render/render_types.h"
#include "render/scene_tables.h"
#include "scene/scene.h"
#include "shared/types.h"

namespace icvk {

// The camera of `scene` for a width x height image, the other fields zero.
gpu::FrameUniforms camera_uniforms(const Scene& scene, uint32_t width, uint32_t height);

// Camera and sky from the scene; image size, seed and path settings from `options`; the light
// list's size and power, and the origin the camera is placed relative to, from `tables`.
gpu::FrameUniforms frame_uniforms(const Scene& scene, const SceneTables& tables, const RenderOptions& options);

}  // namespace icvk
