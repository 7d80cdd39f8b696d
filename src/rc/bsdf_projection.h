// bsdf_projection.h: glossy BSDFs projected onto hemispherical harmonics, the tables radiance
// records are resolved through (shaders/shared/rc_bsdf.h reads them; docs/radiance-cache.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "shared/bsdf.h"
#include "shared/hsh.h"
#include "shared/rc_layout.h"

namespace icvk {

// How finely a table is made: cos theta_o samples, roughness slices over [lo, hi], and the
// samples behind each entry (a deterministic multiple-importance quadrature: the BSDF's lobes and
// the uniform hemisphere, Hammersley points each, balance heuristic). corners: each entry at the
// four corners albedo 0 / 1 by metallic 0 / 1 (gpu::k_rc_parts_corners, for a lobe whose albedo or
// metallic is textured), not at the material's own.
struct BsdfTableShape {
  uint32_t order = 6;
  uint32_t cos_samples = 32;
  uint32_t slices = 1;
  float roughness_lo = 0.5f;
  float roughness_hi = 0.5f;
  uint32_t samples = 32768;
  bool corners = false;
  float min_roughness = 0.0f;  // the header's: pixels glossier than this are not served
};

// One material's table: rc_bsdf.h's layout, rgb in xyz of each texel.
struct BsdfTable {
  gpu::RcBsdfTable header{};
  std::vector<glm::vec4> texels;
  size_t bytes() const { return texels.size() * sizeof(glm::vec4); }
};

// t_l^m = integral of f(wo, w) H_l^m(w) dw (m >= 0, rc_even_index order) at
// wo = (sin theta_o, 0, cos theta_o).
std::vector<glm::vec3> project_bsdf(const gpu::Bsdf& b, float cos_o, uint32_t order, uint32_t samples);
// The same for several lobes from one point set, drawn by `sampler`'s densities.
std::vector<std::vector<glm::vec3>> project_bsdfs(const std::vector<gpu::Bsdf>& parts, const gpu::Bsdf& sampler,
                                                  float cos_o, uint32_t order, uint32_t samples);

// The material's BSDF with its roughness replaced (GGX lobes; Phong keeps its exponent).
gpu::Bsdf bsdf_with_roughness(const gpu::GpuMaterial& m, uint32_t features, float roughness);

// Corner `part` of a table of corners (rc_bsdf.h): the material with albedo (part & 1) and
// metallic (part >> 1), at `roughness`.
gpu::Bsdf bsdf_corner(const gpu::GpuMaterial& m, uint32_t features, float roughness, uint32_t part);

BsdfTable tabulate_bsdf(const gpu::GpuMaterial& m, uint32_t features, const BsdfTableShape& shape);

// How wrong a record of `order` makes the light the lobe reflects: incident radiance 1 inside a
// cap of half-angle 20 degrees and 0 outside (a bright patch of indirect light, the sharpest
// thing a gather sees often), at 13 cap positions and 8 view angles; the RMS of
// |L_o(order) - L_o(exact)| over the lobe's reflectance under a uniform L = 1; or, where larger,
// the RMS over the views of the relative error under that uniform L itself (the furnace: a low
// order misses a lobe that weights grazing light apart from cos theta). Luminance.
// Entry n - 1 is order n's, for n = 1 .. k_hsh_max_order.
std::vector<float> rc_reflection_errors(const gpu::Bsdf& b);

// The lowest order whose reflection error is at most `tolerance`; 0 when even k_hsh_max_order is
// not enough (the surface is then path-traced per pixel). The default tolerance, 2 % of the
// lobe's reflectance, is where the measured orders (docs/radiance-cache.md) land in the range the
// radiance-caching papers use (3 to 10) for roughness 0.3 to 0.6.
constexpr float k_rc_order_tolerance = 0.02f;
uint32_t rc_order_for(const gpu::Bsdf& b, float tolerance = k_rc_order_tolerance);

}  // namespace icvk
