// invocation.glsl: the flat index of this invocation in a 1D or 2D grid of 1D workgroups (the
// host spreads dispatches past the device's x limit of workgroups over y: CommandBatch::groups_2d_for).
// Include it after the kernel's `layout(local_size_x_id = ...) in;`: gl_WorkGroupSize read before
// that declaration is the default (1, 1, 1).
#ifndef ICVK_LIB_INVOCATION_GLSL
#define ICVK_LIB_INVOCATION_GLSL

uint flat_invocation_index() {
  return (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * gl_WorkGroupSize.x + gl_LocalInvocationID.x;
}

#endif
