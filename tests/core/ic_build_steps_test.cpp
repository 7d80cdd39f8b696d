// The host-side steps of the cache build (src/ic/cache_build_steps.h) and the cache settings.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>

#include "ic/cache_build_steps.h"
#include "ic/ic_settings.h"
#include "shared/bvh_layout.h"
#include "shared/camera.h"
#include "shared/ic_common.h"

namespace icvk::test {
namespace {

gpu::IcRecord record_at(const glm::vec3& p, float r_unclamped, float lo, float hi) {
  gpu::IcRecord r{};
  r.position = p;
  r.normal = glm::vec3(0.0f, 0.0f, 1.0f);
  r.radius_unclamped = r_unclamped;
  r.radius_min = lo;
  r.radius_max = hi;
  r.radius = std::clamp(r_unclamped, lo, hi);
  return r;
}

TEST(IcBuildSteps, NeighbourClampIsTheTriangleInequalityFixpoint) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<gpu::IcRecord> records;
  for (int i = 0; i < 400; ++i)
    records.push_back(record_at(glm::vec3(u(rng), u(rng), u(rng)) * 2.0f, 0.01f + u(rng) * 0.5f, 0.02f, 0.3f));
  std::vector<gpu::IcRecord> clamped = records;
  neighbor_clamp(clamped, 3.5f);
  for (size_t i = 0; i < records.size(); ++i) {
    float best = records[i].radius_unclamped;
    for (size_t j = 0; j < records.size(); ++j)
      if (j != i) best = std::min(best, records[j].radius_unclamped + glm::length(records[i].position - records[j].position));
    const float want = std::min(records[i].radius, std::clamp(best, 0.02f, 0.3f));
    EXPECT_FLOAT_EQ(clamped[i].radius, want) << "record " << i;
    EXPECT_EQ((clamped[i].level_flags & gpu::k_ic_record_neighbor_clamped) != 0, want < records[i].radius);
  }
  // The same records in another order give the same radii.
  std::vector<gpu::IcRecord> reversed(records.rbegin(), records.rend());
  neighbor_clamp(reversed, 3.5f);
  for (size_t i = 0; i < records.size(); ++i) EXPECT_EQ(reversed[records.size() - 1 - i].radius, clamped[i].radius);
}

TEST(IcBuildSteps, NeighbourClampLeavesLoneRecordsAlone) {
  std::vector<gpu::IcRecord> records = {record_at(glm::vec3(0.0f), 50.0f, 0.0f, 100.0f),
                                        record_at(glm::vec3(9.0f, 0.0f, 0.0f), 60.0f, 0.0f, 100.0f)};
  neighbor_clamp(records, 10.0f);
  EXPECT_EQ(records[0].radius, 50.0f);
  EXPECT_EQ(records[0].level_flags, 0u);
  EXPECT_EQ(records[1].radius, 59.0f) << "60 > 50 + 9";
}

TEST(IcBuildSteps, BinsHoldEveryRecordWhoseSphereAPixelRaySees) {
  gpu::FrameUniforms f{};
  f.cam_position = glm::vec3(0.0f);
  f.cam_forward = glm::vec3(0.0f, 0.0f, -1.0f);
  f.cam_right = glm::vec3(1.0f, 0.0f, 0.0f);
  f.cam_up = glm::vec3(0.0f, 1.0f, 0.0f);
  f.cam_tan_half_fov = 0.5f;
  f.width = 70;
  f.height = 50;
  f.cam_aspect = 70.0f / 50.0f;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<gpu::IcRecord> records;
  for (int i = 0; i < 60; ++i)
    records.push_back(record_at(glm::vec3(u(rng) * 2.0f, u(rng) * 1.5f, -2.5f + u(rng) * 2.0f), 0.1f + 0.5f * (u(rng) + 1.0f),
                                0.0f, 10.0f));
  const float a = 0.4f;
  const TileBins bins = bin_records(f, a, records);
  ASSERT_EQ(bins.offsets.size(), size_t{bins.tiles_x} * bins.tiles_y + 1);
  for (uint32_t y = 0; y < f.height; ++y) {
    for (uint32_t x = 0; x < f.width; ++x) {
      const glm::vec3 d = gpu::camera_direction(f, float(x) + 0.5f, float(y) + 0.5f);
      const uint32_t tile = (y / gpu::k_ic_tile_size) * bins.tiles_x + x / gpu::k_ic_tile_size;
      for (uint32_t r = 0; r < records.size(); ++r) {
        const glm::vec3 c = records[r].position;
        const float t = glm::dot(c, d);
        if (t <= 0.0f || glm::length(c - t * d) >= a * records[r].radius) continue;  // the ray misses the sphere
        const auto begin = bins.entries.begin() + bins.offsets[tile], end = bins.entries.begin() + bins.offsets[tile + 1];
        EXPECT_TRUE(std::find(begin, end, r) != end) << "pixel " << x << "," << y << " record " << r;
      }
    }
  }
  for (size_t t = 0; t + 1 < bins.offsets.size(); ++t)
    EXPECT_TRUE(std::is_sorted(bins.entries.begin() + bins.offsets[t], bins.entries.begin() + bins.offsets[t + 1]));
}

TEST(IcBuildSteps, SitesAreUncoveredSurfacePixelsOnTheGridAndEachPixelOnce) {
  const uint32_t w = 8, h = 4;
  std::vector<glm::vec4> coverage(w * h, glm::vec4(0.0f)), normal(w * h, glm::vec4(0.0f, 0.0f, 1.0f, 0.0f)),
      albedo(w * h, glm::vec4(0.5f));
  normal[1 * w + 3].w = glm::uintBitsToFloat(gpu::k_no_hit);  // sky
  albedo[3 * w + 1] = glm::vec4(0.0f);                         // black: never needs E
  coverage[1 * w + 5].w = 5.0f;                                // covered
  std::vector<uint8_t> taken(w * h, 0);
  uint32_t candidates = 0;
  const std::vector<uint32_t> sites = select_sites(w, h, 2, 1, 1.0f, coverage, normal, albedo, &taken, candidates);
  EXPECT_EQ(candidates, 6u);
  EXPECT_EQ(sites, (std::vector<uint32_t>{1 * w + 1, 1 * w + 7, 3 * w + 3, 3 * w + 5, 3 * w + 7}));
  EXPECT_TRUE(select_sites(w, h, 2, 1, 1.0f, coverage, normal, albedo, &taken, candidates).empty());
}

TEST(IcBuildSteps, SettingsRejectAbsurdValuesByName) {
  auto rejects = [](IcSettings s, const char* what) {
    try {
      validate(s);
      ADD_FAILURE() << "accepted " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  IcSettings s;
  validate(s);
  s.accuracy = 0.0f;
  rejects(s, "--ic-accuracy");
  s = IcSettings{};
  s.accuracy = std::nanf("");
  rejects(s, "--ic-accuracy");
  s = IcSettings{};
  s.rays = 5;
  rejects(s, "--ic-rays");
  s = IcSettings{};
  s.min_px = 9.0f;
  s.max_px = 3.0f;
  rejects(s, "--ic-min-px");
  s = IcSettings{};
  s.max_px = std::numeric_limits<float>::infinity();
  rejects(s, "--ic-max-px");
}

TEST(IcBuildSteps, StrataAreAboutTheRaysAskedWithNAboutPiM) {
  for (uint32_t rays : {6u, 64u, 256u, 1024u, 1600u}) {
    const IcStrata s = ic_strata(rays);
    EXPECT_GE(s.m, 2u);
    EXPECT_GE(s.n, 3u);
    EXPECT_LE(s.m * s.n, gpu::k_ic_max_strata);
    EXPECT_NEAR(double(s.m * s.n), double(rays), 0.12 * rays + 3) << rays;
  }
  EXPECT_EQ(ic_strata(1024).m, 18u);
  EXPECT_EQ(ic_strata(1024).n, 57u);
}

}  // namespace
}  // namespace icvk::test
