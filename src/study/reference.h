// reference.h: a converged path-traced image and its EXR file. The file holds the mean image, its
// direct and indirect parts, the variance of each value's estimate, and in its header the sample
// count, seed, settings and a key of everything the image depends on, so a study can tell whether
// an existing reference still fits the scene, camera and settings it is asked about.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/image_io.h"
#include "render/render_types.h"

namespace icvk {

// A hash of what a render of `scene` sees and follows: its content (scene_content_hash: the loaded
// scene, so meshes a scene file includes count too), camera, image size, path depths and
// pixel-centre rays. Builds nothing (no BVH), so it is cheap to ask.
uint64_t scene_render_key(const Scene& scene, const RenderOptions& options);

struct ReferenceSettings {
  double rel_error = 0.01;  // stop at this relative standard error of the image ...
  uint32_t max_spp = 16384; // ... or at this many samples per pixel
  std::optional<uint32_t> spp;  // fixed sample count instead (--spp)
  uint32_t seed = 0x52454600u;  // its own seed, so no study run shares its random numbers
  bool pixel_centres = false;   // camera rays through pixel centres (RenderOptions::pixel_centres)
};

struct ReferenceImage {
  uint32_t width = 0, height = 0;
  std::vector<float> color, direct, indirect;             // RGB means
  std::vector<float> volume;                              // RGB mean of the light media scatter (scenes with media; else empty)
  std::vector<float> color_variance, indirect_variance;   // RGB, variance of the mean
  uint32_t spp = 0, seed = 0;
  double rel_std_error = 0.0;  // reached
  double wall_ms = 0.0;
  std::string key;             // scene_render_key as 16 hex digits
  uint32_t max_depth = 0, rr_start_depth = 0;
  std::string scene;           // the scene file, for the reader
  bool pixel_centres = false;
};

// The EXR: layers "" (colour), "direct", "indirect", "variance", "indirect_variance", and in a
// scene with media "volume"; header
// attributes icvk.reference.{key,spp,seed,rel_std_error,max_depth,rr_start_depth,scene,wall_ms,pixels}
// (pixels: "centres" or "jittered"; the key covers it too).
LayeredImage reference_to_exr(const ReferenceImage& ref);
// Throws IoError naming `path` when a layer or attribute is missing or malformed.
ReferenceImage reference_from_exr(const LayeredImage& image, const std::filesystem::path& path);

// Whether `ref` was made for this scene, camera, size and depths, and is at least as converged
// as `settings` ask (its relative error at most theirs, or at least their fixed spp). `why` gets
// the reason when it is not.
bool reference_fits(const ReferenceImage& ref, const std::string& key, const ReferenceSettings& settings,
                    std::string* why = nullptr);

std::string hex_key(uint64_t key);

}  // namespace icvk
