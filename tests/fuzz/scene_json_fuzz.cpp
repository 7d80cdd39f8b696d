// scene_json_fuzz.cpp: the JSON scene loader, from text through to the scene tables (the BVH, the
// light table, the materials) and the camera's frame. The input is written as scene.json beside a
// small OBJ and MTL (mesh.obj, mesh.mtl) that a scene may name. The only exception allowed out is
// InputError, the loader's "file: where: problem" for bad input; anything else, a crash or a
// sanitizer report is a finding.
#include <cstdint>
#include <exception>
#include <fstream>

#include "fuzz/fuzz_support.h"
#include "render/frame_setup.h"
#include "render/scene_tables.h"
#include "scene/scene_loader.h"

namespace {

constexpr char k_mesh_obj[] =
    "mtllib mesh.mtl\nv -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nv 0 1 0\nvn 0 1 0\n"
    "usemtl floor\nf 1//1 2//1 3//1 4//1\nusemtl lamp\nf 1 2 5\n";
constexpr char k_mesh_mtl[] = "newmtl floor\nKd 0.5 0.5 0.5\nnewmtl lamp\nKd 0 0 0\nKe 4 4 4\n";

void write_meshes() {
  static const bool written = [] {
    std::ofstream(icvk::fuzz::scratch_dir() / "mesh.obj") << k_mesh_obj;
    std::ofstream(icvk::fuzz::scratch_dir() / "mesh.mtl") << k_mesh_mtl;
    return true;
  }();
  (void)written;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  write_meshes();
  const auto path = icvk::fuzz::write_scratch("scene.json", data, size);
  try {
    icvk::Scene scene = icvk::load_scene(path);
    const icvk::SceneTables tables = icvk::build_scene_tables(scene);
    const icvk::gpu::FrameUniforms frame = icvk::camera_uniforms(scene, 8, 8);
    (void)frame;
    (void)tables;
  } catch (const icvk::InputError&) {
  } catch (const std::exception& e) {
    icvk::fuzz::unexpected_exception("scene_json_fuzz", e.what());
  }
  return 0;
}
