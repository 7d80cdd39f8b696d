#version 460
// Writes each invocation's flat index (lib/invocation.glsl) to out[index]: checks that 2D grids of
// workgroups (CommandBatch::groups_2d_for) cover every index exactly once.
#include "unit_dispatch.glsl"
#include "lib/invocation.glsl"

layout(std430, binding = 1) buffer Out { uint values[]; };

void main() {
  uint i = flat_invocation_index();
  if (i >= params.count) return;
  atomicAdd(values[i], i + 1u);
}
