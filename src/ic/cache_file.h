// cache_file.h: irradiance-cache records on disk (`icvk render --cache-out/--cache-in`, `icvk cache`).
// A versioned little-endian binary file: a header (format version, a hash of the scene, the camera
// and settings the records were made with, SceneTables::origin), the records, and a checksum, so a
// file from another scene or version, or a corrupt or truncated one, is an error rather than
// garbage. The format, byte by byte: docs/cache-file.md.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "ic/ic_settings.h"
#include "scene/scene.h"
#include "shared/types.h"

namespace icvk {

// The version this icvk writes and the only one it reads.
constexpr uint32_t k_cache_file_version = 2;
// Bytes of the header, of one record and of the checksum that ends the file.
constexpr uint32_t k_cache_header_bytes = 216;
constexpr uint32_t k_cache_record_bytes = 208;
constexpr uint32_t k_cache_checksum_bytes = 8;
constexpr size_t k_cache_version_string_bytes = 32;

// The settings that shaped the records, as the kernels saw them (effective values, not "0: auto").
struct CacheFileSettings {
  float accuracy = 0.0f;
  IcMetric metric = IcMetric::Ward;
  uint32_t rays = 0;               // --ic-rays asked for ...
  uint32_t strata_m = 0, strata_n = 0;  // ... and the M x N strata traced
  uint32_t bounces = 0;            // gather-path bounces
  uint32_t max_depth = 0, rr_start_depth = 0;
  uint32_t flags = 0;              // k_ic_* bits (shaders/shared/ic_common.h): gradients, fix-ups, cache_direct
  float min_px = 0.0f, max_px = 0.0f;
  float coverage_threshold = 0.0f;
  float world_min_fraction = 0.0f, world_max_fraction = 0.0f;
  uint32_t hessian = 0;            // k_ic_hessian_* the records were sized (or their gradients made) with
  float error = 0.0f;              // --ic-error (Hessian metric)
  float max_aspect = 0.0f;
};

struct CacheFile {
  uint32_t version = k_cache_file_version;  // what the file said (reading); written as k_cache_file_version
  uint64_t scene_hash = 0;                  // scene_content_hash: records are world-space, valid for any camera
  glm::dvec3 origin{0.0};                   // SceneTables::origin: record positions are relative to it
  Camera camera;                            // for information: records hold for any camera (width/height: the image)
  CacheFileSettings settings;
  std::string icvk_version;                 // of the writer (at most 31 bytes are kept)
  std::vector<gpu::IcRecord> records;       // in SceneTables space
};

// The settings of a render (its IcSettings and path depths) as a cache file states them.
CacheFileSettings cache_file_settings(const IcSettings& s, uint32_t max_depth, uint32_t rr_start_depth);

// The file's bytes, and their parse. Every parse error is an IoError "PATH: problem", `path`
// naming where the bytes came from: wrong magic, another format version (both named), sizes,
// truncation, trailing bytes, a checksum mismatch, non-finite or impossible values.
std::vector<uint8_t> encode_cache_file(const CacheFile& file);
CacheFile decode_cache_file(const std::vector<uint8_t>& bytes, const std::filesystem::path& path);

// Atomic write (src/io/atomic_file.h) and whole-file read; both throw IoError naming `path`.
void write_cache_file(const std::filesystem::path& path, const CacheFile& file);
CacheFile read_cache_file(const std::filesystem::path& path);

}  // namespace icvk
