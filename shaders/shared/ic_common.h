// ic_common.h: the switches and constants of the irradiance cache, shared by the kernels
// (shaders/passes/cache_*.comp), the host's cache build (host/ic/) and the CPU reference (src/ic/).
#ifndef ICVK_SHARED_IC_COMMON_H
#define ICVK_SHARED_IC_COMMON_H
#include "prelude.h"

ICVK_BEGIN

// Error metrics (IcPush::metric).
const uint k_ic_metric_ward = 0u;  // split sphere, w = 1/eps - 1/a (Ward 1988; Krivanek & Gautron 2009)
const uint k_ic_metric_tl = 1u;    // Tabellion & Lamorlette 2004, w = 1 - max(eps_p, eps_n)
const uint k_ic_metric_hessian = 2u;  // Hessian radii, elliptical tent weights (Schwarzhaupt et al. 2012)

// IcPush::hessian, and the record kernel's ICVK_SPEC_IC_HESSIAN: which Hessian sizes the records
// (shared/ic_hessian_mesh.h). 0 (none) for the split-sphere metrics without triangle gradients.
const uint k_ic_hessian_none = 0u;
const uint k_ic_hessian_occlusion = 1u;    // triangles of adjacent hit points, farthest-vertex radiance
const uint k_ic_hessian_radiometric = 2u;  // every stratum its own patch, occlusion-unaware (Jarosz 2012)
const uint k_ic_hessian_geometric = 3u;    // the same patches at unit radiance

// IcPush::flags: each fix-up of REFERENCE.md a.3/a.4 can be switched off on its own.
const uint k_ic_gradients = 1u;         // extrapolate with the rotational and translational gradients
const uint k_ic_behind_test = 2u;       // reject records in front of the query (Ward 1988)
const uint k_ic_normal_limit = 4u;      // reject records whose normal differs by more than the limit
const uint k_ic_gradient_limit = 8u;    // R_i <= E_i / |grad_t E_i| per channel (Krivanek et al. 2006)
const uint k_ic_gradient_cap = 16u;     // first-order change over the footprint a R_i at most E_i
const uint k_ic_world_clamp = 32u;      // R_i within world-space [min, max] relative to scene size
const uint k_ic_screen_clamp = 64u;     // footprint a R_i within [min_px, max_px] pixels (ray cone)
const uint k_ic_neighbor_clamp = 128u;  // R_i <= R_j + |x_i - x_j| (host, src/ic/cache_build_steps.cpp)
const uint k_ic_cache_direct = 256u;    // records hold total irradiance (no per-pixel direct pass)
const uint k_ic_second_order = 512u;    // extrapolate with the Hessian too (Jarosz et al. 2012)
const uint k_ic_triangle_gradient = 1024u;  // translational gradient from the hit-point triangles, not W&H
const uint k_ic_leak_control = 2048u;   // no weight behind an obstacle the record's low rays hit (ic_horizon.h)
const uint k_ic_light_strata = 4096u;   // the gather's first light samples stratified across the strata (ic_gather.h)

// The switches each cache kernel is specialized with (ICVK_SPEC_IC_FLAGS: host/render/render_passes.cpp
// switch_constants, shaders/lib/ic_switches.glsl): those it branches on per pixel or per sample.
// A kernel's other bits stay push constants, so a switch a kernel never reads makes no pipeline of it.
const uint k_ic_splat_switches =
    k_ic_gradients | k_ic_behind_test | k_ic_normal_limit | k_ic_second_order | k_ic_leak_control;
const uint k_ic_record_switches = k_ic_gradient_limit | k_ic_gradient_cap | k_ic_world_clamp | k_ic_screen_clamp |
                                  k_ic_cache_direct | k_ic_triangle_gradient | k_ic_light_strata;
const uint k_ic_shape_switches = k_ic_gradient_limit | k_ic_gradient_cap | k_ic_world_clamp | k_ic_screen_clamp;
const uint k_ic_resolve_switches = k_ic_cache_direct;

// The sites buffer's fourth word: what the record kernel does at a site, and did.
const uint k_ic_site_trace = 1u;  // trace the hemisphere (else the memo holds its raw record)
const uint k_ic_site_made = 2u;   // the record kernel finished the record (a cancel skips the rest)

// cache_select's bits per grid point.
const uint k_ic_select_candidate = 1u;  // a surface that reflects light
const uint k_ic_select_site = 2u;       // ... below the coverage threshold and not yet a site
const uint k_ic_select_trace = 4u;      // ... whose raw record is not in the memo

