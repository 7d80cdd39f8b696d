// `icvk study`: what accuracy costs in time. Sweeps every method of src/study/study_methods.h over
// its ladders against a converged reference, and writes DIR/results.csv, results.json, plots (by
// scripts/study_plots.py, with matplotlib) and report.html.
#include <CLI/CLI.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cli_parsing.h"
#include "commands.h"
#include "study/study_methods.h"
#include "study/study_report.h"
#include "study/study_runner.h"
#include "util/asset_paths.h"
#include "util/interrupt.h"

namespace icvk::cli {
namespace {

namespace fs = std::filesystem;

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The plot script: $ICVK_STUDY_PLOTTER, else scripts/study_plots.py of the source tree.
fs::path plot_script() {
  if (const char* env = std::getenv("ICVK_STUDY_PLOTTER"); env && *env) return env;
  return fs::path(ICVK_SOURCE_DIR) / "scripts" / "study_plots.py";
}

// The interpreter: $ICVK_PYTHON, else the system's /usr/bin/python3 (where Debian's matplotlib is,
// even when another python3 comes first on PATH), else python3 from PATH.
std::string python() {
  if (const char* env = std::getenv("ICVK_PYTHON"); env && *env) return env;
  return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

// Runs the plot script; returns "" when it drew the plots, else what went wrong and how to redo it.
std::string draw_plots(const fs::path& dir, bool quiet) {
  const fs::path script = plot_script();
  if (!fs::exists(script)) return "not drawn: " + script.string() + " is missing";
  const std::string cmd = shell_quote(python()) + " " + shell_quote(script.string()) + " " + shell_quote(dir.string()) +
                          (quiet ? " >/dev/null 2>&1" : " 1>&2");
  const int status = std::system(cmd.c_str());
  if (status == 0) return {};
  const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : status;
  return "not drawn: `" + cmd + "` failed (exit " + std::to_string(rc) +
         "); it needs python3 with matplotlib (Debian: apt-get install python3-matplotlib). Run it again by hand "
         "to draw them from results.json.";
}

}  // namespace

CLI::App* add_study_command(CLI::App& app, StudyCliOptions& s) {
  CLI::App* cmd = app.add_subcommand("study", "Error against a converged reference vs time, for every method: CSV, JSON, plots, report");
  cmd->fallthrough();
  cmd->add_option("SCENE", s.scenes, "Scene names or files (default: cornell-box)");
  cmd->add_option("--out", s.out, "Output directory (created)")->required();
  cmd->add_flag("--quick", s.quick, "A small sweep at 256x256 that finishes in minutes on lavapipe");
  cmd->add_flag("--hard-cases", s.hard_cases, "Add the hard cases of assets/scenes/hard/cases.json (short sweeps)");
  cmd->add_option("--resolution", s.resolution, "Image size WxH of the scenes (default 256x256 quick, 512x512 full)")
      ->check(resolution_check());
  cmd->add_option("--reference-error", s.reference_error,
                  "Relative standard error the reference renders to (default 0.02 quick, 0.005 full)")
      ->check(CLI::Range(1e-4, 0.5));
  cmd->add_option("--reference-max-spp", s.reference_max_spp, "The reference stops here at the latest")
      ->check(CLI::Range(16u, 1u << 22));
  cmd->add_option("--methods", s.methods, "Only these methods (ids of the method table, e.g. pt ic-ward-grad)")
      ->delimiter(',')
      ->check([](const std::string& id) {
        return find_study_method(id) ? std::string() : "unknown method '" + id + "' (see docs/study.md)";
      });
  cmd->add_option("--spp", s.spp, "The path tracer's spp ladder (e.g. 4,16,64)")->delimiter(',')->check(CLI::Range(1u, 1u << 20));
  cmd->add_option("--accuracies", s.accuracies, "The split-sphere caches' accuracy ladder")->delimiter(',')->check(CLI::Range(0.01f, 1.0f));
  cmd->add_option("--errors", s.errors, "The Hessian caches' error-threshold (eps) ladder")
      ->delimiter(',')
      ->check(CLI::Range(1e-9f, 1.0f));
  cmd->add_option("--budgets", s.budgets, "The caches' record budgets")->delimiter(',')->check(CLI::Range(10u, 1u << 22));
  cmd->add_option("--cache-spp", s.cache_spp, "Samples per pixel of the caches' direct pass (default: as icvk render, 16, or 64 on glossy scenes)")
      ->check(CLI::Range(1u, 1u << 16));
  cmd->add_flag("--no-plots", s.no_plots, "Skip the plots (no python3/matplotlib needed)");
  return cmd;
}

int run_study(const GlobalOptions& global, const StudyCliOptions& cli) {
  install_interrupt_handler();
  const fs::path out = cli.out;

  std::vector<StudySceneSpec> specs;
  for (const std::string& name : cli.scenes.empty() && !cli.hard_cases ? std::vector<std::string>{"cornell-box"} : cli.scenes) {
    StudySceneSpec spec;
    spec.file = resolve_scene_path(name);
    spec.name = spec.file.stem().string();
    specs.push_back(spec);
  }
  if (cli.hard_cases)
    for (StudySceneSpec& s : hard_case_specs()) specs.push_back(std::move(s));
  // The scenes are found first, so a misspelt one leaves no directory behind.
  fs::create_directories(out);
  check_writable(out / "results.json");

  StudySettings settings;
  settings.out = out;
  settings.quick = cli.quick;
  settings.methods = cli.methods;
  settings.ladders = study_ladders(cli.quick);
  if (!cli.spp.empty()) settings.ladders.spp = cli.spp;
  if (!cli.accuracies.empty()) settings.ladders.accuracies = cli.accuracies;
  if (!cli.errors.empty()) settings.ladders.errors = cli.errors;
  if (!cli.budgets.empty()) settings.ladders.budgets = cli.budgets;
  if (cli.cache_spp) settings.ladders.cache_direct_spp = *cli.cache_spp;
  if (!cli.resolution.empty()) std::tie(settings.width, settings.height) = *parse_resolution(cli.resolution);
  settings.reference.rel_error = cli.reference_error.value_or(cli.quick ? 0.02 : 0.005);
  settings.reference.max_spp = cli.reference_max_spp.value_or(cli.quick ? 4096 : 65536);
  // The cache sees each pixel through its centre (the G-buffer); so do the reference and the path
  // tracer's runs, or the comparison would count the missing anti-aliasing as the cache's error.
  settings.reference.pixel_centres = true;
  settings.quiet = global.quiet;
  settings.command = "icvk study";
  for (const std::string& n : cli.scenes) settings.command += " " + n;
  if (cli.quick) settings.command += " --quick";
  if (cli.hard_cases) settings.command += " --hard-cases";

  vk::Context ctx(context_options(global));
  vk::PipelineLibrary pipelines(ctx);
  const StudyResults results = run_study(ctx, pipelines, specs, settings);

  write_study_csv(out / "results.csv", results);
  write_study_json(out / "results.json", results);
  const std::string plot_note = cli.no_plots ? "not drawn (--no-plots)" : draw_plots(out, global.quiet);
  if (!plot_note.empty() && !global.quiet) std::cerr << "study: plots " << plot_note << "\n";
  write_study_html(out / "report.html", results, plot_note);

  for (const StudyScene& s : results.scenes) {
    std::cout << s.name << ": " << s.runs.size() << " runs, reference " << s.reference.spp << " spp ("
              << 100 * s.reference.rel_std_error << " % rel. error" << (s.reference.reused ? ", reused" : "") << ")\n";
    if (!s.headline.empty()) std::cout << "  " << s.headline << "\n";
  }
  std::cout << "wrote " << (out / "report.html").string() << ", results.csv, results.json (" << results.total_s
            << " s)\n";
  if (interrupt_requested()) {
    if (!global.quiet) std::cerr << "interrupted: the results hold the runs finished\n";
    return 130;
  }
  return 0;
}

}  // namespace icvk::cli
