// vdb_reader.h: a heterogeneous medium's density from an OpenVDB file (Debian's libopenvdb-dev):
// one float grid, read densely over its active voxels' bounding box. Internal to src/scene; the
// only file that includes OpenVDB.
#pragma once
#include <filesystem>
#include <string>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace icvk {

struct VdbDensity {
  DensityGrid grid;
  glm::vec3 world_min{0.0f}, world_max{0.0f};  // the voxels' extent in the grid's own world space
};

// Reads float grid `grid_name` of `path`, each value times `scale`. The grid's transform must be
// an axis-aligned scale and translation. Every problem is an InputError that starts with
// `display` ("scene.json: media[0].density.file: cloud.vdb"): not a VDB file, no such grid (the
// message lists the grids there are), not a float grid, no active voxels, a rotated or sheared
// transform, more than k_max_grid_voxels voxels, a negative or non-finite value (with its voxel).
VdbDensity read_vdb_density(const std::filesystem::path& path, const std::string& display, const std::string& grid_name,
                            float scale);

}  // namespace icvk
