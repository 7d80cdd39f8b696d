#include "study/reference_render.h"

#include "methods/renderer.h"

namespace icvk {

ReferenceImage render_reference(vk::Context& ctx, vk::PipelineLibrary& pipelines, const Scene& scene,
                                const RenderOptions& base, const ReferenceSettings& settings,
                                const RenderProgress& progress) {
  RenderOptions o = base;
  o.method = RenderMethod::PathTrace;
  o.seed = settings.seed;
  o.spp = settings.spp.value_or(settings.max_spp);
  o.variance = true;
  o.pixel_centres = settings.pixel_centres;
  o.target_rel_error = settings.spp ? 0.0 : settings.rel_error;
  const RenderResult r = render_gpu(ctx, pipelines, scene, o, progress);
  ReferenceImage ref;
  ref.width = r.width;
  ref.height = r.height;
  ref.color = r.color;
  ref.direct = r.direct;
  ref.indirect = r.indirect;
  ref.volume = r.volume;
  ref.color_variance = r.color_variance;
  ref.indirect_variance = r.indirect_variance;
  ref.spp = r.samples_done;
  ref.seed = o.seed;
  ref.rel_std_error = r.rel_std_error;
  ref.wall_ms = r.wall_ms;
  ref.key = hex_key(scene_render_key(scene, o));
  ref.max_depth = o.max_depth;
  ref.rr_start_depth = o.rr_start_depth;
  ref.scene = scene.source.string();
  ref.pixel_centres = o.pixel_centres;
  return ref;
}

ReferenceImage load_or_render_reference(vk::Context& ctx, vk::PipelineLibrary& pipelines, const Scene& scene,
                                        const RenderOptions& base, const ReferenceSettings& settings,
                                        const std::filesystem::path& path, bool& reused, std::string& why_not,
                                        const RenderProgress& progress) {
  reused = false;
  why_not.clear();
  if (std::filesystem::exists(path)) {
    try {
      ReferenceImage ref = reference_from_exr(read_exr(path), path);
      RenderOptions keyed = base;
      keyed.pixel_centres = settings.pixel_centres;
      if (reference_fits(ref, hex_key(scene_render_key(scene, keyed)), settings, &why_not)) {
        reused = true;
        return ref;
      }
    } catch (const IoError& e) {
      why_not = e.what();
    }
  }
  check_writable(path);
  ReferenceImage ref = render_reference(ctx, pipelines, scene, base, settings, progress);
  write_exr(path, reference_to_exr(ref));
  return ref;
}

}  // namespace icvk
