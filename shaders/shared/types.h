// types.h: every struct that crosses the CPU/GPU boundary (buffer elements and push-constant
// blocks), defined once from a field list (see ICVK_STRUCT in prelude.h).
//
// std430 rules kept by hand and checked twice (static_asserts in src/util/gpu_layout.cpp and the
// GPU layout probe): vec4/uvec4 fields sit at multiples of 16; a vec3 is always followed by a
// scalar; no mat3; every struct's size is a multiple of 16 so arrays of it have no tail padding.
//
// ICVK_ALL_STRUCTS lists every shared struct; adding a struct there puts it under the layout
// probe. Later issues add the scene, BVH, record and material structs here.
#ifndef ICVK_SHARED_TYPES_H
#define ICVK_SHARED_TYPES_H
#include "prelude.h"

ICVK_BEGIN

// Push constants of the unit-dispatch test kernels (shaders/tests/).
#define ICVK_FIELDS_UnitDispatchParams(F) \
  F(uint, count)                          \
  F(uint, seed)                           \
  F(uint, param0)                         \
  F(uint, param1)                         \
  F(vec4, fparams)
ICVK_STRUCT(UnitDispatchParams)

// One hemisphere sample as the sampling probe writes it: xyz direction, w density.
#define ICVK_FIELDS_DirectionSample(F) F(vec4, direction_pdf)
ICVK_STRUCT(DirectionSample)

// An orthonormal frame as the frame probe writes it (w components unused).
#define ICVK_FIELDS_FrameSample(F) \
  F(vec4, tangent)                 \
  F(vec4, bitangent)               \
  F(vec4, normal)
ICVK_STRUCT(FrameSample)

// A struct that exercises every std430 case the probe must see: scalars after a vec3, a vec2 at an
// 8-byte offset, integer vectors. It exists so that the probe machinery itself is tested.
#define ICVK_FIELDS_LayoutCanary(F) \
  F(vec3, v3)                       \
  F(float, after_v3)                \
  F(vec2, v2)                       \
  F(int, i)                         \
  F(uint, u)                        \
  F(ivec4, iv4)                     \
  F(uvec2, uv2)                     \
  F(vec2, v2b)
ICVK_STRUCT(LayoutCanary)

// A ray as the traversal test and benchmark kernels read it.
#define ICVK_FIELDS_RayDesc(F) \
  F(vec3, origin)              \
  F(float, tmin)               \
  F(vec3, dir)                 \
  F(float, tmax)
ICVK_STRUCT(RayDesc)

// A closest-hit result: distance, the triangle's index in the BVH leaf order (k_no_hit on a miss) and the
// barycentric weights of the triangle's second and third vertices.
#define ICVK_FIELDS_RayHit(F) \
  F(float, t)                 \
  F(uint, prim)               \
  F(float, b1)                \
  F(float, b2)
ICVK_STRUCT(RayHit)

// Per-frame constants every render pass reads (one uniform buffer): the camera, the image, the
// sky and the light list, and the path tracer's settings. Filled by src/render/frame_setup.cpp.
// surface_base is the shading-data texel of the triangles' UVs and tangents (shared/textures.h).
#define ICVK_FIELDS_FrameUniforms(F) \
  F(vec3, cam_position)              \
  F(float, cam_tan_half_fov)         \
  F(vec3, cam_forward)               \
  F(float, cam_aspect)               \
  F(vec3, cam_right)                 \
  F(float, cam_pixel_spread)         \
  F(vec3, cam_up)                    \
  F(uint, width)                     \
  F(vec3, sky_radiance)              \
  F(uint, height)                    \
  F(uint, seed)                      \
  F(uint, max_depth)                 \
  F(uint, rr_start_depth)            \
  F(uint, light_count)               \
  F(float, light_total_power)        \
  F(float, scene_radius)             \
  F(uint, pixel_centres)             \
  F(uint, surface_base)
ICVK_STRUCT(FrameUniforms)

// A material (shared/bsdf.h reads it): flags & k_material_type_mask is the lobe (k_material_*),
// roughness the glTF perceptual roughness (alpha = roughness^2), specular the lobe's F0 or ks,
// exponent Phong's n; texture_block the shading-data texel of its texture references
// (shared/textures.h; 0: none). The reserved vec4 holds the participating medium of a later issue.
#define ICVK_FIELDS_GpuMaterial(F) \
  F(vec3, albedo)                  \
  F(uint, flags)                   \
  F(vec3, emission)                \
  F(float, roughness)              \
  F(vec3, specular)                \
  F(float, metallic)               \
  F(float, specular_weight)        \
  F(float, exponent)               \
  F(uint, texture_block)           \
  F(uint, reserved1)               \
  F(vec4, medium_reserved)
