// The study's CPU pieces: image metrics, batch-means variance, the path tracer's time-error curve,
// the record-budget search, the reference file and the study's output files.
#include <gtest/gtest.h>

#include <algorithm>

#include <tuple>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/image_io.h"
#include "metrics/image_metrics.h"
#include "render/render_output.h"
#include "study/reference.h"
#include "study/study_analysis.h"
#include "study/study_methods.h"
#include "study/study_report.h"

namespace icvk {
namespace {

namespace fs = std::filesystem;

TEST(ImageMetrics, MatchHandComputedValues) {
  // Two pixels, one channel: a = (1, 3), r = (2, 2).
  const std::vector<float> a{1, 3}, r{2, 2}, var{0.01f, 4.0f};
  const ImageMetrics m = compare_images({&a, 2, 1, 1}, {&r, 2, 1, 1}, &var, {0.5, 3.0, {}});
  EXPECT_EQ(m.values, 2u);
  EXPECT_DOUBLE_EQ(m.mse, 1.0);
  EXPECT_DOUBLE_EQ(m.rmse, 1.0);
  EXPECT_DOUBLE_EQ(m.nrmse, 0.5);
  EXPECT_DOUBLE_EQ(m.rel_mse, 1.0 / 4.5);
  EXPECT_DOUBLE_EQ(m.smape, (2.0 / 3.0 + 2.0 / 5.0) / 2.0);
  EXPECT_DOUBLE_EQ(m.bias, 0.0);
  EXPECT_DOUBLE_EQ(m.max_error, 1.0);
  // Noise correction: mean variance (0.01 + 4) / 2 taken off the MSE.
  EXPECT_NEAR(m.ref_variance_mean, 2.005, 1e-7);
  EXPECT_DOUBLE_EQ(m.mse_corrected, 0.0);  // clamped: the reference is noisier than the difference
  // z-test: |d| = 1 > 3 * 0.1 for the first value only; 1 < 3 * 2 for the second.
  EXPECT_EQ(m.z_outliers, 1u);
  EXPECT_DOUBLE_EQ(m.z_fraction, 0.5);
}

TEST(ImageMetrics, CropSelectsTheWindowAndBadShapesAreErrors) {
  // 3x2 RGB images; the test image differs only at pixel (2, 1).
  std::vector<float> r(18, 1.0f), a = r;
  a[(1 * 3 + 2) * 3 + 1] = 2.0f;
  const ImageRef ta{&a, 3, 2, 3}, tr{&r, 3, 2, 3};
  EXPECT_DOUBLE_EQ(compare_images(ta, tr, nullptr, {1e-2, 3, Crop{0, 0, 2, 2}}).mse, 0.0);
  EXPECT_DOUBLE_EQ(compare_images(ta, tr, nullptr, {1e-2, 3, Crop{2, 1, 1, 1}}).mse, 1.0 / 3.0);
  EXPECT_THROW(compare_images(ta, tr, nullptr, {1e-2, 3, Crop{2, 1, 2, 1}}), std::invalid_argument);
  const std::vector<float> small(9, 1.0f);
  EXPECT_THROW(compare_images({&small, 3, 1, 3}, tr, nullptr), std::invalid_argument);
  EXPECT_THROW(compare_images({&small, 3, 2, 3}, tr, nullptr), std::invalid_argument);  // 9 values, not 18
  EXPECT_FALSE(compare_images(ta, tr, nullptr).has_variance);
}

TEST(ImageMetrics, NonFiniteValuesAreCountedAndLeftOut) {
  const std::vector<float> a{NAN, 1.0f, INFINITY}, r{1.0f, 1.0f, 1.0f};
  const ImageMetrics m = compare_images({&a, 3, 1, 1}, {&r, 3, 1, 1}, nullptr);
  EXPECT_EQ(m.nonfinite, 2u);
  EXPECT_EQ(m.values, 1u);
  EXPECT_DOUBLE_EQ(m.mse, 0.0);
  const std::vector<float> heat = error_heatmap({&a, 3, 1, 1}, {&r, 3, 1, 1}, 0.5);
  EXPECT_EQ(heat[0], 1.0f);  // magenta
  EXPECT_EQ(heat[1], 0.0f);
  EXPECT_EQ(heat[2], 1.0f);
}

TEST(ImageMetrics, ParsesCrops) {
  ASSERT_TRUE(parse_crop("1,2,30,40"));
  EXPECT_EQ(parse_crop("1,2,30,40")->height, 40u);
  for (const char* bad : {"", "1,2,3", "1,2,3,4,5", "1,2,0,4", "a,2,3,4", "1,2,3,4 ", "-1,2,3,4"})
    EXPECT_FALSE(parse_crop(bad)) << bad;
}

TEST(BatchVariance, EqualsTheVarianceOfTheBatchMeansOverTheirCount) {
  // One pixel, four submissions of 2 samples with channel-0 means 1, 2, 3, 6 (indirect = colour,
  // direct 0). Variance of the batch means: mean 3, squares 4+1+0+9 = 14, s_m^2 = 14/3; the
  // variance of the mean of 4 batches is s_m^2 / 4 = 7/6.
  RenderAccumulators acc;
  acc.color.assign(1, glm::dvec4(0.0));
  acc.direct.assign(1, glm::dvec4(0.0));
  for (float m : {1.0f, 2.0f, 3.0f, 6.0f}) {
    const std::vector<glm::vec4> c{glm::vec4(2 * m, 0, 0, 0)}, d{glm::vec4(0)};
    add_sums(acc.color, c);
    add_sums(acc.direct, d);
    add_batch_moments(acc, c, d, 2);
  }
  RenderResult r;
  finish_variance(acc, 8, r);
  ASSERT_EQ(r.color_variance.size(), 3u);
  EXPECT_NEAR(r.color_variance[0], 7.0 / 6.0, 1e-6);
  EXPECT_NEAR(r.indirect_variance[0], 7.0 / 6.0, 1e-6);
  EXPECT_EQ(r.color_variance[1], 0.0f);
  // Relative standard error: sqrt(mean variance over 3 values) / mean value (3 / 3 channels).
  EXPECT_NEAR(r.rel_std_error, std::sqrt((7.0 / 6.0) / 3.0) / 1.0, 1e-9);
}

TEST(BatchVariance, NeedsTwoSubmissions) {
  RenderAccumulators acc;
  acc.color.assign(1, glm::dvec4(1.0));
  acc.direct.assign(1, glm::dvec4(0.0));
  add_batch_moments(acc, {glm::vec4(1)}, {glm::vec4(0)}, 1);
  EXPECT_TRUE(std::isinf(image_rel_std_error(acc, 1)));
}

TEST(PathTracerCurve, FollowsTheInverseSquareRootLawAndSaysWhenItExtrapolates) {
  // error = 1 / sqrt(t): the curve must give t = 1 / e^2 inside and outside the measured range.
  std::vector<TimeErrorPoint> points;
  for (double t : {100.0, 400.0, 1600.0}) points.push_back({t, 1.0 / std::sqrt(t)});
  const PathTracerCurve curve(points);
  bool extrapolated = true;
  EXPECT_NEAR(curve.time_for_error(1.0 / std::sqrt(800.0), extrapolated), 800.0, 1e-6);
  EXPECT_FALSE(extrapolated);
  EXPECT_NEAR(curve.time_for_error(1.0 / std::sqrt(6400.0), extrapolated), 6400.0, 1e-6);
  EXPECT_TRUE(extrapolated);
  EXPECT_NEAR(curve.error_at_time(200.0, extrapolated), 1.0 / std::sqrt(200.0), 1e-12);
  EXPECT_FALSE(extrapolated);
  EXPECT_NEAR(curve.error_at_time(25.0, extrapolated), 0.2, 1e-12);
  EXPECT_TRUE(extrapolated);
}

TEST(PathTracerCurve, ANoisyLongerRunDoesNotMakeTheCurveRise) {
  const PathTracerCurve curve({{100, 0.1}, {200, 0.12}, {400, 0.05}});
  bool extrapolated = false;
  // The 200 ms run's error is read as the 0.1 already reached at 100 ms.
  EXPECT_NEAR(curve.error_at_time(200, extrapolated), 0.1, 1e-12);
  EXPECT_LE(curve.time_for_error(0.1, extrapolated), 200.0);
}

TEST(StudyAnalysis, StatesTheEqualErrorSpeedUpOfTheHeadlineRun) {
  StudyScene scene;
  auto run = [](std::string method, std::string family, double ms, double error) {
    StudyRun r;
    r.method = method;
    r.label = method;
    r.family = family;
    r.knob = family == "pt" ? "spp" : "accuracy";
    r.wall_ms = ms;
    r.full.nrmse = r.indirect.nrmse = error;
    return r;
  };
  for (double t : {100.0, 400.0, 1600.0}) scene.runs.push_back(run("pt", "pt", t, 1.0 / std::sqrt(t)));
  StudyRun head = run("ic-ward-grad", "cache", 50, 1.0 / std::sqrt(800.0));
  head.headline = true;
  scene.runs.push_back(head);
  analyse_study_scene(scene);
  EXPECT_NEAR(scene.headline_speedup, 16.0, 1e-6);  // 800 ms of path tracing vs 50 ms
  EXPECT_NE(scene.headline.find("16.0x faster"), std::string::npos) << scene.headline;
  EXPECT_NE(scene.headline.find("indirect light"), std::string::npos);
  EXPECT_GE(scene.findings.size(), 5u);

  // An exact cache (a black or all-sky scene) states no speed-up.
  for (StudyRun& r : scene.runs) r.full.nrmse = r.indirect.nrmse = 0;
  analyse_study_scene(scene);
  EXPECT_EQ(scene.headline_speedup, 0.0);
  EXPECT_EQ(scene.headline.find("faster"), std::string::npos) << scene.headline;
}

TEST(StudyAnalysis, TheParetoFrontierKeepsTheBestErrorAtEachTime) {
  using icvk::TimeErrorPoint;
  const std::vector<TimeErrorPoint> front = icvk::pareto_frontier(
      {{400, 0.05}, {100, 0.10}, {200, 0.12}, {800, 0.04}, {100, 0.09}, {1600, 0.06}, {0, 0.01}, {300, 0}});
  // 100 ms keeps its better run; 200 (worse than 100) and 1600 (worse than 800) fall out; so do
  // points without a time or an error.
  ASSERT_EQ(front.size(), 3u);
  EXPECT_EQ(front[0].time_ms, 100);
  EXPECT_EQ(front[0].error, 0.09);
  EXPECT_EQ(front[1].time_ms, 400);
  EXPECT_EQ(front[2].time_ms, 800);
}

TEST(StudyAnalysis, SaysWhatEightTimesTheFastestCacheRunsTimeBuys) {
  StudyScene scene;
  auto run = [](std::string family, double ms, double error) {
    StudyRun r;
    r.method = family == "pt" ? "pt" : "ic-ward-grad";
    r.label = r.method;
    r.family = family;
    r.knob = family == "pt" ? "spp" : "accuracy";
    r.wall_ms = ms;
    r.full.nrmse = r.indirect.nrmse = error;
    return r;
  };
  scene.runs = {run("pt", 100, 0.5), run("cache", 1000, 0.10), run("cache", 4000, 0.06), run("cache", 7900, 0.04),
                run("cache", 9000, 0.01), run("pt", 50000, 0.001)};
  const auto a = icvk::accuracy_for_time(scene, icvk::ErrorPart::Indirect, 8.0);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->fastest.error, 0.10);
  EXPECT_EQ(a->best.error, 0.04) << "the 9 s run is past 8x the fastest's 1 s; the path tracer's runs do not count";
  analyse_study_scene(scene);
  bool said = false;
  for (const std::string& f : scene.findings) said = said || f.find("2.50x less") != std::string::npos;
  EXPECT_TRUE(said);
  scene.runs.resize(2);  // one cache run: nothing to compare
  EXPECT_FALSE(icvk::accuracy_for_time(scene, icvk::ErrorPart::Indirect, 8.0).has_value());
}

// A scene with media (path tracer runs only, for now): the finding gives the cost of the light
// the media scatter at the fastest and the slowest run.
TEST(StudyAnalysis, StatesThePathTracersErrorOfTheLightMediaScatter) {
  StudyScene scene;
  for (const auto& [spp, ms, error] : {std::tuple{4u, 100.0, 0.8}, std::tuple{64u, 1600.0, 0.2}, std::tuple{16u, 400.0, 0.4}}) {
    StudyRun r;
    r.method = r.label = "pt";
    r.family = "pt";
    r.knob = "spp";
    r.spp = spp;
    r.wall_ms = ms;
    r.full.nrmse = r.indirect.nrmse = error / 2;
    r.volume.nrmse = error;
    r.volume.values = 300;
    r.volume_blocks.nrmse = error / 4;
    r.volume_blocks.values = 6;
    scene.runs.push_back(r);
  }
  // A volume-records run: its cost, and the path tracer's error in the same time.
  StudyRun c;
  c.method = "ic-volume";
  c.label = "IC volume records";
  c.family = "cache";
  c.knob = "accuracy";
  c.accuracy = 0.4;
  c.records = c.volume_records = 1000;
  c.volume_bytes = 1000000;
  c.wall_ms = 400.0;
  c.volume.nrmse = 0.1;
  c.volume.values = 300;
  c.volume_blocks.nrmse = 0.05;
  c.volume_blocks.values = 6;
  scene.runs.push_back(c);
  analyse_study_scene(scene);
  auto said = [&](const std::string& sentence) {
    return std::find(scene.findings.begin(), scene.findings.end(), sentence) != scene.findings.end();
  };
  EXPECT_TRUE(said("The light media scatter: the path tracer has 80.00 % relative RMSE at 0.10 s (4 spp) and 20.00 % at "
                   "1.60 s (64 spp)."))
      << (scene.findings.empty() ? "no findings" : scene.findings.front());
  EXPECT_TRUE(said("IC volume records at a = 0.40 (1000 records): 977 KiB with the lookup grid, 0.40 s in all. In the same "
                   "0.40 s the path tracer reaches 40.00 % relative RMSE of the light media scatter against the cache's "
                   "10.00 % (4.0x lower error). In the same 0.40 s the path tracer reaches 10.00 % relative RMSE of the "
                   "light media scatter at 8-pixel blocks against the cache's 5.00 % (2.0x lower error)."))
      << (scene.findings.empty() ? "no findings" : scene.findings.back());
  EXPECT_EQ(icvk::study_error(scene.runs[1], icvk::ErrorPart::Volume), 0.2);
  EXPECT_EQ(icvk::study_error(scene.runs[1], icvk::ErrorPart::VolumeBlocks), 0.05);
}

TEST(ImageMetrics, BlockMeansAverageWholeBlocks) {
  // 5 x 2 pixels in blocks of 2: two blocks (the fifth column is a partial block, left out).
  std::vector<float> rgb;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 5; ++x) rgb.insert(rgb.end(), {float(x), float(10 * y), 1.0f});
  const std::vector<float> b = block_means(rgb, 5, 2, 2);
  ASSERT_EQ(b.size(), 6u);
  EXPECT_FLOAT_EQ(b[0], 0.5f);
  EXPECT_FLOAT_EQ(b[1], 5.0f);
  EXPECT_FLOAT_EQ(b[3], 2.5f);
  EXPECT_FLOAT_EQ(b[5], 1.0f);
  EXPECT_TRUE(block_means(rgb, 5, 2, 8).empty());
}

