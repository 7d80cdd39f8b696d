// Common declarations of the unit-dispatch test kernels: the workgroup size comes from the host,
// the push constants are UnitDispatchParams, binding 1 is the output.
#extension GL_GOOGLE_include_directive : require
#include "shared/layout.h"
#include "shared/types.h"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
layout(push_constant) uniform Push { UnitDispatchParams params; };
