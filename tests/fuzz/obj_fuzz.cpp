// obj_fuzz.cpp: a bare OBJ scene and its MTL library, through the loader (faces, materials, the
// automatic camera) to the scene tables. The input is split at the first line "#MTL": what comes
// before is in.obj, what follows is in.mtl, which the OBJ may name ("mtllib in.mtl"). InputError is
// the only exception allowed out.
#include <cstdint>
#include <cstring>
#include <exception>
#include <string_view>

#include "fuzz/fuzz_support.h"
#include "render/scene_tables.h"
#include "scene/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view k_split = "\n#MTL\n";
  const size_t at = text.find(k_split);
  const size_t obj_size = at == std::string_view::npos ? size : at + 1;
  const size_t mtl_start = at == std::string_view::npos ? size : at + k_split.size();
  icvk::fuzz::write_scratch("in.mtl", data + mtl_start, size - mtl_start);
  const auto path = icvk::fuzz::write_scratch("in.obj", data, obj_size);
  try {
    const icvk::Scene scene = icvk::load_scene(path);
    const icvk::SceneTables tables = icvk::build_scene_tables(scene);
    (void)tables;
  } catch (const icvk::InputError&) {
  } catch (const std::exception& e) {
    icvk::fuzz::unexpected_exception("obj_fuzz", e.what());
  }
  return 0;
}
