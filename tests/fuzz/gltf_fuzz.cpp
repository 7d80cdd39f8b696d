// gltf_fuzz.cpp: the glTF 2.0 loader (tinygltf's JSON and GLB parsing, then our accessors, node
// tree, materials, image decoding and cameras) through to the scene tables. The input is written
// as in.glb when it starts with the GLB magic "glTF", else as in.gltf; beside it lies a small PNG
// (tex.png) and a 36-byte buffer (tri.bin: one triangle) that an input may name. InputError is the
// only exception allowed out.
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>

#include "fuzz/fuzz_support.h"
#include "render/scene_tables.h"
#include "scene/scene_loader.h"

namespace {

// A 1x1 RGB PNG.
constexpr unsigned char k_png[] = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52, 0x00, 0x00,
    0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x02, 0x00, 0x00, 0x00, 0x90, 0x77, 0x53, 0xde, 0x00, 0x00, 0x00,
    0x0c, 0x49, 0x44, 0x41, 0x54, 0x78, 0xda, 0x63, 0xf8, 0xdf, 0xc0, 0x00, 0x00, 0x04, 0x01, 0x01, 0x80, 0xfb,
    0xd7, 0xcb, 0xf1, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
constexpr float k_triangle[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};

void write_side_files() {
  static const bool written = [] {
    icvk::fuzz::write_scratch("tex.png", k_png, sizeof k_png);
    icvk::fuzz::write_scratch("tri.bin", reinterpret_cast<const uint8_t*>(k_triangle), sizeof k_triangle);
    return true;
  }();
  (void)written;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  write_side_files();
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const auto path = icvk::fuzz::write_scratch(binary ? "in.glb" : "in.gltf", data, size);
  try {
    icvk::Scene scene = icvk::load_scene(path);
    const icvk::SceneTables tables = icvk::build_scene_tables(scene);
    (void)tables;
  } catch (const icvk::InputError&) {
  } catch (const std::exception& e) {
    icvk::fuzz::unexpected_exception("gltf_fuzz", e.what());
  }
  return 0;
}