ICVK_STRUCT(GpuMaterial)

// An emissive triangle of the light list, with its alias-table entry (Walker's alias method:
// slot i keeps its pick when a uniform 32-bit coin is below alias_threshold, else hands it to
// alias_index). select_pdf is the exact probability the table picks this light.
#define ICVK_FIELDS_GpuLight(F) \
  F(vec3, v0)                   \
  F(uint, alias_threshold)      \
  F(vec3, edge1)                \
  F(uint, alias_index)          \
  F(vec3, edge2)                \
  F(float, select_pdf)          \
  F(vec3, emission)             \
  F(float, area)
ICVK_STRUCT(GpuLight)

// A participating medium (shared/media.h): scattering and absorption coefficients per channel
// (per scene unit), the Henyey-Greenstein asymmetry g in (-1, 1), and where it is: k_medium_box
// (the axis-aligned box box_min..box_max, table space) or k_medium_everywhere. A heterogeneous
// medium scales them by a density grid that fills its box: grid_offset is the grid's first float
// in the media data (k_no_grid: homogeneous), grid_dims.xyz its voxels and .w the voxels per
// brick side, brick_dims.xyz its bricks and .w the offset of their majorant densities.
#define ICVK_FIELDS_GpuMedium(F) \
  F(vec3, sigma_s)               \
  F(float, g)                    \
  F(vec3, sigma_a)               \
  F(uint, bounds)                \
  F(vec3, box_min)               \
  F(uint, grid_offset)           \
  F(vec3, box_max)               \
  F(uint, reserved0)             \
  F(uvec4, grid_dims)            \
  F(uvec4, brick_dims)
ICVK_STRUCT(GpuMedium)

// Push constants of the sample passes: which sample of the progressive render this dispatch adds.
// invocation_first: the first (tiled) invocation of a dispatch that covers part of the image, so
// that the preview can cut a sample into slices that fit its frame budget; 0 for a whole image.
#define ICVK_FIELDS_SamplePush(F) \
  F(uint, sample_index)           \
  F(uint, samples_per_dispatch)   \
  F(uint, flags)                  \
  F(uint, invocation_first)
ICVK_STRUCT(SamplePush)
// SamplePush.flags of the direct pass: also path-trace, per pixel, the indirect light the
// non-Lambertian rest of the BSDF reflects, the part of a glossy surface the irradiance cache does
// not serve (shared/bsdf.h bsdf_lambert_part).
const uint k_sample_glossy_indirect = 1u;
// SamplePush.flags of the media path tracer (passes/pathtrace_media.comp) under --method ic: the
// camera ray's first flight only attenuates; the volumetric radiance cache adds the light it
// scatters (shared/volume_cache.h).
const uint k_sample_transmit_first = 2u;

// Push constants of the volumetric radiance cache (shared/volume_cache.h). The gather
// (passes/vc_gather.comp): invocation i gathers chunk i % chunks of site i / chunks, samples
// [chunk * chunk_samples, + chunk_samples) of nz * nphi strata; fd_step the central differences'
// step; stream_base the records' rng streams. The march (passes/vc_march.comp): the lookup grid
// (origin, cell size, dims over the records' spheres), march_step the largest step along a camera
// ray, subpixels^2 rays per pixel, fallback the in-scattered radiance where no record reaches.
// flags: k_vc_*; single_samples: the march's light samples per ray for direct single scattering.
#define ICVK_FIELDS_VcPush(F) \
  F(vec3, grid_origin)        \
  F(float, cell_size)         \
  F(uvec3, grid_dims)         \
  F(uint, reserved2)          \
  F(vec3, fallback)           \
  F(float, march_step)        \
  F(uint, chunks)             \
  F(uint, chunk_samples)      \
  F(uint, nz)                 \
  F(uint, nphi)               \
  F(float, fd_step)           \
  F(uint, stream_base)        \
  F(uint, subpixels)          \
  F(uint, site_count)         \
  F(uint, flags)              \
  F(uint, single_samples)     \
  F(uint, reserved0)          \
  F(uint, reserved1)
ICVK_STRUCT(VcPush)
// VcPush.flags: the records hold single scattering from the emissive triangles too; without it
// the march computes that part directly (single_samples equiangular light samples per ray).
const uint k_vc_single_in_records = 1u;

