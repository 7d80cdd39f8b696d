// make_cornell_reference: writes tests/data/cornell-box-reference.json (or that of another builtin
// scene, tests/data/cornell-glossy-reference.json), the patch means the stored-reference tests
// compare against. Renders the scene twice on the GPU with many samples and
// independent seeds, and stores each patch's mean and standard error (from the two renders'
// difference, as the test computes its own). Run by hand when the estimator changes on purpose:
//   build/tests/icvk_make_cornell_reference tests/data/cornell-box-reference.json [spp per render] [scene]
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "methods/renderer.h"
#include "scene/scene_loader.h"
#include "support/image_stats.h"
#include "util/asset_paths.h"
#include "util/version.h"

int main(int argc, char** argv) {
  using namespace icvk;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT.json [SPP per render, default 4096] [SCENE, default cornell-box]\n", argv[0]);
    return 2;
  }
  const uint32_t spp = argc > 2 ? static_cast<uint32_t>(std::strtoul(argv[2], nullptr, 10)) : 4096u;
  const std::string name = argc > 3 ? argv[3] : "cornell-box";
  constexpr uint32_t size = 64, patch = 8;
  try {
    vk::Context ctx(vk::ContextOptions{});
    vk::PipelineLibrary pipelines(ctx);
    const Scene scene = load_scene(resolve_scene_path(name));
    RenderOptions o = default_render_options(scene);
    o.width = o.height = size;
    o.spp = spp;
    o.seed = 1000;
    const RenderResult a = render_gpu(ctx, pipelines, scene, o);
    o.seed = 2000;
    const RenderResult b = render_gpu(ctx, pipelines, scene, o);
    nlohmann::json patches = nlohmann::json::array();
    for (const test::PatchStats& p : test::patch_means_from_pair(a.color, b.color, size, patch)) {
      patches.push_back({{"mean", {p.mean[0], p.mean[1], p.mean[2]}}, {"error", {p.error[0], p.error[1], p.error[2]}}});
    }
    const nlohmann::json out = {
        {"description",
         "Scene " + name + " (a builtin name or a path from the build directory) patch means of the path tracer, "
         "for tests/gpu/render_test.cpp. "
         "Made by tests/tools/make_cornell_reference.cpp: two GPU renders of " + std::to_string(spp) +
             " spp each (seeds 1000 and 2000, max depth " + std::to_string(o.max_depth) + ", Russian roulette from " +
             std::to_string(o.rr_start_depth) + "), averaged; error is the standard error of each mean, estimated "
             "from the two renders' difference. icvk " + std::string(version()) + " on " + a.device + "."},
        {"resolution", size},
        {"patch", patch},
        {"spp", 2 * spp},
        {"patches", patches}};
    std::ofstream(argv[1]) << out.dump(1) << "\n";
    std::printf("wrote %s: %zu patches, %u spp, %.1f s\n", argv[1], patches.size(), 2 * spp, (a.wall_ms + b.wall_ms) / 1e3);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
