// `icvk cache info FILE`: what a cache file holds (format, scene, settings, camera, records per
// level, radius, ellipse, irradiance and gradient statistics; for radiance records their order,
// memory and light per band). `icvk cache dump FILE --csv`: one row per record with every field of
// gpu::IcRecord and, for radiance records, every coefficient, for users' own plots. Neither needs
// a GPU.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "commands.h"
#include "ic/cache_compat.h"
#include "ic/cache_file.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "shared/ic_common.h"
#include "shared/hsh.h"
#include "shared/ic_horizon.h"
#include "shared/rc_layout.h"
#include "study/reference.h"

namespace icvk::cli {
namespace {

double luminance(const glm::vec3& c) { return 0.2126 * double(c.x) + 0.7152 * double(c.y) + 0.0722 * double(c.z); }

// The luminance gradient: the per-channel gradients weighted like the channels.
double gradient_magnitude(const glm::vec3& r, const glm::vec3& g, const glm::vec3& b) {
  const glm::dvec3 v = 0.2126 * glm::dvec3(r) + 0.7152 * glm::dvec3(g) + 0.0722 * glm::dvec3(b);
  return glm::length(v);
}

struct Summary {
  double min = 0.0, median = 0.0, mean = 0.0, max = 0.0;
};

Summary summarize(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  const size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  for (double x : v) s.mean += x;
  s.mean /= double(n);
  return s;
}

void print_summary(const char* name, const std::vector<double>& values) {
  const Summary s = summarize(values);
  std::printf("%-26s %12.6g %12.6g %12.6g %12.6g\n", name, s.min, s.median, s.mean, s.max);
}

// The name of a k_ic_hessian_* code (CacheFileSettings::hessian), as --hessian spells it.
std::string hessian_variant_name(uint32_t code) {
  switch (code) {
    case gpu::k_ic_hessian_none: return "none";
    case gpu::k_ic_hessian_occlusion: return hessian_name(IcHessian::Occlusion);
    case gpu::k_ic_hessian_radiometric: return hessian_name(IcHessian::Radiometric);
    case gpu::k_ic_hessian_geometric: return hessian_name(IcHessian::Geometric);
  }
  return "unknown (" + std::to_string(code) + ")";
}

// Radiance records: the order, the memory their coefficients take, and per band l the share of
// the light's energy (the luminance coefficients' squares summed over m, over all bands' sum):
// how much of the incident light is detail that a lower order would drop.
void print_radiance_records(const CacheFile& f) {
  const uint32_t order = f.rc_order, count = gpu::hsh_count(order);
  const size_t floats = cache_coefficient_floats(order);
  std::printf("radiance     order %u: %u coefficients per record, %zu bytes of coefficients each, %.2f MiB in all\n",
              order, count, 4 * floats, double(4 * floats * f.records.size()) / (1024.0 * 1024.0));
  std::vector<double> band(order, 0.0);
  for (size_t i = 0; i < f.records.size(); ++i)
    for (uint32_t c = 0; c < count; ++c) {
      const float* k = f.coefficients.data() + i * floats + size_t{c} * gpu::k_rc_coefficient_floats;
      const double mu = luminance(glm::vec3(k[0], k[1], k[2]));  // RcCoefficient::mu first
      band[size_t(gpu::hsh_band(c))] += mu * mu;
    }
  double all = 0.0;
  for (double e : band) all += e;
  std::printf("             light per band");
  for (uint32_t l = 0; l < order; ++l) std::printf(" %u: %.3g%%", l, all > 0.0 ? 100.0 * band[l] / all : 0.0);
  std::printf("\n");
}

void print_info(const std::string& path, const CacheFile& f) {
  const CacheFileSettings& s = f.settings;
  const Camera& c = f.camera;
  std::printf("file         %s\n", path.c_str());
  std::printf("format       version %u, written by icvk %s\n", f.version, f.icvk_version.c_str());
  std::printf("scene hash   %s\n", hex_key(f.scene_hash).c_str());
  std::printf("origin       %.17g %.17g %.17g\n", f.origin.x, f.origin.y, f.origin.z);
  std::printf("camera       position %g %g %g, forward %g %g %g, up %g %g %g, fov %g deg, image %ux%u\n",
              double(c.position.x), double(c.position.y), double(c.position.z), double(c.forward.x),
              double(c.forward.y), double(c.forward.z), double(c.up.x), double(c.up.y), double(c.up.z),
              double(c.vertical_fov_deg), c.width, c.height);
  std::printf("settings     %s metric, a = %g, %u rays (%ux%u strata), %u gather bounces (max depth %u, "
              "roulette from %u)\n",
              metric_name(s.metric), double(s.accuracy), s.rays, s.strata_m, s.strata_n, s.bounces, s.max_depth,
              s.rr_start_depth);
  std::printf("             footprint %g..%g px, coverage %g, world radius %g..%g of the scene size\n",
              double(s.min_px), double(s.max_px), double(s.coverage_threshold), double(s.world_min_fraction),
              double(s.world_max_fraction));
  if (s.metric == IcMetric::Hessian)
    std::printf("             hessian %s, error %g, max aspect %g\n", hessian_variant_name(s.hessian).c_str(),
                double(s.error), double(s.max_aspect));
  std::printf("flags        %s\n", describe_flags(s.flags).c_str());
  std::printf("records      %zu\n", f.records.size());
  if (f.rc_order) print_radiance_records(f);

  std::map<uint32_t, size_t> levels;
  size_t zero = 0, limited = 0, capped = 0, min_clamped = 0, max_clamped = 0, neighbor = 0, aspect = 0, geometric = 0;
  std::vector<double> radius, radius_v, ratio, harmonic, lum, rot, trans, rel_error, samples, supersampled;
  size_t leak_blocked = 0;  // records with an obstacle in some sector (shared/ic_horizon.h)
  for (const gpu::IcRecord& r : f.records) {
    ++levels[r.level_flags & gpu::k_ic_level_mask];
    limited += (r.level_flags & gpu::k_ic_record_gradient_limited) != 0;
    capped += (r.level_flags & gpu::k_ic_record_gradient_capped) != 0;
    min_clamped += (r.level_flags & gpu::k_ic_record_min_clamped) != 0;
    max_clamped += (r.level_flags & gpu::k_ic_record_max_clamped) != 0;
    neighbor += (r.level_flags & gpu::k_ic_record_neighbor_clamped) != 0;
    aspect += (r.level_flags & gpu::k_ic_record_aspect_clamped) != 0;
    geometric += (r.level_flags & gpu::k_ic_record_geometric) != 0;
    radius.push_back(double(r.radius));
    radius_v.push_back(double(r.radius_v));
    ratio.push_back(double(r.radius_v) / double(r.radius));  // radius > 0: the reader checked
    harmonic.push_back(double(r.harmonic_distance));
    const double l = luminance(r.irradiance);
    lum.push_back(l);
    zero += l == 0.0;
    rot.push_back(gradient_magnitude(r.rot_grad_r, r.rot_grad_g, r.rot_grad_b));
    trans.push_back(gradient_magnitude(r.trans_grad_r, r.trans_grad_g, r.trans_grad_b));
    rel_error.push_back(100.0 * double(r.rel_error));
    samples.push_back(double(r.samples));
    supersampled.push_back(double(r.supersampled));
    bool any = false;
    for (uint32_t sector = 0; sector < 8; ++sector)
      any = any || gpu::ic_horizon_is_obstacle(gpu::ic_horizon_reach(r.horizon, sector)) ||
            gpu::ic_horizon_is_obstacle(gpu::ic_horizon_reach(r.overhead, sector));
    leak_blocked += any;
  }
  for (const auto& [level, count] : levels) std::printf("  level %-4u %10zu\n", level, count);
  if (f.records.empty()) return;
  std::printf("fix-ups      %zu gradient-limited, %zu gradient-capped, %zu raised to the minimum radius, "
              "%zu lowered to the maximum, %zu neighbour-clamped, %zu aspect-clamped, %zu geometric-Hessian\n",
              limited, capped, min_clamped, max_clamped, neighbor, aspect, geometric);
  std::printf("%-26s %12s %12s %12s %12s\n", "", "min", "median", "mean", "max");
  print_summary("radius", radius);
  print_summary("radius_v", radius_v);
  print_summary("aspect (radius_v/radius)", ratio);
  print_summary("harmonic distance", harmonic);
  print_summary("irradiance (luminance)", lum);
  print_summary("|rotational gradient|", rot);
  print_summary("|translational gradient|", trans);
  print_summary("record error % (estimated)", rel_error);
  print_summary("gather samples", samples);
  print_summary("super-sampled strata", supersampled);
  std::printf("leak control %zu of %zu records see an obstacle in some sector\n", leak_blocked, f.records.size());
  std::printf("zero irradiance %zu of %zu records\n", zero, f.records.size());
}

// The CSV: "index", every field of gpu::IcRecord in types.h order (vec3 fields as name_x, name_y,
// name_z; the uvec4 leak-control reaches as their eight sectors, name_0 .. name_7), then "level"
// (the low 8 bits of level_flags). From the X-macro, so new fields appear.
void add_header(std::string& out, const char* name, int components) {
  static const char* k_axes[] = {"_x", "_y", "_z", "_w"};
  if (components == 8) {
    for (int i = 0; i < 8; ++i) out += std::string(",") + name + "_" + std::to_string(i);
    return;
  }
  for (int i = 0; i < components; ++i) out += std::string(",") + name + (components > 1 ? k_axes[i] : "");
}
void add_value(std::string& out, float v) {
  char text[32];
  std::snprintf(text, sizeof text, ",%.9g", double(v));
  out += text;
}
void add_value(std::string& out, uint32_t v) { out += "," + std::to_string(v); }
void add_value(std::string& out, const glm::vec3& v) {
  for (int i = 0; i < 3; ++i) add_value(out, v[i]);
}
// Eight half-float reaches (shared/ic_horizon.h), each over the record's harmonic distance.
void add_value(std::string& out, const glm::uvec4& packed) {
  for (uint32_t s = 0; s < 8; ++s) add_value(out, gpu::ic_horizon_reach(packed, s));
}
template <class T>
constexpr int components() {
  return std::is_same_v<T, glm::uvec4> ? 8 : static_cast<int>(sizeof(T) / 4);
}

std::string csv(const CacheFile& f) {
  std::string out = "index";
#define ICVK_CSV_HEADER(type, name) add_header(out, #name, components<decltype(gpu::IcRecord::name)>());
  ICVK_FIELDS_IcRecord(ICVK_CSV_HEADER)
#undef ICVK_CSV_HEADER
  out += ",level";
  // Radiance records: each coefficient H_l^m's fields (RcCoefficient), per channel.
  static const char* k_parts[] = {"mu", "trans_x", "trans_y", "rot_x", "rot_y"};
  static const char* k_channels[] = {"_r", "_g", "_b"};
  const uint32_t count = gpu::hsh_count(f.rc_order);
  for (uint32_t c = 0; c < count; ++c) {
    const int l = gpu::hsh_band(c), m = int(c) - l * (l + 1);
    for (const char* part : k_parts)
      for (const char* channel : k_channels)
        out += ",hsh_" + std::to_string(l) + "_" + std::to_string(m) + "_" + part + channel;
  }
  out += "\n";
  const size_t floats = cache_coefficient_floats(f.rc_order);
  for (size_t i = 0; i < f.records.size(); ++i) {
    const gpu::IcRecord& r = f.records[i];
    out += std::to_string(i);
#define ICVK_CSV_VALUE(type, name) add_value(out, r.name);
    ICVK_FIELDS_IcRecord(ICVK_CSV_VALUE)
#undef ICVK_CSV_VALUE
    out += "," + std::to_string(r.level_flags & gpu::k_ic_level_mask);
    for (size_t k = 0; k < floats; ++k) add_value(out, f.coefficients[i * floats + k]);
    out += "\n";
  }
  return out;
}

}  // namespace

CLI::App* add_cache_command(CLI::App& app, CacheCliOptions& c) {
  CLI::App* cmd =
      app.add_subcommand("cache", "Cache files (icvk render --cache-out), irradiance or radiance records: info and CSV dump");
  CLI::App* info = cmd->add_subcommand("info", "Format, scene hash, settings, camera and record statistics of a cache file");
  info->add_option("FILE", c.file, "Cache file")->required();
  info->callback([&c] { c.action = "info"; });
  CLI::App* dump = cmd->add_subcommand("dump", "Every record of a cache file, one row each");
  dump->add_option("FILE", c.file, "Cache file")->required();
  dump->add_flag("--csv", c.csv,
                 "As CSV: index, every field of the record (vec3 as _x _y _z), level; radiance records also every "
                 "coefficient (hsh_l_m_part_channel)")
      ->required();
  dump->add_option("-o,--output", c.output, "Write to this file instead of stdout");
  dump->callback([&c] { c.action = "dump"; });
  cmd->require_subcommand(1);
  return cmd;
}

int run_cache(const GlobalOptions&, const CacheCliOptions& c) {
  if (c.action == "dump" && !c.output.empty()) check_writable(c.output);
  const CacheFile f = read_cache_file(c.file);
  if (c.action == "info") {
    print_info(c.file, f);
    return 0;
  }
  const std::string text = csv(f);
  if (c.output.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return std::fflush(stdout) == 0 ? 0 : 1;
  }
  AtomicFile out(c.output);
  out.write(text.data(), text.size());
  out.commit();
  return 0;
}

}  // namespace icvk::cli
