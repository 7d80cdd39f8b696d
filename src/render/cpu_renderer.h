// cpu_renderer.h: the CPU reference renderer. It runs the same shared functions as the kernels
// (shaders/shared/path_tracer.h) on all hardware threads: the same seed gives the same sample
// sequence as the GPU. Slow; for tests at small resolutions and for debugging (--backend cpu).
#pragma once
#include "render/render_types.h"

namespace icvk {

RenderResult render_cpu(const Scene& scene, const RenderOptions& options, const RenderProgress& progress = {});

}  // namespace icvk
