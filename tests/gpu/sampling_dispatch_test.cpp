// Hemisphere sampling on the GPU: equal to the CPU within 2 ulp (at unit scale), and a
// chi-square goodness-of-fit test of GPU-drawn samples against the pdf.
#include <gtest/gtest.h>

#include <vector>

#include "shared/rng.h"
#include "shared/sampling.h"
#include "support/chi2.h"
#include "support/gpu_env.h"
#include "support/unit_dispatch.h"

namespace icvk::test {
namespace {
using namespace icvk::gpu;

constexpr float k_max_ulps = 2.0f;
constexpr double k_min_p_value = 1e-3;

using SamplingDispatch = GpuTest;

TEST_F(SamplingDispatch, StratifiedSamplesMatchCpuWithin2Ulp) {
  const uint32_t m = 16, n = 32, sets = 64, count = m * n * sets;
  UnitDispatchParams p{};
  p.seed = 77u;
  p.param0 = m;
  p.param1 = n;
  std::vector<DirectionSample> gpu = unit_dispatch<DirectionSample>("tests/sampling_probe", std::span<const uint32_t>(), count, count, p);
  float worst = 0;
  size_t bad = 0;
  for (uint32_t i = 0; i < count; ++i) {
    uint32_t stratum = i % (m * n), set = i / (m * n);
    vec3 d = sample_cosine_stratum(stratum / n, stratum % n, m, n, rng_2d(set, stratum, 0u, p.seed));
    vec4 cpu(d, cosine_hemisphere_pdf(d.z));
    for (int c = 0; c < 4; ++c) {
      float scale = c < 3 ? 1.0f : k_inv_pi;  // components of a unit vector; the pdf is at most 1/pi
      if (!within_ulps(gpu[i].direction_pdf[c], cpu[c], k_max_ulps, scale) && ++bad <= 5)
        ADD_FAILURE() << "sample " << i << " component " << c << ": GPU " << gpu[i].direction_pdf[c] << " CPU " << cpu[c];
      worst = std::max(worst, std::fabs(gpu[i].direction_pdf[c] - cpu[c]));
    }
  }
  EXPECT_EQ(bad, 0u);
  std::cerr << "max |GPU - CPU| over " << count << " samples: " << worst << "\n";
}

TEST_F(SamplingDispatch, GpuSamplesFitTheCosinePdf) {
  const uint32_t count = 1u << 20, theta_bins = 16, phi_bins = 32;
  UnitDispatchParams p{};
  p.seed = 2024u;
  p.fparams = vec4(1.0f, 0.0f, 0.0f, 0.0f);  // unstratified: independent samples, as chi-square assumes
  std::vector<DirectionSample> gpu = unit_dispatch<DirectionSample>("tests/sampling_probe", std::span<const uint32_t>(), count, count, p);
  std::vector<double> observed(theta_bins * phi_bins, 0.0);
  for (const DirectionSample& s : gpu) {
    int bin = hemisphere_bin(vec3(s.direction_pdf.x, s.direction_pdf.y, s.direction_pdf.z), theta_bins, phi_bins);
    ASSERT_GE(bin, 0) << "sample outside the hemisphere";
    observed[static_cast<size_t>(bin)] += 1;
  }
  auto pdf = [](const glm::dvec3& w) { return static_cast<double>(cosine_hemisphere_pdf(static_cast<float>(w.z))); };
  std::vector<double> expected = hemisphere_expected_counts(pdf, theta_bins, phi_bins, count);
  Chi2Result r = chi2_test(observed, expected);
  std::cerr << "GPU cosine sampler: " << r.summary << "\n";
  EXPECT_GE(r.p_value, k_min_p_value) << r.summary;
}

}  // namespace
}  // namespace icvk::test
