// cache_file.h: irradiance-cache records on disk (`icvk render --cache-out/--cache-in`, `icvk cache`).
// A versioned little-endian binary file: a header (format version, a hash of the scene, the camera
// and settings the records were made with, SceneTables::origin, the radiance records' order), the
// records, the radiance records' coefficients, and a checksum, so a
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
constexpr uint32_t k_cache_file_version = 4;
// Bytes of the header, of one record and of the checksum that ends the file.
constexpr uint32_t k_cache_header_bytes = 216;
constexpr uint32_t k_cache_record_bytes = 256;
constexpr uint32_t k_cache_checksum_bytes = 8;
constexpr size_t k_cache_version_string_bytes = 32;

// The settings that shaped the records, as the kernels saw them (effective values, not "0: auto"),
// in the header's order (docs/cache-file.md): each is one little-endian 4-byte word, a float's
// bits or a uint (the metric as its k_ic_metric_* code). F(type, member): the struct, the encoder
// and the decoder iterate the list.
#define ICVK_CACHE_FILE_SETTINGS_FIELDS(F)                                                                             \
  F(float, accuracy)                                                                                                   \
  F(IcMetric, metric)                                                                                                  \
  F(uint32_t, rays)           /* --ic-rays asked for ... */                                                            \
  F(uint32_t, strata_m)       /* ... and the M x N strata traced */                                                    \
  F(uint32_t, strata_n)                                                                                                \
  F(uint32_t, bounces)        /* gather-path bounces */                                                                \
  F(uint32_t, max_depth)                                                                                               \
  F(uint32_t, rr_start_depth)                                                                                          \
  F(uint32_t, flags)          /* k_ic_* bits (shaders/shared/ic_common.h): gradients, fix-ups, cache_direct */         \
  F(float, min_px)                                                                                                     \
  F(float, max_px)                                                                                                     \
  F(float, coverage_threshold)                                                                                         \
  F(float, world_min_fraction)                                                                                         \
  F(float, world_max_fraction)                                                                                         \
  F(uint32_t, hessian)        /* k_ic_hessian_* the records were sized (or their gradients made) with */               \
  F(float, error)             /* --ic-error (Hessian metric) */                                                        \
  F(float, max_aspect)

#define ICVK_CACHE_FILE_SETTINGS_DECLARE(type, member) type member{};
struct CacheFileSettings {
  ICVK_CACHE_FILE_SETTINGS_FIELDS(ICVK_CACHE_FILE_SETTINGS_DECLARE)
};
#undef ICVK_CACHE_FILE_SETTINGS_DECLARE

struct CacheFile {
  uint32_t version = k_cache_file_version;  // what the file said (reading); written as k_cache_file_version
  uint64_t scene_hash = 0;                  // scene_content_hash: records are world-space, valid for any camera
  glm::dvec3 origin{0.0};                   // SceneTables::origin: record positions are relative to it
  Camera camera;                            // for information: records hold for any camera (width/height: the image)
  CacheFileSettings settings;
  std::string icvk_version;                 // of the writer (at most 31 bytes are kept)
  std::vector<gpu::IcRecord> records;       // in SceneTables space
  // Radiance records (rc_order > 0): rc_order^2 coefficients of gpu::k_rc_coefficient_floats
  // floats per record, after the records (shared/rc_layout.h); none for irradiance records.
  uint32_t rc_order = 0;
  std::vector<float> coefficients;
};

// The floats of one record's coefficients at `rc_order` (0 for irradiance records).
size_t cache_coefficient_floats(uint32_t rc_order);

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