// IcRecord::level_flags: the level in the low 8 bits, and what the fix-ups did to the record.
const uint k_ic_level_mask = 255u;
const uint k_ic_record_gradient_limited = 256u;  // the gradient limit shortened R
const uint k_ic_record_gradient_capped = 512u;   // the translational gradient was scaled down
const uint k_ic_record_min_clamped = 1024u;      // R raised to its minimum
const uint k_ic_record_max_clamped = 2048u;      // R lowered to its maximum
const uint k_ic_record_neighbor_clamped = 4096u; // neighbour clamping shortened R
const uint k_ic_record_aspect_clamped = 8192u;   // the major radius was cut to max_aspect times the minor
const uint k_ic_record_geometric = 16384u;       // radii from the geometric Hessian (--hessian geometric, or a black hemisphere)

// Gather rays whose direction is more than 10 degrees above the horizon (cos theta > 0.173) give
// the record's minimum distance (Mitsuba irrcache.cpp: grazing hits say little about the scale of
// the surroundings).
const float k_ic_min_distance_cos = 0.173648f;

// T&L's normal term: sqrt(1 - n.n_i) / sqrt(1 - cos 10 deg).
const float k_ic_tl_normal_scale = 0.1232568f;

// The behind test accepts (x - x_i).(n + n_i)/2 down to -tolerance (ic_behind_tolerance), so that
// points on the record's own plane, off by rounding, are never rejected: k_ic_behind_tolerance a R_i,
// but at most k_ic_behind_pixels of the record's pixel width. Over a curved surface the mean normal
// keeps the offset near 0 (a sphere's chord is exactly perpendicular to it), so the tolerance need
// only cover rounding; a R_i alone let a lamp's records, 0.7 world units across, reach the ceiling
// 1 cm behind them (docs/irradiance-cache.md, leak control).
const float k_ic_behind_tolerance = 0.05f;
const float k_ic_behind_pixels = 0.25f;

// Extrapolated irradiance stays within [0.05, 20] times the record's own (Radiance ambient.c).
const float k_ic_extrapolation_min = 0.05f;
const float k_ic_extrapolation_max = 20.0f;

// The hit distance of a stratum that holds no sample (its direction was below the geometric surface).
const float k_ic_no_sample = -1.0f;

// Radii never fall below this (world units): a zero radius would make the weights 0/0.
const float k_ic_min_radius = 1e-20f;

// Screen tiles the splat bins records into (pixels per side): one splat workgroup's 8 x 8 pixels
// (shared/pixel_tiles.h). On the Cornell box at 512^2 they made the coverage and splat passes
// 25 % and 17 % faster than 16 x 16 tiles for twice the binning's 20 ms, the same image bits.
const uint k_ic_tile_size = 8u;

// Largest M x N stratification a record kernel holds in shared memory (vec4 per stratum, 25.6 KB
// of lavapipe's 32 KB; Vulkan guarantees only 16 KB, so devices with less get a clear error).
const uint k_ic_max_strata = 1600u;

// Lanes of the record kernel: one workgroup per record, each lane traces every 64th stratum.
const uint k_ic_record_lanes = 64u;

// Whether the record kernel super-samples (shared/ic_refine.h; its ICVK_SPEC_IC_REFINE).
INLINE bool ic_refines(float record_error, float record_budget) { return record_error > 0.0f && record_budget > 1.0f; }

// Rec. 709 luminance: what the record's noise and the relative Hessian are measured in.
INLINE float ic_luminance(vec3 l) { return 0.2126f * l.x + 0.7152f * l.y + 0.0722f * l.z; }

// A surface whose albedo is 0 (or less) in every channel reflects nothing: it never gets a record,
// and the irradiance there is never used (nor counted as a surface pixel).
INLINE bool reflects_nothing(vec3 albedo) { return albedo.x <= 0.0f && albedo.y <= 0.0f && albedo.z <= 0.0f; }

// The smallest cos theta the rotational term divides by in an m-ring stratification: that of
// the middle of the top ring. tan theta is unbounded in the top ring, where cos^2 theta is uniform
// on (0, 1/m), so its variance is infinite; clamping there changes only the lower half of one ring
// (tests/core/ic_gradient_test.cpp still sees the estimate converge to the analytic gradient).
INLINE float ic_rotation_min_cos(uint m) { return sqrt(0.5f / float(m)); }

ICVK_END
#endif
