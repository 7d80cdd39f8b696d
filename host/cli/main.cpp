// icvk: the command-line tool. Each subcommand lives in its own file; this one parses options
// and turns exceptions into a message and a non-zero exit code.
#include <CLI/CLI.hpp>
#include <signal.h>

#include <exception>
#include <new>
#include <iostream>
#include <string>

#include "cli_parsing.h"
#include "commands.h"
#include "util/version.h"

int main(int argc, char** argv) {
  using namespace icvk;
  // A file-size limit (ulimit -f) must fail the write that passes it with EFBIG, which the writers
  // report by name and undo, not kill the process half-way through an output (docs/reliability.md).
  ::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"icvk: irradiance caching and its derivative-based extensions, on Vulkan compute"};
  app.set_version_flag("--version", "icvk " + std::string(version()));
  cli::GlobalOptions options;
  app.add_option("--device", options.device, "Vulkan device: index or name substring (see `icvk devices`); env ICVK_DEVICE");
  app.add_flag("--validation", options.validation, "Enable the Khronos validation layer; env ICVK_VALIDATION=1");
  CLI::App* devices = app.add_subcommand("devices", "List Vulkan devices and the limits icvk depends on");
  app.add_flag("-q,--quiet", options.quiet, "No progress or diagnostics on stderr");

  cli::BenchOptions bench;
  CLI::App* bench_cmd = app.add_subcommand("bench", "Benchmarks that print figures");
  CLI::App* bench_traversal = bench_cmd->add_subcommand("traversal", "Mrays/s of GPU and CPU traversal, coherent and incoherent rays");
  bench_traversal->add_option("--scene", bench.scenes, "Scene names or files (default: cornell-box bench-large)");
  bench_traversal->add_option("--rays", bench.rays, "Rays per set")->check(CLI::Range(1u, 1u << 22));
  bench_traversal->add_option("--repeat", bench.repeat, "Timed repetitions (the best is kept)")->check(CLI::Range(1u, 100u));
  bench_traversal->add_flag("--no-cpu", bench.no_cpu, "Skip the CPU traversal");
  bench_traversal->add_option("--json", bench.json, "Also write the figures as JSON");
  cli::BenchIcOptions bench_ic;
  CLI::App* bench_ic_cmd = bench_cmd->add_subcommand(
      "ic", "Irradiance cache vs path tracer: records, time per pass and error at a few accuracies");
  bench_ic_cmd->add_option("--scene", bench_ic.scene, "Scene name or file")->capture_default_str();
  bench_ic_cmd->add_option("--accuracy", bench_ic.accuracies, "Accuracies a to measure (default: 0.6 0.5 0.4 0.3)")
      ->check(CLI::Range(0.001f, 1.0f));
  bench_ic_cmd->add_option("--size", bench_ic.size, "Image width and height in pixels")
      ->check(CLI::Range(16u, 2048u))
      ->capture_default_str();
  // The cache's settings: the one list every command takes them from (src/ic/ic_settings_fields.h);
  // --accuracy above sweeps what --ic-accuracy would set.
  cli::add_ic_settings_options(bench_ic_cmd, bench_ic.ic, "Irradiance cache");
  bench_ic_cmd->add_option("--worst", bench_ic.worst, "List this many of the worst reference sites per accuracy")
      ->check(CLI::Range(0u, 1000u));
  bench_ic_cmd->add_option("--json", bench_ic.json, "Also write the figures as JSON");
  cli::BenchMaterialsOptions bench_materials;
  CLI::App* bench_materials_cmd = bench_cmd->add_subcommand(
      "materials", "Path tracing a glossy scene against its Lambertian twin: GPU time per ray, compile time");
  bench_materials_cmd->add_option("--scene", bench_materials.scene, "Scene name or file")->capture_default_str();
  bench_materials_cmd->add_option("--size", bench_materials.size, "Image width and height in pixels")
      ->check(CLI::Range(16u, 4096u))
      ->capture_default_str();
  bench_materials_cmd->add_option("--spp", bench_materials.spp, "Samples per pixel per run")
      ->check(CLI::Range(1u, 4096u))
      ->capture_default_str();
  bench_materials_cmd->add_option("--repeat", bench_materials.repeat, "Timed runs per variant (the fastest is kept)")
      ->check(CLI::Range(1u, 100u))
      ->capture_default_str();
  bench_materials_cmd->add_option("--json", bench_materials.json, "Also write the figures as JSON");
  bench_cmd->require_subcommand(1);
  cli::RenderCliOptions render;
  CLI::App* render_cmd = cli::add_render_command(app, render);
  cli::ReferenceCliOptions reference;
  CLI::App* reference_cmd = cli::add_reference_command(app, reference);
  cli::DiffCliOptions diff;
  CLI::App* diff_cmd = cli::add_diff_command(app, diff);
  cli::StudyCliOptions study;
  CLI::App* study_cmd = cli::add_study_command(app, study);
  cli::ViewCliOptions view;
  CLI::App* view_cmd = cli::add_view_command(app, view);
  cli::CacheCliOptions cache;
  CLI::App* cache_cmd = cli::add_cache_command(app, cache);
  app.require_subcommand(0, 1);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (*devices) return cli::run_devices(options);
    if (*bench_traversal) return cli::run_bench_traversal(options, bench);
    if (*bench_ic_cmd) return cli::run_bench_ic(options, bench_ic);
    if (*bench_materials_cmd) return cli::run_bench_materials(options, bench_materials);
    if (*render_cmd) return cli::run_render(options, render);
    if (*reference_cmd) return cli::run_reference(options, reference);
    if (*diff_cmd) return cli::run_diff(options, diff);
    if (*study_cmd) return cli::run_study(options, study);
    if (*view_cmd) return cli::run_view(options, view);
    if (*cache_cmd) return cli::run_cache(options, cache);
    std::cout << app.help();
    return 0;
  } catch (const std::bad_alloc&) {
    std::cerr << "icvk: error: out of host memory (the scene, its BVH or the images do not fit)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "icvk: error: " << e.what() << "\n";
    return 1;
  }
}
