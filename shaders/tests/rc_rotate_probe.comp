#version 460
// A radiance record read at a query point in another frame, on the GPU (shared/rc_rotate.h).
// Input (vec4s): params.count outgoing directions (query frame); then the record's frame (t, b,
// n), the query's frame (t, b, n); a header (BSDF texel base, tilt base as uint bits; tilt samples;
// max tilt); the query's offset (xy); the record's mu, rot_x, rot_y, trans_x, trans_y
// (k_hsh_max_count each); the BSDF table's texels; the
// tilt entries, four floats to a vec4. params.param0: the order, param1: the table's cos samples;
// fparams: (slices, roughness_lo, roughness_hi, roughness). Output: L_o per invocation (vec4).
#include "unit_dispatch.glsl"
#include "shared/hsh.h"

layout(std430, binding = ICVK_BINDING_TEST_INPUT) readonly buffer In { vec4 data[]; };
layout(std430, binding = ICVK_BINDING_TEST_OUTPUT) writeonly buffer Out { vec4 values[]; };

uint frames_at() { return params.count; }
uint coefficients_at() { return params.count + 8u; }
vec4 rc_bsdf_texel(uint index) { return data[index]; }
vec3 rc_record_mu(uint record, uint index) { return data[coefficients_at() + index].xyz; }
vec3 rc_record_rot_x(uint record, uint index) { return data[coefficients_at() + k_hsh_max_count + index].xyz; }
vec3 rc_record_rot_y(uint record, uint index) { return data[coefficients_at() + 2u * k_hsh_max_count + index].xyz; }
vec3 rc_record_trans_x(uint record, uint index) { return data[coefficients_at() + 3u * k_hsh_max_count + index].xyz; }
vec3 rc_record_trans_y(uint record, uint index) { return data[coefficients_at() + 4u * k_hsh_max_count + index].xyz; }
float rc_tilt_entry(uint index) { return data[index / 4u][index % 4u]; }
#include "shared/rc_rotate.h"

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= params.count) return;
  uint f = frames_at();
  vec4 header = data[f + 6u];
  RcBsdfTable t;
  t.base = floatBitsToUint(header.x);
  t.order = params.param0;
  t.cos_samples = params.param1;
  t.slices = uint(params.fparams.x);
  t.roughness_lo = params.fparams.y;
  t.roughness_hi = params.fparams.z;
  t.parts = k_rc_parts_plain;
  t.min_roughness = 0.0f;
  RcTiltTable r;
  r.base = floatBitsToUint(header.y);
  r.order = params.param0;
  r.samples = uint(header.z);
  r.max_tilt = header.w;
  RcEuler e = rc_euler(data[f].xyz, data[f + 1u].xyz, data[f + 2u].xyz, data[f + 3u].xyz, data[f + 4u].xyz,
                       data[f + 5u].xyz);
  values[i] = vec4(rc_reflected_rotated(t, r, rc_plain_lobe(params.fparams.w), data[i].xyz, 0u, e, data[f + 7u].xy, rc_no_gradient_cap()), 0.0f);
}
