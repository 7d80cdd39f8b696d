// ic_switches.glsl: the cache switches as specialization constants. A cache kernel reads its
// push constants through ic_switched(pc, mask): the bits of `mask` (k_ic_*_switches in
// shared/ic_common.h) and the metric then come from the pipeline's constants, so the driver folds
// the branches they select (on lavapipe both sides of a run-time branch execute). The host makes
// the constants in one place, switch_constants (host/render/render_passes.cpp).
#ifndef ICVK_LIB_IC_SWITCHES_GLSL
#define ICVK_LIB_IC_SWITCHES_GLSL
#include "shared/layout.h"
#include "shared/types.h"

layout(constant_id = ICVK_SPEC_IC_FLAGS) const uint c_ic_flags = 0u;
layout(constant_id = ICVK_SPEC_IC_METRIC) const uint c_ic_metric = 0u;

IcPush ic_switched(IcPush p, uint mask) {
  p.flags = (p.flags & ~mask) | (c_ic_flags & mask);
  p.metric = c_ic_metric;
  return p;
}

#endif
