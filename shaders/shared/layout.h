// layout.h: specialization-constant ids, descriptor bindings and workgroup sizes shared by the
// host and the kernels. Kernels never hard-code their workgroup size: it is specialization
// constant ICVK_SPEC_LOCAL_SIZE_X, set by the host when the pipeline is created.
#ifndef ICVK_SHARED_LAYOUT_H
#define ICVK_SHARED_LAYOUT_H

// Specialization constant ids (0..15 are reserved for the framework).
#define ICVK_SPEC_LOCAL_SIZE_X 0

// Kernels that trace rays: spec constant 1 selects closest-hit (0) or any-hit (1) queries where a
// kernel offers both.
#define ICVK_SPEC_TRACE_ANY_HIT 1

// Scene bindings shared by every kernel that traces rays (shaders/lib/scene_bvh.glsl).
#define ICVK_BINDING_BVH_NODES 0
#define ICVK_BINDING_BVH_TRIANGLES 1
// Scene shading data (shaders/lib/scene_shading.glsl).
// Shading data, one texel buffer (render/scene_tables.h): shading normals, and with textures the
// triangles' UVs and tangents, the textures and the materials' texture references.
#define ICVK_BINDING_SHADING_NORMALS 2
#define ICVK_BINDING_MATERIALS 3
#define ICVK_BINDING_LIGHTS 4
#define ICVK_BINDING_FRAME 5
// Pass-specific bindings start here.
#define ICVK_BINDING_PASS0 6
// The ray-tracing test and benchmark kernel (shaders/passes/trace_rays.comp) reads only the BVH:
// its rays and hits follow it directly, so it binds four buffers.
#define ICVK_BINDING_TRACE_RAYS 2
#define ICVK_BINDING_TRACE_HITS 3
// G-buffer (written by primary.comp, read by later passes) and accumulation buffers.
#define ICVK_BINDING_GBUFFER_POSITION ICVK_BINDING_PASS0
#define ICVK_BINDING_GBUFFER_NORMAL (ICVK_BINDING_PASS0 + 1)
#define ICVK_BINDING_GBUFFER_GEOMETRY (ICVK_BINDING_PASS0 + 2)
#define ICVK_BINDING_GBUFFER_ALBEDO (ICVK_BINDING_PASS0 + 3)
// vec4 per pixel: the surface's UV (xy), for the passes that shade the G-buffer's surface again
// (written and read only in scenes with textures).
#define ICVK_BINDING_GBUFFER_SURFACE (ICVK_BINDING_PASS0 + 4)
#define ICVK_BINDING_ACCUM_COLOR (ICVK_BINDING_PASS0 + 5)
#define ICVK_BINDING_ACCUM_DIRECT (ICVK_BINDING_PASS0 + 6)
// Scenes with participating media (passes/pathtrace_media.comp): the media (GpuMedium[]) and the
// volume AOV's running sums (vec4 per pixel).
#define ICVK_BINDING_MEDIA (ICVK_BINDING_PASS0 + 7)
#define ICVK_BINDING_ACCUM_VOLUME (ICVK_BINDING_PASS0 + 8)
#define ICVK_BINDING_MEDIA_DATA (ICVK_BINDING_PASS0 + 9)  // float[]: density grids and brick majorants
// The volumetric radiance cache's kernels (passes/vc_gather.comp, vc_march.comp) bind those and:
#define ICVK_BINDING_VC_SITES (ICVK_BINDING_PASS0 + 10)    // vec4 per new record: position, medium (bits)
#define ICVK_BINDING_VC_SUMS (ICVK_BINDING_PASS0 + 11)     // float: k_vc_sum_floats per gather invocation;
                                                           // the march: uint rays per pixel
#define ICVK_BINDING_VC_RECORDS (ICVK_BINDING_PASS0 + 12)  // float: k_vc_record_floats per record
#define ICVK_BINDING_VC_CELLS (ICVK_BINDING_PASS0 + 13)    // uint per lookup cell + 1: CSR offsets
#define ICVK_BINDING_VC_ENTRIES (ICVK_BINDING_PASS0 + 14)  // uint record indices
#define ICVK_BINDING_VC_VOLUME (ICVK_BINDING_PASS0 + 15)   // vec4 per pixel: light scattered (xyz), missed steps (w)

