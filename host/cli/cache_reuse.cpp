#include "cache_reuse.h"

#include <algorithm>
#include <iostream>
#include <stdexcept>

#include "ic/cache_compat.h"
#include "ic/cache_file.h"
#include "io/image_io.h"
#include "render/scene_tables.h"
#include "study/reference.h"
#include "util/version.h"

namespace icvk::cli {

void check_cache_options(const RenderCliOptions& cli) {
  const bool any = !cli.cache_in.empty() || !cli.cache_out.empty() || cli.ic_reuse_only;
  if (any && cli.method != "ic")
    throw std::runtime_error("--cache-in, --cache-out and --ic-reuse-only need --method ic (the method is " +
                             (cli.method.empty() ? std::string("pt, the default") : cli.method) + ")");
  if (cli.ic_reuse_only && cli.cache_in.empty())
    throw std::runtime_error("--ic-reuse-only needs --cache-in FILE (the records to reuse)");
}

SceneIdentity scene_identity(const Scene& scene) {
  return {scene_content_hash(scene), scene_table_origin(scene)};
}

std::shared_ptr<const CacheRecords> load_cache(const std::filesystem::path& path, const Scene& scene,
                                                             const SceneIdentity& id, const RenderOptions& options,
                                                             bool quiet) {
  CacheFile file = read_cache_file(path);
  const std::string name = path.string();
  if (file.scene_hash != id.hash)
    throw IoError(name + ": made for another scene (scene hash " + hex_key(file.scene_hash) + " in the file, " +
                  hex_key(id.hash) + " for " + scene.source.string() + ")");
  const CacheFileSettings now = cache_file_settings(options.ic, effective_max_depth(options), options.rr_start_depth);
  const CacheCompatibility c = compare_cache_settings(file.settings, now);
  if (!c.errors.empty()) {
    std::string what = name + ": its records were made with other settings than this render's:";
    for (const std::string& e : c.errors) what += "\n  " + e;
    throw IoError(what);
  }
  // The cache holds one record per pixel at most (CacheBuilder): a file for a larger image may not fit.
  const size_t capacity = std::min<size_t>(options.ic.max_records, size_t{options.width} * options.height);
  if (file.records.size() > capacity)
    throw IoError(name + ": holds " + std::to_string(file.records.size()) + " records, more than this render's cache holds (" +
                  std::to_string(capacity) + ": one per pixel of " + std::to_string(options.width) + "x" +
                  std::to_string(options.height) + ", at most --ic-max-records)");
  if (file.origin != id.origin) {
    // Same scene, tables placed differently (another icvk): move the records into this render's space.
    const glm::dvec3 shift = file.origin - id.origin;
    for (gpu::IcRecord& r : file.records) r.position = glm::vec3(glm::dvec3(r.position) + shift);
    if (!quiet) std::cerr << name << ": record positions moved to this scene's table origin\n";
  }
  if (!quiet) {
    for (const std::string& n : c.notes) std::cerr << name << ": reusing records made with other settings: " << n << "\n";
    std::cerr << name << ": " << file.records.size()
              << (file.rc_order ? " radiance records of order " + std::to_string(file.rc_order) : std::string(" records"))
              << " loaded\n";
  }
  CacheRecords records;
  records.records = std::move(file.records);
  records.rc_order = file.rc_order;
  records.coefficients = std::move(file.coefficients);
  records.source = name;
  return std::make_shared<const CacheRecords>(std::move(records));
}

void save_cache(const std::filesystem::path& path, const Scene& scene, const SceneIdentity& id,
                const RenderOptions& options, const RenderResult& r) {
  CacheFile file;
  file.scene_hash = id.hash;
  file.origin = id.origin;
  file.camera = scene.camera;
  file.camera.width = options.width;
  file.camera.height = options.height;
  // A record-budget render states the threshold its search settled on.
  IcSettings made = options.ic;
  if (r.ic.budget_tries) (made.metric == IcMetric::Hessian ? made.error : made.accuracy) = r.ic.budget_knob;
  file.settings = cache_file_settings(made, effective_max_depth(options), options.rr_start_depth);
  file.icvk_version = std::string(version());
  file.records = r.ic_records;
  file.rc_order = r.ic.rc_order;
  file.coefficients = r.ic_coefficients;
  write_cache_file(path, file);
}

}  // namespace icvk::cli
