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
  std::vector<glm::dvec4> volume;  // the volume AOV's sums: scenes with media only, else empty
  std::vector<glm::vec4> position_depth, normal_material, geometry_cone, albedo_emission;
  std::vector<glm::vec4> surface;  // the G-buffer's UVs: filled by the CPU renderer only (no host pass reads them)
  // With RenderOptions::variance: per pixel, the sums over submissions of n_j m_j^2 (m_j: the
  // submission's mean of n_j samples) for colour and for indirect light, and the submissions made.
  std::vector<glm::dvec3> color_sq, indirect_sq;
  uint32_t submissions = 0;
};

// Adds one submission of `count` samples (its float sums) to the variance moments.
void add_batch_moments(RenderAccumulators& acc, const std::vector<glm::vec4>& color_batch,
                       const std::vector<glm::vec4>& direct_batch, uint32_t count);

// The variance of the mean estimated from batch means: per value, s^2 / N with
// s^2 = (sum n_j m_j^2 - N M^2) / (B - 1), M the mean over all N samples and B the submissions
// (exact for equal batches). Fills r.color_variance, r.indirect_variance and r.rel_std_error.
// Needs B >= 2; with fewer the variances are left empty.
void finish_variance(const RenderAccumulators& acc, uint32_t samples, RenderResult& r);

// sqrt(mean over values of the colour's variance of the mean) / mean colour value: the image's
// relative standard error, which `--rel-error` stops at. +inf while B < 2.
double image_rel_std_error(const RenderAccumulators& acc, uint32_t samples);

// Rays traced so far: the kernels count each pixel's rays in colour sum .w (plus one primary ray
// per pixel for the G-buffer).
uint64_t rays_traced(const std::vector<glm::dvec4>& color_sums);

// Adds a batch's float sums into the double ones.
void add_sums(std::vector<glm::dvec4>& sums, const std::vector<glm::vec4>& batch);

// Fills r.color/direct/indirect (sums divided by `samples`) and the AOVs, and r.rays.
void finish_images(const RenderAccumulators& acc, uint32_t width, uint32_t height, uint32_t samples, RenderResult& r);

}  // namespace icvk
