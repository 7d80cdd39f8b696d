#include "scene/media_reader.h"

#include <algorithm>
#include <limits>
#include <string>

#include "scene/vdb_reader.h"
#include "util/paths.h"

namespace icvk {
namespace {

constexpr float k_infinity = std::numeric_limits<float>::infinity();

// Two media share a region of positive volume (boxes that only touch do not).
bool overlap(const Medium& a, const Medium& b) {
  if (a.bounds == MediumBounds::everywhere || b.bounds == MediumBounds::everywhere) return true;
  for (int k = 0; k < 3; ++k)
    if (!(a.box_min[k] < b.box_max[k] && b.box_min[k] < a.box_max[k])) return false;
  return true;
}

// "density": {"file": "cloud.vdb", "grid": "density", "scale": 1}.
DensityGrid read_density(const JsonValue& value, const std::filesystem::path& json_dir, glm::vec3& world_min,
                         glm::vec3& world_max) {
  const JsonObject d = value.object({"file", "grid", "scale"});
  const JsonValue file = d.at("file");
  const std::string name = file.string();
  if (name.empty()) file.fail("empty file name");
  const std::filesystem::path resolved = json_dir / name;
  if (!is_file(resolved)) {
    file.fail("cannot open '" + name + "' (resolved to " +
              std::filesystem::absolute(resolved).lexically_normal().string() + ")");
  }
  const std::string grid = d.find("grid") ? d.at("grid").string() : std::string("density");
  const float scale = d.find("scale") ? d.at("scale").number_in(0.0, 1e12, true) : 1.0f;
  VdbDensity v = read_vdb_density(resolved, file.file() + ": " + file.path() + ": " + name, grid, scale);
  world_min = v.world_min;
  world_max = v.world_max;
  return std::move(v.grid);
}

Medium read_medium(const JsonValue& value, size_t index, const std::filesystem::path& json_dir) {
  if (value.raw().is_object() && value.raw().contains("mesh")) {
    JsonValue(value.raw()["mesh"], json_child_path(value.path(), "mesh"), value.file())
        .fail("not supported yet: media bounded by a mesh; give the medium a \"box\", or none to fill the scene");
  }
  const JsonObject o = value.object({"name", "sigma_s", "sigma_a", "g", "box", "density"});
  Medium m;
  m.name = "media[" + std::to_string(index) + "]";
  if (const auto n = o.find("name")) m.name = n->string();
  if (const auto v = o.find("sigma_s")) m.sigma_s = v->color(0.0f, k_infinity);
  if (const auto v = o.find("sigma_a")) m.sigma_a = v->color(0.0f, k_infinity);
  if (!o.find("sigma_s") && !o.find("sigma_a")) value.fail("a medium needs 'sigma_s' or 'sigma_a' (1 / scene unit)");
  // |g| up to 0.999: nearer 1 the lobe is a spike that float can neither evaluate nor sample.
  if (const auto v = o.find("g")) m.g = v->number_in(-0.999, 0.999);
  if (const auto b = o.find("box")) {
    const JsonObject box = b->object({"min", "max"});
    m.bounds = MediumBounds::box;
    m.box_min = box.at("min").vec3();
    const JsonValue max_value = box.at("max");
    m.box_max = max_value.vec3();
    const glm::vec3 lo = m.box_min, hi = m.box_max;
    if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z)) max_value.fail("must exceed 'min' in every axis");
  }
  // A grid fills its medium's box: the one given, else the grid's own extent.
  if (const auto d = o.find("density")) {
    glm::vec3 lo, hi;
    m.density = read_density(*d, json_dir, lo, hi);
    if (m.bounds != MediumBounds::box) {
      if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z)) d->fail("the grid's extent is too small to represent in float");
      m.bounds = MediumBounds::box;
      m.box_min = lo;
      m.box_max = hi;
    }
    // A ray crosses at most bx + by + bz bricks: the kernels' walk must never stop short.
    const glm::uvec3 bricks = (m.density.dims + glm::uvec3(k_grid_brick_voxels - 1)) / k_grid_brick_voxels;
    if (bricks.x + bricks.y + bricks.z > k_max_grid_bricks_per_ray) {
      d->fail("the grid is " + std::to_string(m.density.dims.x) + "x" + std::to_string(m.density.dims.y) + "x" +
              std::to_string(m.density.dims.z) + " voxels: a ray could cross " +
              std::to_string(bricks.x + bricks.y + bricks.z) + " of its " + std::to_string(k_grid_brick_voxels) +
              "^3-voxel bricks, more than the " + std::to_string(k_max_grid_bricks_per_ray) + " the kernels walk");
    }
    const float peak = m.density.max_value * std::max(m.sigma_t().x, std::max(m.sigma_t().y, m.sigma_t().z));
    if (!(peak < 1e30f)) d->fail("the grid's largest density times sigma_s + sigma_a is not finite");
  }
  return m;
}

}  // namespace

std::vector<Medium> read_media(const JsonValue& value, const std::filesystem::path& json_dir) {
  const std::vector<JsonValue> items = value.array();
  if (items.size() > k_max_scene_media) {
    value.fail("has " + std::to_string(items.size()) + " media; at most " + std::to_string(k_max_scene_media) +
               " are supported");
  }
  std::vector<Medium> media;
  uint64_t voxels = 0;
  for (size_t i = 0; i < items.size(); ++i) {
    Medium m = read_medium(items[i], i, json_dir);
    voxels += m.density.values.size();
    if (voxels > k_max_grid_voxels) {
      items[i].fail("the density grids hold " + std::to_string(voxels) + " voxels so far, more than the " +
                    std::to_string(k_max_grid_voxels) + " icvk holds densely in all");
    }
    for (size_t j = 0; j < media.size(); ++j) {
      if (overlap(m, media[j])) {
        items[i].fail("overlaps '" + media[j].name + "' (media[" + std::to_string(j) +
                      "]); media must not overlap (a medium without a box fills the whole scene)");
      }
    }
    media.push_back(std::move(m));
  }
  return media;
}

}  // namespace icvk
