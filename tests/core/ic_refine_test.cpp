// Adaptive super-sampling of a record's gather (shaders/shared/ic_refine.h, --ic-record-error),
// through the CPU entry point cpu_record_from (src/ic/cpu_cache.h), which runs the kernel's lanes
// and its refinement on a radiance function.
//
// The hemisphere: radiance 1, and 50 inside a cone of half-angle alpha about the normal. Its
// irradiance is pi (1 + 49 sin^2 alpha): the cone holds 81 % of it at alpha = 0.3 and only the
// strata its edge crosses are noisy, the case adaptive stratified sampling is for.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <vector>

#include <glm/glm.hpp>

#include "ic/cpu_cache.h"
#include "shared/ic_common.h"
#include "shared/types.h"

namespace {

using icvk::gpu::IcPush;
using icvk::gpu::IcRecord;

constexpr float k_alpha = 0.3f;
constexpr float k_bright = 50.0f;
constexpr uint32_t k_m = 16, k_n = 32;  // 512 strata

glm::vec4 cone_sky(const glm::vec3& d) {
  const float l = d.z >= std::cos(k_alpha) ? k_bright : 1.0f;
  return glm::vec4(l, l, l, 1.0f);
}

double exact_irradiance() {
  const double s = std::sin(double(k_alpha));
  return std::numbers::pi * (1.0 + (k_bright - 1.0) * s * s);
}

IcPush push(float record_error, float record_budget) {
  IcPush p{};
  p.accuracy = 0.2f;
  p.flags = 0;
  p.record_error = record_error;
  p.record_budget = record_budget;
  return p;
}

IcRecord record(const IcPush& p, uint32_t seed, glm::vec4 (*radiance)(const glm::vec3&) = cone_sky) {
  return icvk::cpu_record_from(radiance, k_m, k_n, glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, 1.0f), 7u, seed, p);
}

struct Spread {
  double mean = 0, rms_error = 0, stated = 0, samples = 0;
};

// Over seeds 1..count: the mean E, its RMS error against the exact value, the RMS stated
// relative error, and the mean samples per record.
Spread over_seeds(const IcPush& p, uint32_t count) {
  const double exact = exact_irradiance();
  Spread s;
  for (uint32_t seed = 1; seed <= count; ++seed) {
    const IcRecord r = record(p, seed);
    const double e = r.irradiance.x;
    s.mean += e;
    s.rms_error += (e - exact) * (e - exact);
    s.stated += double(r.rel_error) * r.rel_error;
    s.samples += r.samples;
  }
  s.mean /= count;
  s.rms_error = std::sqrt(s.rms_error / count) / exact;
  s.stated = std::sqrt(s.stated / count);
  s.samples /= count;
  return s;
}

}  // namespace

TEST(RecordRefinement, IsUnbiasedLowersTheErrorAndStatesIt) {
  const uint32_t seeds = 300;
  const Spread pilot = over_seeds(push(0.0f, 4.0f), seeds);
  const Spread refined = over_seeds(push(0.004f, 4.0f), seeds);
  const double exact = exact_irradiance();
  std::printf("pilot: error %.3f %% (stated %.3f %%), %.0f samples; refined: error %.3f %% (stated %.3f %%), %.0f samples\n",
              100 * pilot.rms_error, 100 * pilot.stated, pilot.samples, 100 * refined.rms_error, 100 * refined.stated,
              refined.samples);
  // Unbiased: the mean over the seeds within four standard errors of the exact irradiance.
  EXPECT_NEAR(refined.mean / exact, 1.0, 4.0 * refined.rms_error / std::sqrt(double(seeds)));
  EXPECT_NEAR(pilot.mean / exact, 1.0, 4.0 * pilot.rms_error / std::sqrt(double(seeds)));
  // Within the budget, and the error falls by more than the samples alone would buy uniformly.
  EXPECT_LE(refined.samples, 4.0 * k_m * k_n);
  EXPECT_LT(refined.rms_error, pilot.rms_error / std::sqrt(refined.samples / pilot.samples));
  // The stated error is the error the record has (the pair estimator errs high on the pilot).
  EXPECT_GT(refined.stated, 0.7 * refined.rms_error);
  EXPECT_LT(refined.stated, 1.5 * refined.rms_error);
  EXPECT_GT(pilot.stated, 0.7 * pilot.rms_error);
}

TEST(RecordRefinement, StopsAtItsTargetAndWithinItsBudget) {
  // A loose target: about the pilot's own error, so few strata are super-sampled.
  const IcRecord pilot = record(push(0.0f, 4.0f), 3);
  const IcRecord loose = record(push(2.0f * pilot.rel_error, 4.0f), 3);
  EXPECT_EQ(loose.supersampled, 0u);
  EXPECT_EQ(loose.irradiance.x, pilot.irradiance.x);
  // An unreachable target: the budget binds.
  for (float budget : {1.5f, 2.0f, 8.0f}) {
    const IcRecord r = record(push(1e-5f, budget), 3);
    EXPECT_GT(r.supersampled, 0u) << budget;
    EXPECT_LE(double(r.samples), budget * k_m * k_n) << budget;
    EXPECT_GT(double(r.samples), 0.8 * budget * k_m * k_n) << budget;
    EXPECT_LT(r.rel_error, pilot.rel_error) << budget;
  }
}

TEST(RecordRefinement, WithoutTargetOrBudgetOrNoiseTheRecordIsThePilots) {
  const IcRecord pilot = record(push(0.0f, 4.0f), 5);
  const IcRecord budget_one = record(push(0.01f, 1.0f), 5);
  EXPECT_EQ(budget_one.irradiance.x, pilot.irradiance.x);
  EXPECT_EQ(budget_one.rel_error, pilot.rel_error);
  EXPECT_EQ(budget_one.samples, pilot.samples);
  // A constant sky has no noise to remove: no super-samples, and E = pi exactly (to rounding).
  const IcRecord flat = record(push(0.001f, 4.0f), 5, [](const glm::vec3&) { return glm::vec4(1.0f); });
  EXPECT_EQ(flat.supersampled, 0u);
  EXPECT_EQ(flat.samples, k_m * k_n);
  EXPECT_NEAR(flat.irradiance.x, std::numbers::pi, 1e-4);
}
