// cache_file_fuzz.cpp: the irradiance-cache file reader, up to records a render can use: the
// decoded file's settings compared with a render's, its records binned into an image's tiles,
// neighbour-clamped and drawn as the overlay. The checksum at the end of the input is recomputed
// before decoding (unless the input is shorter than a checksum), so mutations reach the header and
// record checks behind it instead of all stopping at "checksum mismatch". IoError is the reader's
// error for a bad file and the only exception allowed out.
#include <cstdint>
#include <cstring>
#include <exception>
#include <vector>

#include "fuzz/fuzz_support.h"
#include "ic/cache_build_steps.h"
#include "ic/cache_compat.h"
#include "ic/cache_file.h"
#include "ic/record_overlay.h"
#include "io/image_io.h"
#include "render/frame_setup.h"
#include "util/hash.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<uint8_t> bytes(data, data + size);
  if (bytes.size() >= icvk::k_cache_checksum_bytes) {
    const size_t body = bytes.size() - icvk::k_cache_checksum_bytes;
    const uint64_t sum = icvk::fnv1a(bytes.data(), body);
    for (uint32_t i = 0; i < icvk::k_cache_checksum_bytes; ++i) bytes[body + i] = static_cast<uint8_t>(sum >> (8 * i));
  }
  try {
    icvk::CacheFile file = icvk::decode_cache_file(bytes, "fuzz.iccache");
    const icvk::CacheFileSettings render = icvk::cache_file_settings(icvk::IcSettings{}, 8, 3);
    const icvk::CacheCompatibility c = icvk::compare_cache_settings(file.settings, render);
    (void)c;
    (void)icvk::describe_flags(file.settings.flags);
    icvk::Scene scene;  // a default camera over a 16x16 image: the records are binned as a render would
    const icvk::gpu::FrameUniforms frame = icvk::camera_uniforms(scene, 16, 16);
    const icvk::TileBins bins = icvk::bin_records(frame, file.settings.accuracy, file.records);
    (void)bins;
    icvk::neighbor_clamp(file.records, 4.0f);
    const std::vector<float> overlay =
        icvk::record_overlay(std::vector<float>(16 * 16 * 3, 0.5f), frame, file.settings.accuracy, file.records);
    (void)overlay;
  } catch (const icvk::IoError&) {
  } catch (const std::exception& e) {
    icvk::fuzz::unexpected_exception("cache_file_fuzz", e.what());
  }
  return 0;
}