// An irradiance-cache record (Ward, Rubinstein, Clear 1988; gradients of Ward & Heckbert 1992):
// written by shaders/passes/cache_sample.comp, read by the splat. E is the irradiance the
// record caches (indirect only, or total when the cache holds direct light too); each gradient is
// one world-space vector per colour channel. Radii (world units) are the split-sphere R_i:
//   radius            R_i the weights use, after every fix-up (neighbour clamping included)
//   radius_unclamped  R_i after the gradient limit, before the min/max clamps: the value
//                     neighbour clamping works on (Krivanek et al. 2006)
//   radius_min/max    this record's clamp bounds (world and screen-space limits combined)
// pixel_width is the world size of one pixel at the record (primary ray cone), site the pixel the
// record was made at, level_flags the coarse-to-fine level (low 8 bits) and k_ic_record_* flags.
// Anisotropic (Hessian) records (shared/ic_hessian_record.h) are ellipses in the tangent plane:
//   axis_u            unit tangent of the minor axis (largest |eigenvalue| of the Hessian)
//   radius, radius_v  the semi-axes along axis_u and along v = normal x axis_u (radius <= radius_v);
//                     split-sphere records are circles, radius_v = radius
//   radius_v_unclamped radius_v before the clamps (radius_unclamped is that of radius)
//   hess_r/g/b        the irradiance Hessian per channel in the tangent plane, (uu, uv, vv) in the
//                     axes u, v: for second-order extrapolation (zero in split-sphere records)
//   lambda_u, lambda_v the eigenvalues of the relative Hessian the radii came from
// Leak control and the record's noise (issue #15):
//   horizon           eight half floats (packHalf2x16 pairs): per 45-degree sector of the tangent
//                     plane, from axis t of frame_from_normal(normal) towards b, the horizontal
//                     distance of the nearest low gather hit over harmonic_distance (65504: none);
//                     the splat gives the record no weight past it (shared/ic_horizon.h)
//   overhead          the same sectors' nearest hit of the other gather rays (over harmonic_distance):
//                     no weight in front of the record's plane past it
//   rel_error         the record's estimated relative standard error of E (luminance)
//   samples           gather samples traced (strata, plus the super-samples)
//   rays              rays those samples traced (paths, light samples)
//   supersampled      strata that got more than one sample
#define ICVK_FIELDS_IcRecord(F) \
  F(vec3, position)              \
  F(float, radius)               \
  F(vec3, normal)                \
  F(float, harmonic_distance)    \
  F(vec3, irradiance)            \
  F(float, min_distance)         \
  F(vec3, rot_grad_r)            \
  F(float, radius_unclamped)     \
  F(vec3, rot_grad_g)            \
  F(float, radius_min)           \
  F(vec3, rot_grad_b)            \
  F(float, radius_max)           \
  F(vec3, trans_grad_r)          \
  F(float, pixel_width)          \
  F(vec3, trans_grad_g)          \
  F(uint, site)                  \
  F(vec3, trans_grad_b)          \
  F(uint, level_flags)           \
  F(vec3, axis_u)                \
  F(float, radius_v)             \
  F(vec3, hess_r)                \
  F(float, lambda_u)             \
  F(vec3, hess_g)                \
  F(float, lambda_v)             \
  F(vec3, hess_b)                \
  F(float, radius_v_unclamped)   \
  F(uvec4, horizon)              \
  F(uvec4, overhead)             \
  F(float, rel_error)            \
  F(uint, samples)               \
  F(uint, rays)                  \
  F(uint, supersampled)
ICVK_STRUCT(IcRecord)

// Push constants of the cache kernels (cache_sample, cache_shape, cache_splat, cache_resolve).
// dispatch_first: where a dispatch cut into slices (the preview's frame budget) starts: the record
// kernel's first workgroup within the level, the splat's first tiled invocation; 0 when uncut.
// record_error, record_budget: the record kernel's adaptive super-sampling (shared/ic_refine.h;
// 0: off), the target relative error and the most gather samples per stratum on average.
#define ICVK_FIELDS_IcPush(F) \
  F(uint, dispatch_first)     \
  F(float, record_error)      \
  F(uint, strata_m)           \
  F(uint, strata_n)           \
  F(uint, flags)              \
  F(uint, metric)             \
  F(uint, tiles_x)            \
  F(uint, level)              \
  F(float, accuracy)          \
  F(float, world_min_radius)  \
  F(float, world_max_radius)  \
  F(float, min_px)            \
  F(float, max_px)            \
  F(float, cos_normal_limit)  \
  F(float, direct_scale)      \
  F(uint, bounces)            \
  F(float, error)             \
  F(float, far_distance)      \
  F(float, max_aspect)        \
  F(uint, hessian)            \
  F(float, record_budget)     \
  F(uint, reserved2)          \
  F(uint, reserved3)          \
  F(uint, reserved4)          \
  F(vec4, fallback)
