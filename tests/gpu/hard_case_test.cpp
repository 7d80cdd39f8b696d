// The hard-case stability suite (issue #5): small scenes where irradiance caches break, listed in
// assets/scenes/hard/cases.json (format: assets/scenes/hard/README.md; figures: docs/hard-cases.md).
// Each case is its own test. It renders the scene with the path tracer and with the cache, and
// checks that
//   - every float of both renders is finite: image, AOVs, the cache's images and every field of
//     every record (depth may be +inf where a camera ray escapes, never NaN);
//   - the fraction of surface pixels that took the fallback is at most the case's bound;
//   - |mean(ic) - mean(pt)| / max(mean(pt), floor) is within the case's bound, for the image and
//     (where the manifest gives one) for the indirect component; means are over pixels and
//     channels;
//   - a case marked "black" gives exactly 0 everywhere, in both renders;
// and, through ICVK_GPU_TIMEOUT_S (ctest sets 120 s), that nothing hangs.
//
// ICVK_HARD_CASE_SEED=k renders with other seeds (the bounds were measured over several).
#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "methods/renderer.h"
#include "scene/scene_loader.h"
#include "support/gpu_env.h"

namespace icvk::test {
namespace {

namespace fs = std::filesystem;

const fs::path k_hard_dir = fs::path(ICVK_SOURCE_DIR) / "assets" / "scenes" / "hard";

struct HardCase {
  std::string name;   // as in the manifest ("corner-90")
  std::string scene;  // file name relative to assets/scenes/hard
  std::string what;
  uint32_t width = 0, height = 0;
  uint32_t pt_spp = 0;
  uint32_t ic_spp = 16;  // the cache's direct pass, samples per pixel
  IcSettings ic;
  double image_bound = 0.0;
  std::optional<double> indirect_bound;
  double floor = 0.0;  // absolute floor of the bias's denominator (radiance)
  double fallback_bound = 0.0;
  bool black = false;
  std::optional<std::pair<double, double>> pt_image_mean;  // where the answer is known
  std::optional<double> max_mean;                         // absolute ceiling on both image means
  std::optional<std::array<uint32_t, 4>> region;          // [x0, y0, x1, y1) with its own bound
  double region_bound = 0.0;
};

// gtest prints the parameter of a failing test: its name, not its bytes.
void PrintTo(const HardCase& c, std::ostream* os) { *os << c.name; }

// The manifest's "ic" object: the settings a case changes from IcSettings' defaults.
void read_ic(const nlohmann::json& j, HardCase& c) {
  for (const auto& [key, v] : j.items()) {
    if (key == "spp") c.ic_spp = v.get<uint32_t>();
    else if (key == "accuracy") c.ic.accuracy = v.get<float>();
    else if (key == "rays") c.ic.rays = v.get<uint32_t>();
    else if (key == "min_px") c.ic.min_px = v.get<float>();
    else if (key == "max_px") c.ic.max_px = v.get<float>();
    else if (key == "neighbor_clamp") c.ic.neighbor_clamp = v.get<bool>();
    else throw std::runtime_error("cases.json: " + c.name + ": unknown ic setting '" + key + "'");
  }
}

HardCase read_case(const nlohmann::json& j) {
  HardCase c;
  c.name = j.at("name").get<std::string>();
  c.scene = j.at("scene").get<std::string>();
  c.what = j.at("what").get<std::string>();
  c.width = j.at("resolution").at(0).get<uint32_t>();
  c.height = j.at("resolution").at(1).get<uint32_t>();
  c.pt_spp = j.at("pt_spp").get<uint32_t>();
  if (j.contains("ic")) read_ic(j.at("ic"), c);
  const nlohmann::json& bias = j.at("bias_bound");
  c.image_bound = bias.at("image").get<double>();
  if (bias.contains("indirect") && !bias.at("indirect").is_null()) c.indirect_bound = bias.at("indirect").get<double>();
  c.floor = j.at("floor").get<double>();
  c.fallback_bound = j.at("fallback_bound").get<double>();
  c.black = j.value("black", false);
  if (j.contains("pt_image_mean"))
    c.pt_image_mean = std::make_pair(j.at("pt_image_mean").at(0).get<double>(), j.at("pt_image_mean").at(1).get<double>());
  if (j.contains("max_mean")) c.max_mean = j.at("max_mean").get<double>();
  if (j.contains("region")) {
    c.region = j.at("region").get<std::array<uint32_t, 4>>();
    c.region_bound = j.at("region_bound").get<double>();
  }
  return c;
}

// Read when the tests are registered; a broken manifest gives no cases, and the manifest test
// below then fails with the reason.
std::vector<HardCase> load_cases(std::string* error = nullptr) {
  try {
    std::ifstream in(k_hard_dir / "cases.json");
    if (!in) throw std::runtime_error("cannot open " + (k_hard_dir / "cases.json").string());
    const nlohmann::json doc = nlohmann::json::parse(in);
    std::vector<HardCase> cases;
    for (const nlohmann::json& j : doc.at("cases")) cases.push_back(read_case(j));
    return cases;
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return {};
  }
}

uint32_t seed_offset() {
  const char* s = std::getenv("ICVK_HARD_CASE_SEED");
  return s ? static_cast<uint32_t>(std::strtoul(s, nullptr, 10)) : 0u;
}

// --- finiteness ----------------------------------------------------------------------------------

bool finite(float v) { return std::isfinite(v); }
bool finite(const glm::vec3& v) { return finite(v.x) && finite(v.y) && finite(v.z); }

void check_field(const char* name, float v, std::string& bad) {
  if (!finite(v)) bad += std::string(" ") + name;
}
void check_field(const char* name, const glm::vec3& v, std::string& bad) {
  if (!finite(v)) bad += std::string(" ") + name;
}
void check_field(const char*, uint32_t, std::string&) {}

// Every field of every record (the struct's own field list, so a new field is checked too).
void expect_finite_records(const std::vector<gpu::IcRecord>& records) {
  for (const gpu::IcRecord& r : records) {
    std::string bad;
#define ICVK_HARD_CHECK_FIELD(type, name) check_field(#name, r.name, bad);
    ICVK_FIELDS_IcRecord(ICVK_HARD_CHECK_FIELD)
#undef ICVK_HARD_CHECK_FIELD
    ASSERT_TRUE(bad.empty()) << "record at pixel " << r.site << ": not finite:" << bad;
    ASSERT_GT(r.radius, 0.0f) << "record at pixel " << r.site;
    ASSERT_TRUE(r.irradiance.x >= 0.0f && r.irradiance.y >= 0.0f && r.irradiance.z >= 0.0f)
        << "record at pixel " << r.site;
  }
}

void expect_finite(const std::vector<float>& image, const char* what, const char* method) {
  for (size_t i = 0; i < image.size(); ++i) ASSERT_TRUE(finite(image[i])) << method << " " << what << "[" << i << "]";
}

void expect_finite_aovs(const RenderResult& r, const char* method) {
  expect_finite(r.color, "color", method);
  expect_finite(r.direct, "direct", method);
  expect_finite(r.indirect, "indirect", method);
  expect_finite(r.albedo, "albedo", method);
  expect_finite(r.normal, "normal", method);
  // +inf marks a camera ray that escaped; NaN and -inf are never right.
  for (size_t i = 0; i < r.depth.size(); ++i)
    ASSERT_TRUE(r.depth[i] > 0.0f) << method << " depth[" << i << "] = " << r.depth[i];
  expect_finite(r.ic_irradiance, "ic irradiance", method);
  expect_finite(r.ic_coverage, "ic coverage", method);
  expect_finite(r.ic_overlay, "ic overlay", method);
}

void expect_all_zero(const std::vector<float>& image, const char* what, const char* method) {
  for (size_t i = 0; i < image.size(); ++i) ASSERT_EQ(image[i], 0.0f) << method << " " << what << "[" << i << "]";
}

// --- the measures --------------------------------------------------------------------------------

double image_mean(const std::vector<float>& rgb) {
  double sum = 0.0;
  for (float v : rgb) sum += v;
  return rgb.empty() ? 0.0 : sum / double(rgb.size());
}

// The mean over the pixels of [x0, x1) x [y0, y1) and their channels.
double region_mean(const std::vector<float>& rgb, uint32_t width, const std::array<uint32_t, 4>& r) {
  double sum = 0.0;
  for (uint32_t y = r[1]; y < r[3]; ++y)
    for (uint32_t x = r[0]; x < r[2]; ++x)
      for (int k = 0; k < 3; ++k) sum += rgb[3 * (size_t{y} * width + x) + size_t(k)];
  return sum / (3.0 * double(r[2] - r[0]) * double(r[3] - r[1]));
}

double relative_bias(double ic, double pt, double floor) { return std::fabs(ic - pt) / std::max(pt, floor); }

class HardCaseTest : public GpuTest, public ::testing::WithParamInterface<HardCase> {
 protected:
  RenderResult render(const Scene& scene, RenderMethod method, uint32_t spp, uint32_t seed, bool hessian = false) {
    const HardCase& c = GetParam();
    RenderOptions o = default_render_options(scene);
    o.method = method;
    o.width = c.width;
    o.height = c.height;
    o.spp = spp;
    o.seed = seed;
    o.ic = c.ic;
    // Hessian records (issue #6): the case's settings with the Hessian metric and its own defaults
    // (its pixel clamps replace a case's split-sphere ones).
    if (hessian) use_metric(o.ic, IcMetric::Hessian);
    // The cache's direct pass sees pixel centres (the G-buffer's points): so does the reference, or
    // the anti-aliasing at edges (of a lamp in view: 3 % of the image) would count as cache bias.
    o.pixel_centres = true;
    return render_gpu(ctx(), pipelines(), scene, o);
  }
  void check_cache(const Scene& scene, const RenderResult& pt, uint32_t seed, bool hessian);
};

void HardCaseTest::check_cache(const Scene& scene, const RenderResult& pt, uint32_t seed, bool hessian) {
  const HardCase& c = GetParam();
  const RenderResult ic = render(scene, RenderMethod::IrradianceCache, c.ic_spp, seed + 1, hessian);

  expect_finite_aovs(ic, hessian ? "ic hessian" : "ic");
  expect_finite_records(ic.ic_records);
  if (HasFatalFailure()) return;

  const double fallback =
      ic.ic.surface_pixels ? double(ic.ic.fallback_pixels) / double(ic.ic.surface_pixels) : 0.0;
  const double pt_image = image_mean(pt.color), ic_image = image_mean(ic.color);
  const double pt_indirect = image_mean(pt.indirect), ic_indirect = image_mean(ic.indirect);
  const double image_bias = relative_bias(ic_image, pt_image, c.floor);
  const double indirect_bias = relative_bias(ic_indirect, pt_indirect, c.floor);
  std::printf("[hard%s] %-22s records %5u  fallback %4u / %4u (%.4f)  image pt %.5g ic %.5g bias %.4f  "
              "indirect pt %.5g ic %.5g bias %.4f  ms pt %.0f ic %.0f\n",
              hessian ? " hessian" : "", c.name.c_str(), ic.ic.records, ic.ic.fallback_pixels, ic.ic.surface_pixels, fallback, pt_image,
              ic_image, image_bias, pt_indirect, ic_indirect, indirect_bias, pt.wall_ms, ic.wall_ms);
  RecordProperty(std::string(hessian ? "hessian_" : "") + "records", std::to_string(ic.ic.records));
  RecordProperty(std::string(hessian ? "hessian_" : "") + "fallback_fraction", std::to_string(fallback));
  RecordProperty(std::string(hessian ? "hessian_" : "") + "image_bias", std::to_string(image_bias));
  RecordProperty(std::string(hessian ? "hessian_" : "") + "indirect_bias", std::to_string(indirect_bias));

  EXPECT_LE(fallback, c.fallback_bound) << ic.ic.fallback_pixels << " fallback pixels of " << ic.ic.surface_pixels;
  EXPECT_LE(image_bias, c.image_bound) << "image mean: pt " << pt_image << ", ic " << ic_image;
  if (c.indirect_bound) {
    EXPECT_LE(indirect_bias, *c.indirect_bound) << "indirect mean: pt " << pt_indirect << ", ic " << ic_indirect;
  }
  if (c.pt_image_mean) {
    EXPECT_GE(pt_image, c.pt_image_mean->first) << "the path tracer's own image mean";
    EXPECT_LE(pt_image, c.pt_image_mean->second) << "the path tracer's own image mean";
  }
  if (c.max_mean) {
    EXPECT_LE(pt_image, *c.max_mean) << "pt image mean";
    EXPECT_LE(ic_image, *c.max_mean) << "ic image mean";
  }
  if (c.region) {
    const double pt_r = region_mean(pt.color, c.width, *c.region), ic_r = region_mean(ic.color, c.width, *c.region);
    const double region_bias = relative_bias(ic_r, pt_r, c.floor);
    std::printf("[hard] %-22s region: pt %.5g ic %.5g bias %.4f\n", c.name.c_str(), pt_r, ic_r, region_bias);
    RecordProperty(std::string(hessian ? "hessian_" : "") + "region_bias", std::to_string(region_bias));
    EXPECT_LE(region_bias, c.region_bound) << "region mean: pt " << pt_r << ", ic " << ic_r;
  }
  if (c.black) {
    for (const RenderResult* r : {&pt, &ic}) {
      const char* method = r == &pt ? "pt" : "ic";
      expect_all_zero(r->color, "color", method);
      expect_all_zero(r->direct, "direct", method);
      expect_all_zero(r->indirect, "indirect", method);
    }
    expect_all_zero(ic.ic_irradiance, "ic irradiance", "ic");
    for (const gpu::IcRecord& r : ic.ic_records) ASSERT_EQ(glm::length(r.irradiance), 0.0f) << "record " << r.site;
  }
}

// Split-sphere records, then Hessian records (issue #6: finite, ellipses, and as near the path
// tracer) under the same bounds, against one path-traced render: one test per case, so that the
// reference is traced once (the suite's time, docs/reliability.md).
TEST_P(HardCaseTest, FiniteBoundedAndNearThePathTracer) {
  const HardCase& c = GetParam();
  const Scene scene = load_scene(k_hard_dir / c.scene);
  const uint32_t seed = 1 + 2 * seed_offset();
  const RenderResult pt = render(scene, RenderMethod::PathTrace, c.pt_spp, seed);
  expect_finite_aovs(pt, "pt");
  if (HasFatalFailure()) return;
  for (bool hessian : {false, true}) {
    SCOPED_TRACE(hessian ? "Hessian records" : "split-sphere records");
    check_cache(scene, pt, seed, hessian);
    if (HasFatalFailure()) return;
  }
}

std::string case_test_name(const ::testing::TestParamInfo<HardCase>& info) {
  std::string n = info.param.name;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Hard, HardCaseTest, ::testing::ValuesIn(load_cases()), case_test_name);

// The manifest itself: it reads, lists the cases (at least 15), and every scene it names
// exists and loads. Bounds must be able to fail: none is 1 or more, and no floor hides a scene.
TEST(HardCaseManifest, ListsAtLeastFifteenLoadableCasesWithBoundsThatCanFail) {
  std::string error;
  const std::vector<HardCase> cases = load_cases(&error);
  ASSERT_TRUE(error.empty()) << error;
  EXPECT_GE(cases.size(), 15u);
  for (const HardCase& c : cases) {
    EXPECT_NO_THROW(load_scene(k_hard_dir / c.scene)) << c.name;
    EXPECT_TRUE(c.width > 0 && c.height > 0 && c.width * c.height <= 128u * 128u) << c.name << ": keep it small";
    EXPECT_TRUE(c.image_bound >= 0.0 && c.image_bound < 1.0) << c.name;
    if (c.indirect_bound) {
      EXPECT_TRUE(*c.indirect_bound >= 0.0 && *c.indirect_bound < 1.0) << c.name;
    }
    EXPECT_TRUE(c.fallback_bound >= 0.0 && c.fallback_bound < 1.0) << c.name;
    EXPECT_GT(c.floor, 0.0) << c.name;
    EXPECT_FALSE(c.what.empty()) << c.name;
    if (c.region) {
      const std::array<uint32_t, 4>& r = *c.region;
      EXPECT_TRUE(r[0] < r[2] && r[1] < r[3] && r[2] <= c.width && r[3] <= c.height) << c.name << ": region";
    }
  }
}

}  // namespace
}  // namespace icvk::test
