// `icvk diff`: how far an image is from a reference (src/metrics/image_metrics.h, the code the
// study uses), over the whole image or a crop, with an optional false-colour error image. When the
// reference is an `icvk reference` EXR, its variance layer also gives the noise-corrected figures
// and the z-test.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "metrics/image_metrics.h"

namespace icvk::cli {
namespace {

const ImageLayer& require_layer(const LayeredImage& im, const std::string& name, const std::string& file) {
  const ImageLayer* l = im.find(name);
  if (!l) throw IoError(file + ": no layer '" + (name.empty() ? std::string("RGB") : name) + "'");
  return *l;
}

}  // namespace

CLI::App* add_diff_command(CLI::App& app, DiffCliOptions& d) {
  CLI::App* cmd = app.add_subcommand("diff", "Error metrics of an image against a reference, and an error heatmap");
  cmd->add_option("IMAGE", d.image, "The image to measure (.exr)")->required()->check(CLI::ExistingFile);
  cmd->add_option("REFERENCE", d.reference, "The reference (.exr; an `icvk reference` file adds the z-test)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--layer", d.layer, "Layer to compare: \"\" (the image, default), indirect, direct, ...");
  cmd->add_option("--crop", d.crop, "Only the window X,Y,W,H (pixels, from the top-left)")
      ->check(CLI::Validator([](std::string& s) { return parse_crop(s) ? std::string() : "crop '" + s + "' is not X,Y,W,H"; },
                             "X,Y,W,H", "crop"));
  cmd->add_option("--epsilon", d.epsilon, "relMSE's epsilon: (a-r)^2 / (r^2 + epsilon)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--z", d.z, "z-test threshold in standard errors of the reference")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--heatmap", d.heatmap, "Write the per-pixel relative error as a false-colour PNG");
  cmd->add_option("--heatmap-scale", d.heatmap_scale, "Relative error shown as white")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--json", d.json, "Also write the metrics as JSON");
  return cmd;
}

int run_diff(const GlobalOptions&, const DiffCliOptions& d) {
  if (!d.heatmap.empty()) check_writable(d.heatmap);
  if (!d.json.empty()) check_writable(d.json);
  const LayeredImage a = read_exr(d.image), r = read_exr(d.reference);
  const ImageLayer& la = require_layer(a, d.layer, d.image);
  const ImageLayer& lr = require_layer(r, d.layer, d.reference);
  const ImageRef ta{&la.data, a.width, a.height, la.channels}, tr{&lr.data, r.width, r.height, lr.channels};
  const ImageLayer* var = r.find(d.layer.empty() ? "variance" : d.layer + "_variance");
  MetricOptions mo;
  mo.rel_epsilon = d.epsilon;
  mo.z = d.z;
  if (!d.crop.empty()) mo.crop = parse_crop(d.crop);
  const ImageMetrics m = compare_images(ta, tr, var && var->channels == lr.channels ? &var->data : nullptr, mo);

  std::printf("values        %llu%s\n", static_cast<unsigned long long>(m.values), d.crop.empty() ? "" : " (crop)");
  if (m.nonfinite) std::printf("non-finite    %llu (left out)\n", static_cast<unsigned long long>(m.nonfinite));
  std::printf("mean          %.6g (reference %.6g)\n", m.test_mean, m.ref_mean);
  std::printf("MSE           %.6g\nRMSE          %.6g\nrel. RMSE     %.4f%% (RMSE / reference mean)\n", m.mse, m.rmse,
              100 * m.nrmse);
  std::printf("relMSE        %.6g (epsilon %g)\nSMAPE         %.4f%%\n", m.rel_mse, d.epsilon, 100 * m.smape);
  std::printf("mean bias     %.6g (%.4f%%)\nmax error     %.6g\n", m.bias, 100 * m.rel_bias, m.max_error);
  if (m.has_variance) {
    std::printf("ref. noise    %.6g mean variance; MSE corrected %.6g, rel. RMSE corrected %.4f%%\n",
                m.ref_variance_mean, m.mse_corrected, 100 * m.nrmse_corrected);
    std::printf("z-test        %llu values (%.2f%%) differ by more than %g standard errors of the reference\n",
                static_cast<unsigned long long>(m.z_outliers), 100 * m.z_fraction, d.z);
  } else {
    std::printf("z-test        n/a (the reference has no variance layer; make it with icvk reference)\n");
  }
  if (!d.heatmap.empty()) write_png(d.heatmap, a.width, a.height, error_heatmap(ta, tr, d.heatmap_scale, d.epsilon));
  if (!d.json.empty()) {
    nlohmann::json j = {{"values", m.values}, {"nonfinite", m.nonfinite}, {"mean", m.test_mean},
                        {"reference_mean", m.ref_mean}, {"mse", m.mse}, {"rmse", m.rmse}, {"rel_rmse", m.nrmse},
                        {"rel_mse", m.rel_mse}, {"epsilon", d.epsilon}, {"smape", m.smape}, {"bias", m.bias},
                        {"rel_bias", m.rel_bias}, {"max_error", m.max_error}};
    if (m.has_variance) {
      j["mse_corrected"] = m.mse_corrected;
      j["rel_rmse_corrected"] = m.nrmse_corrected;
      j["z_outliers"] = m.z_outliers;
      j["z_fraction"] = m.z_fraction;
    }
    const std::string text = j.dump(2) + "\n";
    AtomicFile f(d.json);
    f.write(text.data(), text.size());
    f.commit();
  }
  return 0;
}

}  // namespace icvk::cli