ICVK_STRUCT(IcPush)

// The cache build's counters, one struct on the GPU that the level's kernels update in order
// (host/ic/cache_builder.cpp): the select scan writes the level's counts and the record kernel's
// indirect dispatch, the binning writes the tile lists' size. The host reads it once per level.
//   records           records in the cache, every level so far (the next level's first index)
//   raw               raw Hessian records kept for the budget search (its per-pixel memo)
//   level_first       this level's first record; level_raw_first the memo's first new slot
//   level_sites       this level's sites, i.e. its new records (after the capacity cut)
//   level_candidates  surface pixels on this level's grid
//   level_selected    sites before the capacity cut
//   limit_reached     1 once a level was cut by the capacity
//   sample_groups     the record kernel's indirect dispatch (x, y, z; w unused)
//   entries           tile-list entries the binning needs
//   entries_capacity  entries the tile-list buffer holds (the binning writes no further)
//   done              records finished by the record kernel (the host polls it for progress)
//   cancel            set by the host: records not yet started are skipped
//   raw_overflow      1 when the memo's store was full (the host then fails with a clear error)
#define ICVK_FIELDS_IcCounters(F) \
  F(uint, records)                 \
  F(uint, raw)                     \
  F(uint, level_first)             \
  F(uint, level_raw_first)         \
  F(uint, level_sites)             \
  F(uint, level_candidates)        \
  F(uint, level_selected)          \
  F(uint, limit_reached)           \
  F(uvec4, sample_groups)          \
  F(uint, entries)                 \
  F(uint, entries_capacity)        \
  F(uint, done)                    \
  F(uint, cancel)                  \
  F(uint, raw_overflow)            \
  F(uint, reserved0)               \
  F(uint, reserved1)               \
  F(uint, reserved2)
ICVK_STRUCT(IcCounters)

// Push constants of the build-step kernels (cache_select, cache_scan, cache_bin):
//   spacing, offset   the level's site grid: pixels offset + k spacing in x and y
//   grid_x, grid_count its columns and its points
//   threshold         a grid point becomes a site below this coverage (weight sum)
//   capacity          records the cache holds; raw_capacity the memo's store
//   groups            workgroups of the select pass (entries of the group-count scan)
//   max_groups_x      the device's workgroup limit in x (the record kernel's 2D dispatch)
//   tiles_x, tiles_y  the splat's screen tiles; accuracy Ward's a (the footprints' scale)
#define ICVK_FIELDS_IcStepPush(F) \
  F(uint, spacing)                 \
  F(uint, offset)                  \
  F(uint, grid_x)                  \
  F(uint, grid_count)              \
  F(float, threshold)              \
  F(uint, capacity)                \
  F(uint, raw_capacity)            \
  F(uint, groups)                  \
  F(uint, max_groups_x)            \
  F(uint, tiles_x)                 \
  F(uint, tiles_y)                 \
  F(float, accuracy)
ICVK_STRUCT(IcStepPush)

ICVK_END

// X(Name, index, is_push_constant) for every shared struct. index counts up from 0 in order: the
// layout probe binds struct `index` at binding index + 1 (tests/core/layout_test.cpp checks it).
#define ICVK_ALL_STRUCTS(X)        \
  X(UnitDispatchParams, 0, 1)      \
  X(DirectionSample, 1, 0)         \
  X(FrameSample, 2, 0)             \
  X(LayoutCanary, 3, 0)            \
  X(RayDesc, 4, 0)                 \
  X(RayHit, 5, 0)                  \
  X(FrameUniforms, 6, 0)           \
  X(GpuMaterial, 7, 0)             \
  X(GpuLight, 8, 0)                \
  X(SamplePush, 9, 0)             \
  X(IcRecord, 10, 0)               \
  X(IcPush, 11, 0)                 \
  X(IcCounters, 12, 0)             \
  X(IcStepPush, 13, 0)            \
  X(GpuMedium, 14, 0)              \
  X(VcPush, 15, 0)

#endif