TEST(RecordBudget, InterpolatesThePowerLawOfRecordsInAccuracy) {
  // records = 400 a^-1.5 exactly: a budget of 3200 needs a = 0.25.
  auto records = [](double a) { return uint64_t(std::llround(400.0 * std::pow(a, -1.5))); };
  const float a = accuracy_for_budget({{0.6f, records(0.6)}, {0.4f, records(0.4)}, {0.15f, records(0.15)}}, 3200);
  EXPECT_NEAR(a, 0.25, 0.005);
  EXPECT_NEAR(accuracy_for_budget({{0.4f, 1000}}, 8000), 0.1, 1e-6);  // one run: the a^-3/2 law
  EXPECT_FLOAT_EQ(accuracy_for_budget({}, 1000), 0.4f);
  // Counts that do not fall with a (noise) fall back on the usual law, inside [0.02, 1].
  const float b = accuracy_for_budget({{0.5f, 1000}, {0.4f, 990}}, 100000);
  EXPECT_GE(b, 0.02f);
  EXPECT_LT(b, 0.4f);
}

TEST(StudyMethods, TheTableHasThePathTracerFirstAndOneHeadline) {
  const auto& methods = study_methods();
  ASSERT_FALSE(methods.empty());
  EXPECT_EQ(methods.front().family, StudyFamily::PathTracer);
  int headlines = 0;
  for (const StudyMethod& m : methods) {
    headlines += m.headline;
    RenderOptions o;
    m.configure(o);
    EXPECT_EQ(o.method == RenderMethod::PathTrace, m.family == StudyFamily::PathTracer) << m.id;
    EXPECT_EQ(find_study_method(m.id), &m);
  }
  EXPECT_EQ(headlines, 1);
  EXPECT_EQ(find_study_method("no-such-method"), nullptr);
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("icvk-study-test-" + name + "-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

TEST(ReferenceFile, RoundTripsThroughExrAndChecksItsKey) {
  ReferenceImage ref;
  ref.width = 2;
  ref.height = 1;
  ref.color = {1, 2, 3, 4, 5, 6};
  ref.direct = {0.5f, 1, 1.5f, 2, 2.5f, 3};
  ref.indirect = ref.direct;
  ref.color_variance = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f};
  ref.indirect_variance = ref.color_variance;
  ref.spp = 4096;
  ref.seed = 7;
  ref.rel_std_error = 0.0123;
  ref.key = "00112233445566ff";
  ref.max_depth = 8;
  ref.rr_start_depth = 3;
  ref.scene = "cornell-box.json";
  ref.pixel_centres = true;
  const fs::path file = temp_dir("ref") / "ref.exr";
  write_exr(file, reference_to_exr(ref));
  const ReferenceImage back = reference_from_exr(read_exr(file), file);
  EXPECT_EQ(back.color, ref.color);
  EXPECT_EQ(back.indirect_variance, ref.indirect_variance);
  EXPECT_EQ(back.spp, 4096u);
  EXPECT_EQ(back.seed, 7u);
  EXPECT_DOUBLE_EQ(back.rel_std_error, 0.0123);
  EXPECT_TRUE(back.pixel_centres);
  EXPECT_TRUE(back.volume.empty()) << "a scene without media has no volume layer";
  ref.volume = {0.25f, 0.5f, 0.75f, 1, 1.25f, 1.5f};  // a scene with media
  write_exr(file, reference_to_exr(ref));
  EXPECT_EQ(reference_from_exr(read_exr(file), file).volume, ref.volume);

  ReferenceSettings s;
  s.rel_error = 0.02;
  std::string why;
  EXPECT_TRUE(reference_fits(back, ref.key, s, &why)) << why;
  EXPECT_FALSE(reference_fits(back, "ffffffffffffffff", s, &why));
  EXPECT_NE(why.find("another scene"), std::string::npos);
  s.rel_error = 0.01;  // more converged than the file
  EXPECT_FALSE(reference_fits(back, ref.key, s, &why));
  s.spp = 8192;
  EXPECT_FALSE(reference_fits(back, ref.key, s, &why));
  s.spp = 1024;
  EXPECT_TRUE(reference_fits(back, ref.key, s, &why));

  // A plain EXR is not a reference, and the error names the file.
  LayeredImage plain;
  plain.width = 1;
  plain.height = 1;
  plain.layers = {{"", 3, {1, 1, 1}}};
  try {
    reference_from_exr(plain, "plain.exr");
    FAIL() << "accepted a plain EXR";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("plain.exr"), std::string::npos);
  }
  fs::remove_all(file.parent_path());
}

