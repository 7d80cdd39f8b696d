#version 460
// rc_sample: computes radiance-cache records, one workgroup per record (glossy scenes only;
// host/ic/record_kind.h). A radiance record is an irradiance record (cache_sample.comp, the same
// gather, the same sums, the same radii) and, from the same strata while they are in shared
// memory, order^2 hemispherical-harmonic coefficients of L cos theta with their translational and
// rotational gradients (shared/rc_record.h), a lane per coefficient, written beside the record at
// ICVK_BINDING_RC_COEFFICIENTS. The order (ICVK_SPEC_RC_ORDER) is the scene's largest
// (host/ic/radiance_tables.h).
#extension GL_GOOGLE_include_directive : require
#define ICVK_RC_RECORDS 1
#include "lib/cache_sample.glsl"
