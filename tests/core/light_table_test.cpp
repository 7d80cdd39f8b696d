// The light-selection alias table (src/render/scene_tables.cpp) and the kernels' choose_light
// (shaders/shared/shading.h, run here on the CPU), and the MIS weight's edge cases.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "render/cpu_shading.h"
#include "render/scene_tables.h"
#include "shared/lights.h"
#include "support/chi2.h"

namespace icvk {
namespace {

std::vector<gpu::GpuLight> table_for(const std::vector<double>& weights) {
  std::vector<gpu::GpuLight> lights(weights.size());
  build_alias_table(weights, lights);
  return lights;
}

// select_pdf is the probability choose_light realizes: it sums to 1 and is within the integer
// draws' granularity (count / 2^32 per slot, 2^-32 per coin) of the ideal weight / sum.
void expect_pdfs_close_to_weights(const std::vector<double>& weights) {
  const std::vector<gpu::GpuLight> lights = table_for(weights);
  double sum = 0.0, total = 0.0;
  for (double w : weights) sum += w;
  const double n = static_cast<double>(weights.size());
  const double granularity = 4.0 * (1.0 / n + 1.0) * n / 4294967296.0;
  for (size_t i = 0; i < weights.size(); ++i) {
    total += lights[i].select_pdf;
    EXPECT_NEAR(lights[i].select_pdf, weights[i] / sum, granularity + 1e-7 * weights[i] / sum) << "light " << i;
    EXPECT_LT(lights[i].alias_index, weights.size());
  }
  EXPECT_NEAR(total, 1.0, 1e-6);
}

TEST(LightTable, SelectPdfsMatchTheWeights) {
  expect_pdfs_close_to_weights({1.0});
  expect_pdfs_close_to_weights({1.0, 1.0, 1.0});
  expect_pdfs_close_to_weights({1.0, 2.0, 3.0, 4.0, 1000.0});
  expect_pdfs_close_to_weights({1.0, 1e-7});   // a 1 cm^2 LED beside a 100 m^2 panel
  expect_pdfs_close_to_weights({1.0, 1e-12});  // below the coin's resolution: picked never or rarely
  std::vector<double> many(1000);
  for (size_t i = 0; i < many.size(); ++i) many[i] = 1.0 + static_cast<double>(i % 7) * 0.5;
  expect_pdfs_close_to_weights(many);
}

TEST(LightTable, RejectsWeightsThatDefineNoDistribution) {
  std::vector<gpu::GpuLight> lights(2);
  EXPECT_THROW(build_alias_table({0.0, 0.0}, lights), std::invalid_argument);
  EXPECT_THROW(build_alias_table({1.0, -1.0}, lights), std::invalid_argument);
  EXPECT_THROW(build_alias_table({1.0, std::nan("")}, lights), std::invalid_argument);
  EXPECT_THROW(build_alias_table({1.0, INFINITY}, lights), std::invalid_argument);
}

// The kernels' sampler, run on random words, against select_pdf (not the weights: the test checks
// that select_pdf is what the sampler does).
TEST(LightTable, ChooseLightFollowsSelectPdf) {
  SceneTables tables;
  tables.lights = table_for({1.0, 2.0, 3.0, 4.0, 0.5, 30.0, 0.01});
  tables.shading_normals.push_back(glm::uvec4(0u));
  CpuShadingBinding bind(tables);
  const uint32_t count = static_cast<uint32_t>(tables.lights.size());
  std::mt19937 rng(3);
  std::vector<double> observed(count, 0.0), expected(count);
  const int draws = 2000000;
  for (int k = 0; k < draws; ++k) observed[gpu::choose_light(count, rng(), rng())] += 1.0;
  for (uint32_t i = 0; i < count; ++i) expected[i] = tables.lights[i].select_pdf * draws;
  const test::Chi2Result r = test::chi2_test(observed, expected);
  EXPECT_GT(r.p_value, 1e-4) << r.summary;
}

TEST(PowerHeuristic, StaysFiniteForExtremeDensities) {
  EXPECT_FLOAT_EQ(gpu::power_heuristic(1.0f, 1.0f), 0.5f);
  EXPECT_FLOAT_EQ(gpu::power_heuristic(3.0f, 1.0f), 0.9f);
  EXPECT_FLOAT_EQ(gpu::power_heuristic(1e30f, 1.0f), 1.0f);  // a^2 overflows float
  EXPECT_FLOAT_EQ(gpu::power_heuristic(1.0f, 1e30f), 0.0f);
  EXPECT_FLOAT_EQ(gpu::power_heuristic(INFINITY, 1.0f), 1.0f);
  EXPECT_FLOAT_EQ(gpu::power_heuristic(0.0f, 1.0f), 0.0f);
  EXPECT_FLOAT_EQ(gpu::power_heuristic(0.0f, 0.0f), 0.0f);
}

}  // namespace
}  // namespace icvk
