#include "render/render_types.h"

namespace icvk {

RenderOptions default_render_options(const Scene& scene) {
  RenderOptions o;
  o.width = scene.camera.width;
  o.height = scene.camera.height;
  o.spp = scene.settings.spp;
  o.seed = scene.settings.seed;
  o.max_depth = scene.settings.max_depth;
  o.rr_start_depth = scene.settings.rr_start_depth;
  return o;
}

uint32_t ic_default_direct_spp(const Scene& scene) { return scene_features(scene).has_glossy() ? 64u : 16u; }

const PassTime* find_pass(const std::vector<PassTime>& passes, std::string_view name) {
  for (const PassTime& p : passes)
    if (p.name == name) return &p;
  return nullptr;
}

void add_pass_ms(std::vector<PassTime>& passes, std::string_view name, double ms) {
  for (PassTime& p : passes) {
    if (p.name == name) {
      p.ms += ms;
      ++p.dispatches;
      return;
    }
  }
  passes.push_back({std::string(name), ms, 1});
}

}  // namespace icvk
