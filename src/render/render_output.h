// render_output.h: turns the renderers' running sums and G-buffer into RenderResult images. The
// GPU and CPU renderers keep the same per-pixel layout (the kernels' buffers), so both finish here.
#pragma once
#include <vector>

#include <glm/glm.hpp>

#include "render/render_types.h"

namespace icvk {

struct RenderAccumulators {
  // Per pixel, row-major: colour sum (w: rays traced) and direct-light sum, in double (float sums
  // of 10^5 samples would round each addition by a percent of a sample), and the G-buffer texels
  // of shaders/shared/path_tracer.h GBufferTexel.
  std::vector<glm::dvec4> color, direct;
  std::vector<glm::vec4> position_depth, normal_material, geometry_cone, albedo_emission;
};

// Rays traced so far: the kernels count each pixel's rays in colour sum .w (plus one primary ray
// per pixel for the G-buffer).
uint64_t rays_traced(const std::vector<glm::dvec4>& color_sums);

// Adds a batch's float sums into the double ones.
void add_sums(std::vector<glm::dvec4>& sums, const std::vector<glm::vec4>& batch);

// Fills r.color/direct/indirect (sums divided by `samples`) and the AOVs, and r.rays.
void finish_images(const RenderAccumulators& acc, uint32_t width, uint32_t height, uint32_t samples, RenderResult& r);

}  // namespace icvk
