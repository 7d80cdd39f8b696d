#include "study/study_report.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "io/atomic_file.h"
#include "study/study_analysis.h"

namespace icvk {
namespace {

void write_text(const std::filesystem::path& path, const std::string& text) {
  AtomicFile f(path);
  f.write(text.data(), text.size());
  f.commit();
}

nlohmann::json metrics_json(const ImageMetrics& m) {
  nlohmann::json j = {{"values", m.values},       {"nonfinite", m.nonfinite}, {"mean", m.test_mean},
                      {"reference_mean", m.ref_mean}, {"mse", m.mse},       {"rmse", m.rmse},
                      {"rel_rmse", m.nrmse},       {"rel_mse", m.rel_mse},   {"smape", m.smape},
                      {"bias", m.bias},            {"rel_bias", m.rel_bias}, {"max_error", m.max_error}};
  if (m.has_variance) {
    j["mse_corrected"] = m.mse_corrected;
    j["rel_rmse_corrected"] = m.nrmse_corrected;
    j["z_outliers"] = m.z_outliers;
    j["z_fraction"] = m.z_fraction;
  }
  return j;
}

nlohmann::json passes_json(const std::vector<PassTime>& passes) {
  nlohmann::json j = nlohmann::json::array();
  for (const PassTime& p : passes) j.push_back({{"name", p.name}, {"ms", p.ms}, {"count", p.dispatches}});
  return j;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::string study_slug(const std::string& name) {
  std::string s;
  for (char c : name) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '-';
  return s;
}

std::vector<std::string> study_plot_files(const StudyScene& scene) {
  const std::string slug = study_slug(scene.name);
  return {"plots/" + slug + "-error-vs-time.png", "plots/" + slug + "-indirect-error-vs-time.png",
          "plots/" + slug + "-error-vs-records.png", "plots/" + slug + "-time-per-pass.png"};
}

void write_study_csv(const std::filesystem::path& path, const StudyResults& results) {
  std::set<std::string> pass_names;
  for (const StudyScene& s : results.scenes)
    for (const StudyRun& r : s.runs) {
      for (const PassTime& p : r.passes) pass_names.insert(p.name);
      for (const PassTime& p : r.host_passes) pass_names.insert("host " + p.name);
    }
  std::ostringstream out;
  out.precision(9);
  out << "scene,method,label,knob,value,spp,accuracy,eps,budget,records,rays,fallback_pixels,wall_ms,gpu_ms,compile_ms";
  for (const char* part : {"full", "indirect", "glossy", "volume", "volume_blocks", "indirect_blocks"})
    for (const char* m : {"mse", "rmse", "rel_rmse", "rel_rmse_corrected", "rel_mse", "smape", "bias", "rel_bias",
                          "max_error", "z_fraction"})
      out << "," << part << "_" << m;
  for (const std::string& p : pass_names) out << "," << csv_field("ms " + p);
  out << "\n";
  for (const StudyScene& s : results.scenes) {
    for (const StudyRun& r : s.runs) {
      out << csv_field(s.name) << "," << r.method << "," << csv_field(r.label) << "," << r.knob << "," << r.knob_value
          << "," << r.spp << "," << r.accuracy << "," << r.error << "," << r.budget << "," << r.records << "," << r.rays << ","
          << r.fallback_pixels << "," << r.wall_ms << "," << r.gpu_ms << "," << r.compile_ms;
      for (const ImageMetrics* m : {&r.full, &r.indirect, &r.glossy, &r.volume, &r.volume_blocks, &r.indirect_blocks})
        out << "," << m->mse << "," << m->rmse << "," << m->nrmse << "," << m->nrmse_corrected << "," << m->rel_mse
            << "," << m->smape << "," << m->bias << "," << m->rel_bias << "," << m->max_error << "," << m->z_fraction;
      for (const std::string& name : pass_names) {
        double ms = 0;
        const bool host = name.rfind("host ", 0) == 0;
        const std::vector<PassTime>& list = host ? r.host_passes : r.passes;
        if (const PassTime* p = find_pass(list, host ? name.substr(5) : name)) ms = p->ms;
        out << "," << ms;
      }
      out << "\n";
    }
  }
  write_text(path, out.str());
}

void write_study_json(const std::filesystem::path& path, const StudyResults& results) {
  nlohmann::json j;
  j["device"] = results.device;
  j["version"] = results.version;
  j["command"] = results.command;
  j["quick"] = results.quick;
  j["total_s"] = results.total_s;
  j["error_measure"] =
      "relative RMSE = sqrt(MSE - mean reference variance) / mean reference value, over pixels x RGB";
  nlohmann::json cold = nlohmann::json::object();
  for (const auto& [m, ms] : results.cold_compile_ms) cold[m] = ms;
  j["cold_compile_ms"] = cold;
  j["scenes"] = nlohmann::json::array();
  for (const StudyScene& s : results.scenes) {
    nlohmann::json js = {{"name", s.name}, {"file", s.file}, {"what", s.what}, {"width", s.width},
                         {"height", s.height}, {"headline", s.headline}, {"headline_speedup", s.headline_speedup},
                         {"findings", s.findings}, {"plots", study_plot_files(s)}};
    js["reference"] = {{"file", s.reference.file}, {"spp", s.reference.spp},
                       {"rel_std_error", s.reference.rel_std_error}, {"wall_ms", s.reference.wall_ms},
                       {"reused", s.reference.reused}, {"image", s.reference.image}};
    js["runs"] = nlohmann::json::array();
    for (const StudyRun& r : s.runs) {
      js["runs"].push_back({{"method", r.method}, {"label", r.label}, {"family", r.family}, {"knob", r.knob},
                            {"value", r.knob_value}, {"spp", r.spp}, {"accuracy", r.accuracy}, {"eps", r.error},
                            {"budget", r.budget}, {"records", r.records}, {"rays", r.rays},
                            {"fallback_pixels", r.fallback_pixels}, {"surface_pixels", r.surface_pixels},
                            {"wall_ms", r.wall_ms}, {"gpu_ms", r.gpu_ms}, {"compile_ms", r.compile_ms},
                            {"passes", passes_json(r.passes)}, {"host_passes", passes_json(r.host_passes)},
                            {"full", metrics_json(r.full)}, {"indirect", metrics_json(r.indirect)},
                            {"glossy", metrics_json(r.glossy)}, {"volume", metrics_json(r.volume)},
                            {"volume_blocks", metrics_json(r.volume_blocks)},
                            {"indirect_blocks", metrics_json(r.indirect_blocks)}, {"volume_records", r.volume_records},
                            {"volume_bytes", r.volume_bytes},
                            {"error", study_error(r, ErrorPart::Full)},
                            {"indirect_error", study_error(r, ErrorPart::Indirect)},
                            {"glossy_error", study_error(r, ErrorPart::Glossy)},
                            {"volume_error", study_error(r, ErrorPart::Volume)},
                            {"volume_block_error", study_error(r, ErrorPart::VolumeBlocks)},
                            {"indirect_block_error", study_error(r, ErrorPart::IndirectBlocks)}, {"finite", r.finite},
                            {"headline", r.headline}, {"image", r.image}, {"heatmap", r.heatmap}});
    }
    j["scenes"].push_back(js);
  }
  write_text(path, j.dump(1) + "\n");
}

void write_study_html(const std::filesystem::path& path, const StudyResults& results, const std::string& plot_note) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>icvk study</title>\n<style>\n"
       "body{font-family:sans-serif;max-width:1200px;margin:2em auto;color:#222}\n"
       "table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}\n"
       "th{background:#eee}.imgs{display:flex;flex-wrap:wrap;gap:8px}.imgs figure{margin:0}\n"
       ".imgs img{image-rendering:pixelated;width:256px}.crop img{width:192px}.plots img{width:580px}\n"
       ".headline{font-size:120%;background:#eef6ee;padding:.5em;border-left:4px solid #4a4}\n</style></head><body>\n";
  h << "<h1>icvk study</h1>\n<p>" << html_escape(results.command) << "<br>device: " << html_escape(results.device)
    << ", icvk " << html_escape(results.version) << (results.quick ? ", quick sweep" : ", full sweep")
    << ", " << results.total_s << " s in all.</p>\n";
  h << "<p>Errors are relative RMSE: the RMSE over pixels and RGB against a converged path-traced reference, "
       "with the reference's own noise (its per-pixel variance) subtracted from the MSE, divided by the "
       "reference's mean. Times are wall-clock times of whole renders with warm pipelines; the first "
       "dispatch's compile time is listed separately. Results are in results.csv and results.json.</p>\n"
       "<p>Every image estimates the radiance through the pixel centres: the cache's passes see each pixel "
       "through the centre (its G-buffer), so the reference and the path tracer's runs do too, and the "
       "comparison does not count the cache's missing anti-aliasing as error. The headline speaks of the "
       "indirect light, which is what the cache computes; both methods estimate emission and direct light "
       "the same way.</p>\n";
  if (!plot_note.empty()) h << "<p><b>Plots:</b> " << html_escape(plot_note) << "</p>\n";
  h << "<h2>Cold start</h2>\n<p>Pipeline compilation at first dispatch: a cheap render's (the path tracer at 1 spp; caches at a = 1 with their 16-spp direct pass) wall time the first time "
       "minus the same render's the second time (with Mesa's on-disk shader cache as it was).</p>\n"
       "<table><tr><th>method</th><th>ms</th></tr>\n";
  for (const auto& [m, ms] : results.cold_compile_ms) h << "<tr><td>" << m << "</td><td>" << ms << "</td></tr>\n";
  h << "</table>\n";
  for (const StudyScene& s : results.scenes) {
    h << "<h2>" << html_escape(s.name) << "</h2>\n<p>" << html_escape(s.file) << ", " << s.width << "x" << s.height;
    if (!s.what.empty()) h << ". " << html_escape(s.what);
    h << "</p>\n<p>Reference: " << s.reference.spp << " spp, relative standard error "
      << 100 * s.reference.rel_std_error << " %, " << s.reference.wall_ms / 1e3 << " s"
      << (s.reference.reused ? " (reused)" : "") << ".</p>\n";
    if (!s.headline.empty()) h << "<p class=\"headline\">" << html_escape(s.headline) << "</p>\n";
    h << "<ul>\n";
    for (const std::string& f : s.findings) h << "<li>" << html_escape(f) << "</li>\n";
    h << "</ul>\n<div class=\"plots\">\n";
    for (const std::string& p : study_plot_files(s))
      if (std::filesystem::exists(path.parent_path() / p)) h << "<img src=\"" << p << "\" alt=\"" << p << "\">\n";
    h << "</div>\n<h3>Images</h3>\n<div class=\"imgs\">\n";
    if (!s.reference.image.empty())
      h << "<figure><img src=\"" << s.reference.image << "\"><figcaption>reference</figcaption></figure>\n";
    for (const StudyRun& r : s.runs) {
      if (r.image.empty()) continue;
      char caption[160];
      std::snprintf(caption, sizeof caption, "%s, %.2f s, %.2f %%", r.method.c_str(), r.wall_ms / 1e3,
                    100 * study_error(r, ErrorPart::Full));
      h << "<figure><img src=\"" << r.image << "\"><figcaption>" << html_escape(caption) << "</figcaption></figure>\n";
      if (!r.heatmap.empty())
        h << "<figure><img src=\"" << r.heatmap << "\"><figcaption>" << r.method
          << " relative error (0 to 50 %)</figcaption></figure>\n";
    }
    h << "</div>\n";
    if (!s.crop_images.empty()) {
      h << "<h3>Crops</h3>\n<div class=\"imgs crop\">\n";
      for (const std::string& c : s.crop_images) {
        const size_t bar = c.find('|');
        h << "<figure><img src=\"" << c.substr(bar + 1) << "\"><figcaption>" << html_escape(c.substr(0, bar))
          << "</figcaption></figure>\n";
      }
      h << "</div>\n";
    }
    h << "<h3>Runs</h3>\n<table><tr><th>method</th><th>setting</th><th>records</th><th>wall s</th><th>GPU s</th>"
         "<th>rel. RMSE</th><th>indirect rel. RMSE</th><th>relMSE</th><th>SMAPE</th><th>bias</th><th>z &gt; 3</th>"
         "<th>fallback px</th></tr>\n";
    for (const StudyRun& r : s.runs) {
      char row[512];
      std::snprintf(row, sizeof row,
                    "<tr><td style=\"text-align:left\">%s</td><td>%s %g</td><td>%llu</td><td>%.3f</td><td>%.3f</td>"
                    "<td>%.3f %%</td><td>%.3f %%</td><td>%.5f</td><td>%.3f %%</td><td>%+.3f %%</td><td>%.1f %%</td>"
                    "<td>%llu</td></tr>\n",
                    r.method.c_str(), r.knob.c_str(), r.knob_value, static_cast<unsigned long long>(r.records),
                    r.wall_ms / 1e3, r.gpu_ms / 1e3, 100 * study_error(r, ErrorPart::Full),
                    100 * study_error(r, ErrorPart::Indirect), r.full.rel_mse, 100 * r.full.smape,
                    100 * r.full.rel_bias, 100 * r.full.z_fraction, static_cast<unsigned long long>(r.fallback_pixels));
      h << row;
    }
    h << "</table>\n";
  }
  h << "</body></html>\n";
  write_text(path, h.str());
}

}  // namespace icvk
