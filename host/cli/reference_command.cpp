// `icvk reference`: a converged path-traced image for error measurements. It renders until the
// image's relative standard error reaches --rel-error (or for exactly --spp samples), and writes
// an EXR with the mean, its direct and indirect parts, the variance of every value and, in the
// header, the samples, seed, settings and scene key that `icvk study` checks before reusing it.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "cli_parsing.h"
#include "commands.h"
#include "scene/scene_loader.h"
#include "study/reference_render.h"
#include "util/asset_paths.h"
#include "util/interrupt.h"
#include "util/progress.h"

namespace icvk::cli {

CLI::App* add_reference_command(CLI::App& app, ReferenceCliOptions& r) {
  CLI::App* cmd = app.add_subcommand("reference", "Render a converged path-traced reference with a variance layer");
  cmd->fallthrough();
  cmd->add_option("SCENE", r.scene, "Scene name or .json/.obj file")->required();
  cmd->add_option("-o,--output", r.output, "Output .exr")->required();
  CLI::Option* spp = cmd->add_option("--spp", r.spp, "Exactly this many samples per pixel")->check(CLI::Range(16u, 1u << 22));
  cmd->add_option("--rel-error", r.rel_error, "Stop at this relative standard error of the image (default 0.01)")
      ->check(CLI::Range(1e-5, 1.0))
      ->excludes(spp);
  cmd->add_option("--max-spp", r.max_spp, "With --rel-error: stop here at the latest (default 16384)")
      ->check(CLI::Range(16u, 1u << 22));
  cmd->add_option("--resolution", r.resolution, "Image size WxH; default: the scene camera's")->check(resolution_check());
  cmd->add_option("--max-depth", r.max_depth, "Bounces; default: the scene's")->check(CLI::Range(1u, 64u));
  cmd->add_flag("--pixel-centres", r.pixel_centres,
                "Camera rays through pixel centres (what the G-buffer passes, direct and ic, see), not jittered");
  cmd->add_option("--seed", r.seed, "Random seed of the reference (default: its own, 0x52454600)");
  return cmd;
}

int run_reference(const GlobalOptions& global, const ReferenceCliOptions& cli) {
  install_interrupt_handler();
  check_writable(cli.output);
  Scene scene = load_scene(resolve_scene_path(cli.scene));
  RenderOptions base = default_render_options(scene);
  if (!cli.resolution.empty()) std::tie(base.width, base.height) = *parse_resolution(cli.resolution);
  if (cli.max_depth) base.max_depth = *cli.max_depth;
  if (scene.camera_framed) scene.camera = framed_camera(scene, base.width, base.height);
  ReferenceSettings settings;
  settings.spp = cli.spp;
  if (cli.rel_error) settings.rel_error = *cli.rel_error;
  if (cli.max_spp) settings.max_spp = *cli.max_spp;
  if (cli.seed) settings.seed = *cli.seed;
  settings.pixel_centres = cli.pixel_centres;

  const uint32_t total = settings.spp.value_or(settings.max_spp);
  Progress progress("reference", total, "spp", global.quiet);
  vk::Context ctx(context_options(global));
  vk::PipelineLibrary pipelines(ctx);
  const ReferenceImage ref = render_reference(ctx, pipelines, scene, base, settings, [&](uint32_t done, uint64_t) {
    progress.update(done);
    return !interrupt_requested();
  });
  progress.finish();
  if (interrupt_requested()) {
    if (!global.quiet) std::cerr << "interrupted after " << ref.spp << " spp; nothing written\n";
    return 130;
  }
  write_exr(cli.output, reference_to_exr(ref));
  std::printf("reference  %s\nspp        %u\nrel. error %.4f%% (standard error of the image, over its mean)\n"
              "wall time  %.1f s\nkey        %s\n",
              cli.output.c_str(), ref.spp, 100.0 * ref.rel_std_error, ref.wall_ms / 1000.0, ref.key.c_str());
  return 0;
}

}  // namespace icvk::cli
