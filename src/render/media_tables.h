// media_tables.h: the scene's media as the media kernels read them (shaders/shared/media.h): one
// GpuMedium per medium that scatters or absorbs, in table space, and the media data: each density
// grid's voxels followed by its bricks' majorant densities.
#pragma once
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"
#include "shared/types.h"
#include "render/cpu_shading.h"  // shared/media.h

namespace icvk {

// Voxels per brick side of the majorant grid: delta tracking samples tentative collisions at a
// brick's majorant, so a smaller brick follows the density more closely and walks more bricks.
inline constexpr uint32_t k_media_brick_voxels = k_grid_brick_voxels;
static_assert(k_max_grid_bricks_per_ray == gpu::k_max_bricks_per_ray, "the loader's brick bound is the kernels' walk");

// Appends the media of `scene` (table origin `origin`) to `media` and their grids to `data`.
void append_media_tables(const Scene& scene, const glm::dvec3& origin, std::vector<gpu::GpuMedium>& media,
                         std::vector<float>& data);

// The largest density the trilinear interpolation of `grid` reaches in each brick of
// `brick_voxels` voxels a side (cells [b B, (b + 1) B) of the voxel lattice): the maximum over the
// voxels whose centres a point of the brick interpolates, [b B - 1, (b + 1) B] per axis. x fastest.
std::vector<float> brick_majorants(const DensityGrid& grid, uint32_t brick_voxels, glm::uvec3& bricks);

}  // namespace icvk
