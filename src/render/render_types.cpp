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

}  // namespace icvk
