#version 460
// Hemispherical harmonics and a BSDF table read on the GPU (shared/hsh.h, shared/rc_bsdf.h).
// Input (vec4s): params.count directions, then k_hsh_max_count record coefficients mu (rgb),
// then a table's texels. params.param0: the order; params.param1: the table's cos samples;
// fparams: (slices, roughness_lo, roughness_hi, roughness to read at).
// Output: per invocation, the k_hsh_max_count basis values (0 past order^2) then L_o (rgb) and one
// spare float.
#include "unit_dispatch.glsl"

layout(std430, binding = ICVK_BINDING_TEST_INPUT) readonly buffer In { vec4 data[]; };
layout(std430, binding = ICVK_BINDING_TEST_OUTPUT) writeonly buffer Out { float values[]; };

vec4 rc_bsdf_texel(uint index) { return data[index]; }
vec3 rc_record_mu(uint record, uint index) { return data[params.count + index].xyz; }
#include "shared/rc_bsdf.h"

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= params.count) return;
  uint order = params.param0;
  vec3 w = data[i].xyz;
  float h[k_hsh_max_count];
  hsh_eval(order, w, h);
  uint base = i * (k_hsh_max_count + 4u);
  for (uint j = 0u; j < k_hsh_max_count; ++j) values[base + j] = j < hsh_count(order) ? h[j] : 0.0f;

  RcBsdfTable t;
  t.base = params.count + k_hsh_max_count;
  t.order = order;
  t.cos_samples = params.param1;
  t.slices = uint(params.fparams.x);
  t.roughness_lo = params.fparams.y;
  t.roughness_hi = params.fparams.z;
  t.parts = k_rc_parts_plain;
  t.min_roughness = 0.0f;
  vec3 lo = rc_reflected(t, rc_plain_lobe(params.fparams.w), w, 0u);
  values[base + k_hsh_max_count] = lo.x;
  values[base + k_hsh_max_count + 1u] = lo.y;
  values[base + k_hsh_max_count + 2u] = lo.z;
  values[base + k_hsh_max_count + 3u] = 0.0f;
}
