#version 460
// rc_splat: the light glossy surfaces reflect from the radiance records, per pixel with its own
// view direction (Gautron et al. 2005's radiance cache splatting; docs/radiance-cache.md). A pixel
// whose material the records serve (RcBsdfTable.order > 0) sums, over its tile's records in their
// stored order (no atomics: the same bits on every run),
//   w_i L_o,i,   L_o,i = the record's coefficients, extrapolated by their translational
//                gradients, given the pixel's cosine by their rotational ones, brought into the
//                pixel's frame and dotted with the material's BSDF table (shared/rc_rotate.h),
// with w_i the irradiance record's weight (shared/ic_interpolate.h ic_weight: the same metric,
// fix-ups and switches). A record tilted further than the tilt table reaches is skipped. With
// textures, the pixel's lobe is its textured material's (shared/textures.h at the G-buffer's UV):
// its roughness picks the table's slices, its albedo and metallic combine a table of corners, and
// a roughness below the table's min_roughness leaves the pixel to the path-traced rest.
// Output per pixel (ICVK_BINDING_RC_RESULT, encoded as shared/rc_layout.h says): xyz L_o / sum w,
// w sum w (rc_cut_weight when lavapipe's loop budget left some records out); where no record has
// weight, the nearest record's L_o read at its own position and w = 0; k_rc_grazing where the
// view is too grazing (rc_serves_view); k_rc_not_served where the records do not serve the pixel
// (sky, Lambertian or path-traced lobes, no record in the tile).
#extension GL_GOOGLE_include_directive : require
#include "shared/layout.h"
#include "shared/types.h"
#include "shared/ic_common.h"
#include "shared/rc_layout.h"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/invocation.glsl"
#include "lib/ic_switches.glsl"
layout(constant_id = ICVK_SPEC_RC_ORDER) const uint c_rc_order = 1u;
layout(constant_id = ICVK_SPEC_RC_MIN_VIEW_COS) const float c_rc_min_view_cos = 0.0;
layout(push_constant) uniform Push { IcPush pc; };
layout(std140, binding = ICVK_BINDING_FRAME) uniform Frame { FrameUniforms frame; };
layout(std430, binding = ICVK_BINDING_MATERIALS) readonly buffer Materials { GpuMaterial materials[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_POSITION) readonly buffer G0 { vec4 g_position[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_NORMAL) readonly buffer G1 { vec4 g_normal[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_SURFACE) readonly buffer G4 { vec4 g_surface[]; };
layout(std430, binding = ICVK_BINDING_IC_RECORDS) readonly buffer Records { IcRecord records[]; };
layout(std430, binding = ICVK_BINDING_IC_TILE_RANGES) readonly buffer Ranges { uint tile_offsets[]; };
layout(std430, binding = ICVK_BINDING_IC_TILE_ENTRIES) readonly buffer Entries { uint tile_entries[]; };
layout(std430, binding = ICVK_BINDING_RC_COEFFICIENTS) readonly buffer Coefficients { float rc_coefficients[]; };
layout(std430, binding = ICVK_BINDING_RC_MATERIALS) readonly buffer RcMaterials { RcBsdfTable rc_materials[]; };
layout(std430, binding = ICVK_BINDING_RC_TEXELS) readonly buffer RcTexels { vec4 rc_texels[]; };
layout(std430, binding = ICVK_BINDING_RC_TILTS) readonly buffer RcTilts {
  RcTiltTable rc_tilt_header;
  float rc_tilts[];
};
layout(std430, binding = ICVK_BINDING_RC_RESULT) writeonly buffer RcResult { vec4 rc_result[]; };

IcRecord ic_record(uint i) { return records[i]; }
uint ic_tile_entry(uint i) { return tile_entries[i]; }
uvec2 ic_tile_range(uint tile) { return uvec2(tile_offsets[tile], tile_offsets[tile + 1u]); }

// Part p (0 mu, 1 trans_x, 2 trans_y, 3 rot_x, 4 rot_y) of a record's coefficient (rc_layout.h).
vec3 rc_part(uint record, uint index, uint p) {
  uint b = (record * c_rc_order * c_rc_order + index) * k_rc_coefficient_floats + 3u * p;
  return vec3(rc_coefficients[b], rc_coefficients[b + 1u], rc_coefficients[b + 2u]);
}
vec4 rc_bsdf_texel(uint index) { return rc_texels[index]; }
vec3 rc_record_mu(uint record, uint index) { return rc_part(record, index, 0u); }
vec3 rc_record_trans_x(uint record, uint index) { return rc_part(record, index, 1u); }
vec3 rc_record_trans_y(uint record, uint index) { return rc_part(record, index, 2u); }
vec3 rc_record_rot_x(uint record, uint index) { return rc_part(record, index, 3u); }
vec3 rc_record_rot_y(uint record, uint index) { return rc_part(record, index, 4u); }
float rc_tilt_entry(uint index) { return rc_tilts[index]; }

#include "lib/scene_features.glsl"
#include "lib/scene_data.glsl"
#include "shared/textures.h"
#include "shared/ic_interpolate.h"
#include "shared/rc_rotate.h"
#include "shared/bvh_layout.h"
#include "shared/camera.h"
#include "shared/frame.h"
#include "shared/pixel_tiles.h"

const vec4 k_rc_nothing = vec4(0.0, 0.0, 0.0, k_rc_not_served);

// The loop iterations a pixel may spend (of lavapipe's 65535 per invocation, less a margin for
// the tile loop's own and the fallback's).
const uint k_rc_loop_budget = 60000u;

// Loop iterations of reading one record through a table of `order` (rc_record_gradient_cap's norm,
// rc_reflected_rotated's turned coefficients and its tilt products), an upper bound.
uint rc_loop_iterations(uint order) {
  uint nr = c_rc_order;
  return 2u * nr * nr + 2u * nr + rc_even_count(order) * (rc_even_count(nr) + nr + 1u) + 2u * order;
}

// The record's gradient cap (shared/rc_rotate.h), with the irradiance record's fix-ups:
//   - every coefficient's gradient is scaled, per channel, as the record's irradiance gradient
//     was by its cap (ic_cap_gradient: the change over the footprint a R within E), since the
//     irradiance gradient is sqrt(2 pi) times coefficient (0, 0)'s;
//   - then over the footprint no coefficient moves by more than the coefficients' norm (an upper
//     bound of every one of them), per channel: a gather stratum that hit geometry very close
//     makes wall terms of any size.
RcGradientCap rc_record_gradient_cap(uint i, IcRecord r) {
  RcGradientCap cap;
  vec3 gx = rc_record_trans_x(i, 0u), gy = rc_record_trans_y(i, 0u);
  vec3 raw = sqrt(2.0 * k_pi) * sqrt(gx * gx + gy * gy);
  vec3 capped = vec3(length(r.trans_grad_r), length(r.trans_grad_g), length(r.trans_grad_b));
  cap.scale = vec3(raw.x > capped.x ? capped.x / raw.x : 1.0, raw.y > capped.y ? capped.y / raw.y : 1.0,
                   raw.z > capped.z ? capped.z / raw.z : 1.0);
  vec3 norm2 = vec3(0.0);
  for (uint c = 0u; c < c_rc_order * c_rc_order; ++c) {
    vec3 mu = rc_record_mu(i, c);
    norm2 += mu * mu;
  }
  float footprint = pc.accuracy * max(r.radius, r.radius_v);
  cap.max_gradient = footprint > 0.0 ? sqrt(norm2) / footprint : vec3(0.0);
  return cap;
}

// Record i's reflected light at x (frame tq, bq, n; wo local), or -1 when it is tilted beyond the
// tilt table; the offset is used only with the gradients on.
float rc_record_light(uint i, RcBsdfTable t, RcLobe lobe, vec3 x, vec3 tq, vec3 bq, vec3 n, vec3 wo, bool offset,
                      out vec3 light) {
  IcRecord r = ic_record(i);
  vec3 tr;
  vec3 br;
  frame_from_normal(r.normal, tr, br);
  RcEuler e = rc_euler(tr, br, r.normal, tq, bq, n);
  light = vec3(0.0);
  if (e.beta > rc_tilt_header.max_tilt) return -1.0;
  vec3 d = x - r.position;
  vec2 o = offset ? vec2(dot(d, tr), dot(d, br)) : vec2(0.0);
  light = max(rc_reflected_rotated(t, rc_tilt_header, lobe, wo, i, e, o, rc_record_gradient_cap(i, r)), vec3(0.0));
  return 1.0;
}

void main() {
  uvec2 p = tiled_pixel(pc.dispatch_first + flat_invocation_index(), (frame.width + 7u) / 8u);
  if (p.x >= frame.width || p.y >= frame.height) return;
  uint i = p.y * frame.width + p.x;
  vec4 gn = g_normal[i];
  uint material = floatBitsToUint(gn.w);
  if (material == k_no_hit || rc_materials[material].order == 0u) {
    rc_result[i] = k_rc_nothing;
    return;
  }
  RcBsdfTable t = rc_materials[material];
  GpuMaterial m = materials[material];
  if (c_has_textures) m = textured_material(c_features, m, g_surface[i].xy);
  if (!rc_serves_lobe(t, m.roughness)) {
    rc_result[i] = k_rc_nothing;
    return;
  }
  RcLobe lobe = rc_pixel_lobe(t, m.roughness, m.albedo, m.metallic, c_has_textures);
  vec3 x = g_position[i].xyz;
  vec3 n = gn.xyz;
  vec3 tq;
  vec3 bq;
  frame_from_normal(n, tq, bq);
  vec3 view = -camera_direction(frame, float(p.x) + 0.5, float(p.y) + 0.5);
  vec3 wo = vec3(dot(view, tq), dot(view, bq), dot(view, n));
  if (!rc_serves_view(wo.z, c_rc_min_view_cos)) {
    rc_result[i] = vec4(0.0, 0.0, 0.0, k_rc_grazing);
    return;
  }
  IcPush s = ic_switched(pc, k_ic_splat_switches);
  bool gradients = (s.flags & k_ic_gradients) != 0u;
  uint tile = (p.y / k_ic_tile_size) * pc.tiles_x + p.x / k_ic_tile_size;
  uvec2 range = ic_tile_range(tile);
  vec3 sum = vec3(0.0);
  float weights = 0.0;
  // lavapipe ends every loop of an invocation once its loops have run 65535 iterations in total,
  // silently (docs/architecture.md): the records a pixel reads are kept within that budget, the
  // rest left out and the pixel marked (w <= -2), so that stats count it rather than a silently
  // cut-short sum.
  uint budget = k_rc_loop_budget - min(k_rc_loop_budget, range.y - range.x);
  uint per_record = rc_loop_iterations(t.order);
  bool cut = false;
  for (uint e = range.x; e < range.y; ++e) {
    uint ri = ic_tile_entry(e);
    float w = ic_weight(ic_record(ri), x, n, s);
    if (!(w > 0.0)) continue;
    if (per_record > budget) {
      cut = true;
      break;
    }
    budget -= per_record;
    vec3 light;
    if (rc_record_light(ri, t, lobe, x, tq, bq, n, wo, gradients, light) < 0.0) continue;
    sum += w * light;
    weights += w;
  }
  if (weights > 0.0) {
    rc_result[i] = vec4(sum / weights, cut ? rc_cut_weight(weights) : weights);
    return;
  }
  uint nearest = ic_nearest_record(x, n, tile);
  vec3 light;
  if (nearest == k_ic_no_record || rc_record_light(nearest, t, lobe, x, tq, bq, n, wo, false, light) < 0.0) {
    rc_result[i] = k_rc_nothing;
    return;
  }
  rc_result[i] = vec4(light, 0.0);
}
