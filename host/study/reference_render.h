// reference_render.h: renders a converged path-traced reference (progressively, until its
// relative standard error reaches the target), and reuses one on disk whose header fits.
#pragma once
#include <filesystem>

#include "render/render_types.h"
#include "study/reference.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace icvk {

// `base` gives the scene's size and depths; the method, spp and seed come from `settings`.
ReferenceImage render_reference(vk::Context& ctx, vk::PipelineLibrary& pipelines, const Scene& scene,
                                const RenderOptions& base, const ReferenceSettings& settings,
                                const RenderProgress& progress = {});

// The reference in `path` if the file exists and fits (reference_fits); otherwise a new one,
// rendered and written to `path`. `reused` tells which; `why_not` why an existing file was not used.
ReferenceImage load_or_render_reference(vk::Context& ctx, vk::PipelineLibrary& pipelines, const Scene& scene,
                                        const RenderOptions& base, const ReferenceSettings& settings,
                                        const std::filesystem::path& path, bool& reused, std::string& why_not,
                                        const RenderProgress& progress = {});

}  // namespace icvk
