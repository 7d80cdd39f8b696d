#version 460
// cache_sample: computes irradiance-cache records, one workgroup per record. Each lane traces
// every 64th stratum of the M x N hemisphere from the record's G-buffer point (shared/ic_gather.h)
// and keeps it in shared memory; then each lane adds the wall terms of its strata (the
// translational gradient needs the neighbours' radiance and distance), and lane 0 sums the
// lanes in order and finishes the record (shared/ic_gradients.h). With ICVK_SPEC_IC_HESSIAN the
// lanes also sum the hit-point mesh's edges (shared/ic_hessian_mesh.h) for the record's Hessian
// and triangle gradient; the record is then written raw and the host shapes its radii
// (shared/ic_hessian_record.h; cache_shape.comp).
// The level's records are [counters.level_first, + level_sites): one workgroup each, dispatched
// indirectly from the counts cache_scan wrote. sites[] says where (pixel) and, for the record
// budget's memo, whether to trace at all; the kernel writes back the rays it traced and that it
// finished. A set counters.cancel (the host's Ctrl-C or camera move) skips records not started.
#extension GL_GOOGLE_include_directive : require
#include "lib/cache_sample.glsl"
