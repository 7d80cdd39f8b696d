#include "scene/vdb_reader.h"

#include <cmath>
#include <mutex>

#include <openvdb/openvdb.h>

#include "scene/scene_loader.h"

namespace icvk {

VdbDensity read_vdb_density(const std::filesystem::path& path, const std::string& display, const std::string& grid_name,
                            float scale) {
  static std::once_flag initialized;
  std::call_once(initialized, [] { openvdb::initialize(); });
  const auto fail = [&](const std::string& problem) { throw InputError(display + ": " + problem); };
  openvdb::FloatGrid::Ptr grid;
  try {
    openvdb::io::File file(path.string());
    file.open(false);  // no delayed loading: the file is read now, while we can say what is wrong
    if (!file.hasGrid(grid_name)) {
      std::string names;
      for (auto it = file.beginName(); it != file.endName(); ++it) names += (names.empty() ? "" : ", ") + it.gridName();
      fail("no grid named '" + grid_name + "' (" + (names.empty() ? std::string("it has no grids") : "grids: " + names) + ")");
    }
    const openvdb::GridBase::Ptr base = file.readGrid(grid_name);
    file.close();
    if (!base->isType<openvdb::FloatGrid>())
      fail("grid '" + grid_name + "' holds " + base->valueType() + " values; a density grid holds float");
    grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  } catch (const openvdb::Exception& e) {
    fail(std::string("not a readable OpenVDB file (") + e.what() + ")");
  }

  const openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
  if (box.empty()) fail("grid '" + grid_name + "' has no active voxels");
  const openvdb::Coord dim = box.dim();
  const uint64_t voxels = uint64_t(dim.x()) * uint64_t(dim.y()) * uint64_t(dim.z());
  if (voxels > k_max_grid_voxels) {
    fail("grid '" + grid_name + "' spans " + std::to_string(dim.x()) + "x" + std::to_string(dim.y()) + "x" +
         std::to_string(dim.z()) + " voxels, more than the " + std::to_string(k_max_grid_voxels) + " icvk holds densely");
  }
  // Axis-aligned scale and translation only: each index axis must map onto the same world axis.
  const openvdb::math::Transform& xf = grid->transform();
  const openvdb::Vec3d origin = xf.indexToWorld(openvdb::Vec3d(0.0));
  for (int a = 0; a < 3; ++a) {
    openvdb::Vec3d unit(0.0);
    unit[a] = 1.0;
    const openvdb::Vec3d axis = xf.indexToWorld(unit) - origin;
    for (int b = 0; b < 3; ++b) {
      if (b != a && std::abs(axis[b]) > 1e-6 * std::abs(axis[a]))
        fail("grid '" + grid_name + "' has a rotated or sheared transform; icvk reads axis-aligned grids only");
    }
    if (!(axis[a] > 0.0)) fail("grid '" + grid_name + "' has a mirrored or degenerate transform");
  }

  VdbDensity out;
  out.grid.source = path.filename().string() + "#" + grid_name;
  out.grid.dims = glm::uvec3(uint32_t(dim.x()), uint32_t(dim.y()), uint32_t(dim.z()));
  out.grid.values.resize(voxels);
  const openvdb::FloatGrid::ConstAccessor access = grid->getConstAccessor();
  size_t i = 0;
  for (int z = box.min().z(); z <= box.max().z(); ++z) {
    for (int y = box.min().y(); y <= box.max().y(); ++y) {
      for (int x = box.min().x(); x <= box.max().x(); ++x, ++i) {
        const float v = access.getValue(openvdb::Coord(x, y, z)) * scale;
        if (!std::isfinite(v) || v < 0.0f) {
          fail("grid '" + grid_name + "' voxel (" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) +
               ") has density " + std::to_string(v) + " (after scale); densities must be finite and >= 0");
        }
        out.grid.values[i] = v;
        out.grid.max_value = std::max(out.grid.max_value, v);
      }
    }
  }
  // A voxel covers its centre +- half a voxel.
  const openvdb::Vec3d lo = xf.indexToWorld(box.min().asVec3d() - openvdb::Vec3d(0.5));
  const openvdb::Vec3d hi = xf.indexToWorld(box.max().asVec3d() + openvdb::Vec3d(0.5));
  out.world_min = glm::vec3(float(lo.x()), float(lo.y()), float(lo.z()));
  out.world_max = glm::vec3(float(hi.x()), float(hi.y()), float(hi.z()));
  return out;
}

}  // namespace icvk