// The irradiance-cache kernels (cache_sample, cache_splat, cache_resolve) bind the render bindings
// 0..10 (scene and G-buffer) and these; each reads or writes the ones it needs.
#define ICVK_BINDING_IC_SITES (ICVK_BINDING_PASS0 + 5)        // uvec4 per record: site pixel, raw index, rays, k_ic_site_*
#define ICVK_BINDING_IC_RECORDS (ICVK_BINDING_PASS0 + 6)      // IcRecord[]
#define ICVK_BINDING_IC_TILE_RANGES (ICVK_BINDING_PASS0 + 7)  // uint per tile + 1: CSR offsets
#define ICVK_BINDING_IC_TILE_ENTRIES (ICVK_BINDING_PASS0 + 8) // uint record indices
#define ICVK_BINDING_IC_RESULT (ICVK_BINDING_PASS0 + 9)       // vec4 per pixel: E (xyz), sum of weights (w)
#define ICVK_BINDING_IC_DIRECT (ICVK_BINDING_PASS0 + 10)       // vec4 per pixel: direct-pass colour sums
#define ICVK_BINDING_IC_IMAGE (ICVK_BINDING_PASS0 + 11)       // vec4 per pixel: the resolved image
// The GPU-resident level loop (cache_select, cache_scan, cache_bin, cache_shape).
#define ICVK_BINDING_IC_COUNTERS (ICVK_BINDING_PASS0 + 12)    // IcCounters
#define ICVK_BINDING_IC_TAKEN (ICVK_BINDING_PASS0 + 13)       // uint per pixel: 1 once a site in this build
#define ICVK_BINDING_IC_MEMO (ICVK_BINDING_PASS0 + 14)        // uint per pixel: raw index + 1 (budget search)
#define ICVK_BINDING_IC_SELECT (ICVK_BINDING_PASS0 + 15)      // uint per grid point: k_ic_select_* bits
#define ICVK_BINDING_IC_GROUPS (ICVK_BINDING_PASS0 + 16)      // uvec4 per select workgroup: counts, then offsets
#define ICVK_BINDING_IC_RAW (ICVK_BINDING_PASS0 + 17)         // IcRecord[]: raw Hessian records (budget search)
#define ICVK_BINDING_IC_TILE_RECTS (ICVK_BINDING_PASS0 + 18)  // uvec4 per record: its tile rectangle
#define ICVK_BINDING_IC_TILE_CURSOR (ICVK_BINDING_PASS0 + 19) // uint per tile: entry counts, then fill cursors
#define ICVK_IC_BINDING_COUNT (ICVK_BINDING_PASS0 + 20)
// Radiance records (glossy scenes only: the radiance kind's kernels bind these too, record_kind.h).
#define ICVK_BINDING_RC_COEFFICIENTS (ICVK_BINDING_PASS0 + 20) // float per record, coefficient, k_rc_coefficient_floats
#define ICVK_BINDING_RC_MATERIALS (ICVK_BINDING_PASS0 + 21)    // RcBsdfTable per material (order 0: not cached)
#define ICVK_BINDING_RC_TEXELS (ICVK_BINDING_PASS0 + 22)       // vec4: the BSDF tables' texels
#define ICVK_BINDING_RC_TILTS (ICVK_BINDING_PASS0 + 23)        // RcTiltTable, then the tilt matrices' floats
#define ICVK_BINDING_RC_RESULT (ICVK_BINDING_PASS0 + 24)       // vec4 per pixel: reflected L_o (xyz), weight sum (w)
#define ICVK_RC_BINDING_COUNT (ICVK_BINDING_PASS0 + 25)

// Specialization constants of the render passes: the scene's features (SceneFeatures), so code a
// scene does not need is folded away when the pipeline is created.
#define ICVK_SPEC_HAS_SKY 2
#define ICVK_SPEC_HAS_LIGHTS 3
#define ICVK_SPEC_HAS_NORMALS 4
// The glossy lobes (k_feature_conductor/plastic/phong); ids after the cache's.
#define ICVK_SPEC_HAS_CONDUCTOR 11
#define ICVK_SPEC_HAS_PLASTIC 12
#define ICVK_SPEC_HAS_PHONG 13
// Textures (UVs, base colour, metallic-roughness, emissive) and normal maps (tangents).
#define ICVK_SPEC_HAS_TEXTURES 14
#define ICVK_SPEC_HAS_NORMAL_MAPS 15
// cache_splat.comp: 0 sums weights only (coverage), 1 interpolates irradiance too.
#define ICVK_SPEC_IC_SPLAT_VALUE 5
// cache_sample.comp: which Hessian mesh the records sum (k_ic_hessian_*; 0: none, so the
// split-sphere kernel carries no Hessian code).
#define ICVK_SPEC_IC_HESSIAN 6
// The cache switches a kernel folds (host/render/render_passes.cpp switch_constants): the k_ic_*
// flags within that kernel's mask, and the metric (k_ic_metric_*).
#define ICVK_SPEC_IC_FLAGS 7
#define ICVK_SPEC_IC_METRIC 8
// The build-step kernels' mode (cache_select: count or scatter; cache_scan: sites or tiles;
// cache_bin: count, fill or sort).
#define ICVK_SPEC_IC_STEP 9
// cache_sample / cache_shape: 1 when raw Hessian records go to the budget search's memo store.
#define ICVK_SPEC_IC_MEMO 10
// rc_sample / rc_splat: the radiance records' order (order^2 coefficients per record).
#define ICVK_SPEC_RC_ORDER 16
// rc_splat: --rc-min-view-cos, the float's bits (shared/rc_layout.h rc_serves_view)
#define ICVK_SPEC_RC_MIN_VIEW_COS 17
// Media kernels: some medium has a density grid (else the grid lookups fold away).
#define ICVK_SPEC_HAS_MEDIA_GRID 18
// cache_sample / rc_sample: the gather's adaptive super-sampling (shared/ic_refine.h) is built in.
#define ICVK_SPEC_IC_REFINE 19

// Default 1D workgroup size the host specializes kernels with.
#define ICVK_DEFAULT_LOCAL_SIZE_X 64

// Unit-dispatch test kernels (shaders/tests/): binding 0 is the input, binding 1 the output.
#define ICVK_BINDING_TEST_INPUT 0
#define ICVK_BINDING_TEST_OUTPUT 1

#endif