TEST(StudyReport, WritesCsvJsonAndHtmlThatAgree) {
  StudyResults results;
  results.device = "test device";
  results.version = "0";
  StudyScene scene;
  scene.name = "box";
  scene.width = scene.height = 8;
  for (int i = 0; i < 3; ++i) {
    StudyRun r;
    r.method = i == 0 ? "pt" : "ic-ward-grad";
    r.label = "label, with a comma";
    r.family = i == 0 ? "pt" : "cache";
    r.knob = i == 0 ? "spp" : "accuracy";
    r.knob_value = i;
    r.wall_ms = 10.0 * (i + 1);
    r.passes = {{"primary", 1.0, 1}, {i == 0 ? "pathtrace" : "ic records", 5.0, 2}};
    r.full.nrmse = r.indirect.nrmse = 0.1;
    scene.runs.push_back(r);
  }
  scene.headline = "At <1 %> the cache is fast.";
  results.scenes.push_back(scene);
  const fs::path dir = temp_dir("report");
  write_study_csv(dir / "results.csv", results);
  write_study_json(dir / "results.json", results);
  write_study_html(dir / "report.html", results, "");

  std::ifstream csv(dir / "results.csv");
  std::string header, line;
  std::getline(csv, header);
  int rows = 0;
  auto fields = [](const std::string& l) {  // commas outside quotes
    int n = 1;
    bool quoted = false;
    for (char c : l) {
      if (c == '"') quoted = !quoted;
      n += (c == ',' && !quoted);
    }
    return n;
  };
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(fields(line), fields(header)) << line;
  }
  EXPECT_EQ(rows, 3);
  EXPECT_NE(header.find("ms pathtrace"), std::string::npos);
  EXPECT_NE(header.find("ms ic records"), std::string::npos);

  std::ifstream json_in(dir / "results.json");
  const nlohmann::json j = nlohmann::json::parse(json_in);
  EXPECT_EQ(j["scenes"][0]["runs"].size(), 3u);
  EXPECT_EQ(j["scenes"][0]["runs"][1]["method"], "ic-ward-grad");

  std::ifstream html_in(dir / "report.html");
  std::stringstream html;
  html << html_in.rdbuf();
  EXPECT_NE(html.str().find("At &lt;1 %&gt; the cache is fast."), std::string::npos);  // escaped
  fs::remove_all(dir);
}

}  // namespace
}  // namespace icvk
