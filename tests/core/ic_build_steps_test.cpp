// The host-side steps of the cache build (src/ic/cache_build_steps.h) and the cache settings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "ic/cache_build_steps.h"
#include "ic/ic_settings.h"
#include "shared/bvh_layout.h"
#include "shared/camera.h"
#include "shared/ic_common.h"
#include "shared/ic_footprint.h"

// ic_interpolate.h's includer hooks: only its ic_weight is used here (no tiles). Static, so that
// they cannot clash with src/ic/cpu_cache.cpp's inline ones at link time.
namespace icvk::gpu {
static IcRecord ic_record(uint) { return IcRecord{}; }
static uint ic_tile_entry(uint) { return 0u; }
static uvec2 ic_tile_range(uint) { return uvec2(0u); }
}  // namespace icvk::gpu

#include "shared/ic_interpolate.h"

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
  // A split-sphere record is a circle: radius_v = radius (bin_records bins it by its sphere).
  r.radius_v = r.radius;
  r.radius_v_unclamped = r_unclamped;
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

// Elliptical (Hessian) footprints: the ellipsoid bounds and the binning built on them.

// A random unit vector.
glm::vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  for (;;) {
    const glm::vec3 v(g(rng), g(rng), g(rng));
    if (glm::length(v) > 1e-3f) return glm::normalize(v);
  }
}

// A camera at `eye` looking along `forward` (any up), width x height pixels.
gpu::FrameUniforms camera_looking(const glm::vec3& eye, const glm::vec3& forward, float tan_half_fov, uint32_t width,
                                  uint32_t height) {
  gpu::FrameUniforms f{};
  f.cam_position = eye;
  f.cam_forward = glm::normalize(forward);
  const glm::vec3 helper = std::fabs(f.cam_forward.y) < 0.9f ? glm::vec3(0.0f, 1.0f, 0.0f) : glm::vec3(1.0f, 0.0f, 0.0f);
  f.cam_right = glm::normalize(glm::cross(f.cam_forward, helper));
  f.cam_up = glm::cross(f.cam_right, f.cam_forward);
  f.cam_tan_half_fov = tan_half_fov;
  f.width = width;
  f.height = height;
  f.cam_aspect = float(width) / float(height);
  f.cam_pixel_spread = 2.0f * tan_half_fov / float(height);
  return f;
}

// The image point (pixels from the top-left corner) point p projects to, the inverse of
// camera_direction; z is the depth along the view axis.
glm::vec3 project(const gpu::FrameUniforms& f, const glm::vec3& p) {
  const glm::vec3 v = p - f.cam_position;
  const float z = glm::dot(v, f.cam_forward);
  const float sx = glm::dot(v, f.cam_right) / z, sy = glm::dot(v, f.cam_up) / z;
  return glm::vec3((sx / (f.cam_tan_half_fov * f.cam_aspect) + 1.0f) * 0.5f * float(f.width),
                   (1.0f - sy / f.cam_tan_half_fov) * 0.5f * float(f.height), z);
}

// An elliptical record at p with normal n, minor axis u (a random tangent) and radii ru <= rv.
gpu::IcRecord ellipse_record(const glm::vec3& p, const glm::vec3& n, std::mt19937& rng, float ru, float rv) {
  gpu::IcRecord r{};
  r.position = p;
  r.normal = n;
  const glm::vec3 t = glm::normalize(glm::cross(n, random_unit(rng)));
  r.axis_u = t;
  r.radius = ru;
  r.radius_v = rv;
  r.radius_unclamped = ru;
  r.radius_v_unclamped = rv;
  r.radius_min = 0.0f;
  r.radius_max = 1e9f;
  return r;
}

TEST(IcBuildSteps, EllipsoidBoundsHoldTheWholeEllipseFootprintAndAreTight) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  int tested = 0, in_front = 0, tight_sides = 0;
  float worst_slack = 0.0f;
  for (int c = 0; c < 300; ++c) {
    const gpu::FrameUniforms f = camera_looking(glm::vec3(u01(rng), u01(rng), u01(rng)) * 4.0f - 2.0f, random_unit(rng),
                                                0.3f + 0.9f * u01(rng), 96 + uint32_t(u01(rng) * 100.0f), 64 + uint32_t(u01(rng) * 80.0f));
    // A record about in view: its centre along a direction within the field of view, 0.5..6 away.
    const glm::vec3 d = gpu::camera_direction(f, u01(rng) * float(f.width), u01(rng) * float(f.height));
    const float ru = 0.02f + 0.5f * u01(rng), ratio = 1.0f + 3.0f * u01(rng);
    // Now and then a record close enough that its ellipsoid reaches past the eye plane.
    const float dist = (c % 10 == 0 ? 0.2f : 0.5f) + 5.5f * u01(rng) * u01(rng);
    const gpu::IcRecord r = ellipse_record(f.cam_position + dist * d, random_unit(rng), rng, ru, ru * ratio);
    const glm::vec3 m0 = r.radius * r.axis_u, m1 = r.radius_v * glm::cross(r.normal, r.axis_u), m2 = r.radius * r.normal;
    const glm::vec4 b = gpu::ic_screen_bounds_ellipsoid(f, r.position, m0, m1, m2);
    const bool whole = b == glm::vec4(0.0f, 0.0f, float(f.width), float(f.height));
    // The ellipsoid's surface (its silhouette bounds its projection), and the ellipse itself.
    glm::vec2 lo(1e30f), hi(-1e30f);
    float min_z = 1e30f;
    const int nt = 160, np = 320;
    for (int i = 0; i <= nt; ++i) {
      const float th = gpu::k_pi * float(i) / float(nt);
      for (int j = 0; j < np; ++j) {
        const float ph = gpu::k_two_pi * float(j) / float(np);
        for (int ring = 0; ring < 2; ++ring) {
          // ring 0: the ellipsoid's surface; ring 1: the ellipse (normal offset 0), scaled inward.
          const glm::vec3 s = ring == 0 ? glm::vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th))
                                        : glm::vec3(std::cos(ph), std::sin(ph), 0.0f) * (float(i) / float(nt));
          if (ring == 1 && j % 4 != 0) continue;
          const glm::vec3 q = project(f, r.position + s.x * m0 + s.y * m1 + s.z * m2);
          min_z = std::min(min_z, q.z);
          if (q.z <= 0.0f) continue;
          lo = glm::min(lo, glm::vec2(q));
          hi = glm::max(hi, glm::vec2(q));
        }
      }
    }
    ++tested;
    if (whole) continue;  // nothing to check: every pixel may see it
    ASSERT_GT(min_z, 0.0f) << "case " << c << ": bounds " << b.x << "," << b.y << ".." << b.z << "," << b.w
                           << " for an ellipsoid that reaches behind the eye";
    ++in_front;
    // Contained: every sampled point's projection, clamped to the image, lies in the rectangle.
    const glm::vec2 size(float(f.width), float(f.height));
    const glm::vec2 clo = glm::clamp(lo, glm::vec2(0.0f), size), chi = glm::clamp(hi, glm::vec2(0.0f), size);
    EXPECT_LE(b.x, clo.x) << "case " << c;
    EXPECT_LE(b.y, clo.y) << "case " << c;
    EXPECT_GE(b.z, chi.x) << "case " << c;
    EXPECT_GE(b.w, chi.y) << "case " << c;
    // Tight: a side inside the image is within 2 px of the sampled extreme (1 px is the margin).
    const float slack[4] = {clo.x - b.x, clo.y - b.y, b.z - chi.x, b.w - chi.y};
    const bool inside[4] = {lo.x > 0.0f, lo.y > 0.0f, hi.x < size.x, hi.y < size.y};
    for (int k = 0; k < 4; ++k) {
      if (!inside[k]) continue;
      ++tight_sides;
      worst_slack = std::max(worst_slack, slack[k]);
      EXPECT_LE(slack[k], 2.0f) << "case " << c << " side " << k;
    }
  }
  RecordProperty("cases_in_front", in_front);
  RecordProperty("worst_slack_px", std::to_string(worst_slack));
  EXPECT_GT(in_front, tested / 2);
  EXPECT_GT(tight_sides, 400);
  std::printf("ellipsoid bounds: %d cases, %d in front, %d sides inside the image, worst slack %.4f px\n", tested,
              in_front, tight_sides, double(worst_slack));
}

TEST(IcBuildSteps, EllipsoidBoundsOfThreeEqualAxesAreTheSpheres) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  float worst = 0.0f;
  int finite_cases = 0;
  for (int c = 0; c < 500; ++c) {
    const gpu::FrameUniforms f = camera_looking(glm::vec3(u01(rng), u01(rng), u01(rng)) * 2.0f, random_unit(rng),
                                                0.3f + 0.9f * u01(rng), 160, 120);
    const glm::vec3 d = gpu::camera_direction(f, (1.4f * u01(rng) - 0.2f) * 160.0f, (1.4f * u01(rng) - 0.2f) * 120.0f);
    const float r = 0.05f + 0.6f * u01(rng);
    const glm::vec3 centre = f.cam_position + (1.02f * r + 4.0f * u01(rng)) * d / glm::dot(d, f.cam_forward);
    // An orthonormal frame at random.
    const glm::vec3 a = random_unit(rng);
    const glm::vec3 bb = glm::normalize(glm::cross(a, random_unit(rng)));
    const glm::vec3 cc = glm::cross(a, bb);
    const glm::vec4 s = gpu::ic_screen_bounds(f, centre, r);
    const glm::vec4 e = gpu::ic_screen_bounds_ellipsoid(f, centre, r * a, r * bb, r * cc);
    for (int k = 0; k < 4; ++k) {
      const float diff = std::fabs(s[k] - e[k]);
      worst = std::max(worst, diff);
      EXPECT_LE(diff, 1e-3f * std::max(1.0f, std::fabs(s[k]))) << "case " << c << " component " << k << ": sphere "
                                                                << s[k] << ", ellipsoid " << e[k];
    }
    finite_cases += s != glm::vec4(0.0f, 0.0f, 160.0f, 120.0f);
  }
  EXPECT_GT(finite_cases, 300);
  RecordProperty("worst_difference_px", std::to_string(worst));
  std::printf("sphere vs ellipsoid bounds: worst difference %.6f px over %d cases not the whole image\n", double(worst),
              finite_cases);
}

TEST(IcBuildSteps, EllipsesAreBinnedInEveryTileTheirWeightReaches) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  IcSettings s;
  use_metric(s, IcMetric::Hessian);
  const gpu::IcPush push = ic_push(s, 4.0f, 8);
  ASSERT_EQ(push.accuracy, 1.0f);
  ASSERT_EQ(push.metric, gpu::k_ic_metric_hessian);
  const uint32_t ts = gpu::k_ic_tile_size;
  int reached_pixels = 0, extra_tiles = 0, binned_tiles = 0;
  for (int c = 0; c < 40; ++c) {
    const gpu::FrameUniforms f = camera_looking(glm::vec3(u01(rng), u01(rng), u01(rng)), random_unit(rng),
                                                0.4f + 0.6f * u01(rng), 100, 76);
    std::vector<gpu::IcRecord> records;
    for (int i = 0; i < 12; ++i) {
      const glm::vec3 d = gpu::camera_direction(f, u01(rng) * 100.0f, u01(rng) * 76.0f);
      const float ru = 0.03f + 0.3f * u01(rng);
      // Facing the camera more or less, so that the plane is seen.
      glm::vec3 n = random_unit(rng);
      if (glm::dot(n, d) > 0.0f) n = -n;
      const float rv = ru * (1.0f + 3.0f * u01(rng));
      // In front of the eye (bounds other than the whole image), some partly off screen.
      records.push_back(ellipse_record(f.cam_position + (1.2f * rv + 0.1f + 3.0f * u01(rng)) * d, n, rng, ru, rv));
    }
    const TileBins bins = bin_records(f, push.accuracy, records);
    auto binned = [&](uint32_t tile, uint32_t r) {
      const auto begin = bins.entries.begin() + bins.offsets[tile], end = bins.entries.begin() + bins.offsets[tile + 1];
      return std::find(begin, end, r) != end;
    };
    for (uint32_t ri = 0; ri < records.size(); ++ri) {
      const gpu::IcRecord& r = records[ri];
      const glm::vec3 v = glm::cross(r.normal, r.axis_u);
      glm::uvec4 reached(~0u, ~0u, 0u, 0u);
      bool any = false;
      for (uint32_t y = 0; y < f.height; ++y) {
        for (uint32_t x = 0; x < f.width; ++x) {
          const glm::vec3 dir = gpu::camera_direction(f, float(x) + 0.5f, float(y) + 0.5f);
          const uint32_t tile = (y / ts) * bins.tiles_x + x / ts;
          // Two surface points the pixel may see: on the record's plane with its normal, and the
          // middle of the ray's chord through the ellipsoid (in the record's axes a unit sphere).
          std::vector<glm::vec3> points;
          const float den = glm::dot(dir, r.normal);
          if (std::fabs(den) > 1e-6f) {
            const float t = glm::dot(r.position - f.cam_position, r.normal) / den;
            if (t > 0.0f) points.push_back(f.cam_position + t * dir);
          }
          const glm::vec3 o = f.cam_position - r.position;
          const glm::vec3 os(glm::dot(o, r.axis_u) / r.radius, glm::dot(o, v) / r.radius_v, glm::dot(o, r.normal) / r.radius);
          const glm::vec3 ds(glm::dot(dir, r.axis_u) / r.radius, glm::dot(dir, v) / r.radius_v, glm::dot(dir, r.normal) / r.radius);
          const float qa = glm::dot(ds, ds), qb = glm::dot(os, ds), qc = glm::dot(os, os) - 1.0f;
          if (qb * qb - qa * qc > 0.0f && -qb / qa > 0.0f) points.push_back(f.cam_position + (-qb / qa) * dir);
          for (const glm::vec3& p : points) {
            if (!(gpu::ic_weight(r, p, r.normal, push) > 0.0f)) continue;
            ++reached_pixels;
            any = true;
            reached = glm::uvec4(std::min(reached.x, x / ts), std::min(reached.y, y / ts), std::max(reached.z, x / ts),
                                 std::max(reached.w, y / ts));
            ASSERT_TRUE(binned(tile, ri)) << "case " << c << " record " << ri << " (radii " << r.radius << ", "
                                          << r.radius_v << ") has weight at pixel " << x << "," << y
                                          << " but is not in its tile";
          }
        }
      }
      // Not much more: no binned tile more than 16 pixels (one tile when tiles were 16 px, two of
      // today's 8 px) beyond the ones its weight reaches.
      const uint32_t slack = std::max(1u, 16u / ts);
      for (uint32_t ty = 0; ty < bins.tiles_y; ++ty)
        for (uint32_t tx = 0; tx < bins.tiles_x; ++tx) {
          if (!binned(ty * bins.tiles_x + tx, ri)) continue;
          ++binned_tiles;
          if (!any) {
            ++extra_tiles;
            continue;
          }
          const bool near =
              tx + slack >= reached.x && tx <= reached.z + slack && ty + slack >= reached.y && ty <= reached.w + slack;
          EXPECT_TRUE(near) << "case " << c << " record " << ri << " binned in tile " << tx << "," << ty
                            << " far from the tiles " << reached.x << "," << reached.y << ".." << reached.z << ","
                            << reached.w << " its weight reaches";
          extra_tiles += !(tx >= reached.x && tx <= reached.z && ty >= reached.y && ty <= reached.w);
        }
    }
  }
  EXPECT_GT(reached_pixels, 10000);
  std::printf("ellipse binning: %d pixel hits, %d binned tiles, %d outside the reached tiles' rectangle\n", reached_pixels,
              binned_tiles, extra_tiles);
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

// camera_project (the record overlay's projection) inverts camera_direction.
TEST(IcBuildSteps, CameraProjectInvertsCameraDirection) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  float worst = 0.0f;
  for (int i = 0; i < 200; ++i) {
    const gpu::FrameUniforms f = camera_looking(glm::vec3(u01(rng), u01(rng), u01(rng)) * 4.0f - 2.0f, random_unit(rng),
                                                0.2f + u01(rng), 160, 120);
    const glm::vec2 px(u01(rng) * 160.0f, u01(rng) * 120.0f);
    glm::vec2 back;
    ASSERT_TRUE(gpu::camera_project(f, f.cam_position + (0.5f + 4.0f * u01(rng)) * gpu::camera_direction(f, px.x, px.y), back));
    worst = std::max(worst, glm::length(back - px));
    EXPECT_FALSE(gpu::camera_project(f, f.cam_position - f.cam_forward, back)) << "behind the eye";
  }
  std::printf("camera_project(camera_direction(px)): worst %.3g px\n", double(worst));
  EXPECT_LT(worst, 1e-2f);
}

}  // namespace
}  // namespace icvk::test

// The record-budget search's next knob: the model's step with one build, interpolation strictly
// inside a bracket, and the valid range.
TEST(IcBudgetKnob, StepsByTheModelThenStaysInsideTheBracket) {
  icvk::IcSettings h;
  icvk::use_metric(h, icvk::IcMetric::Hessian);
  // One build at eps 1e-3 made 250 of 1000: records ~ eps^-1/2 aims at 0.85 * 1000 -> eps (250/850)^2 1e-3.
  const float first = icvk::next_budget_knob(h, {{1e-3f, 250u}}, 1000);
  EXPECT_NEAR(first, 1e-3 * std::pow(250.0 / 850.0, 2.0), 1e-6);
  // Bracketed: strictly between the two knobs, nearer the one whose count is nearer.
  const float inside = icvk::next_budget_knob(h, {{1e-3f, 800u}, {1e-4f, 1400u}}, 1000);
  EXPECT_LT(inside, 1e-3f);
  EXPECT_GT(inside, 1e-4f);
  EXPECT_GT(std::log(inside), 0.5 * (std::log(1e-3) + std::log(1e-4)));
  // Too many records: a larger threshold; the split sphere's a stays within (0.01, 1].
  EXPECT_GT(icvk::next_budget_knob(h, {{1e-3f, 4000u}}, 1000), 1e-3f);
  icvk::IcSettings w;
  EXPECT_LE(icvk::next_budget_knob(w, {{0.9f, 10u}}, 100000), 1.0f);
  EXPECT_GE(icvk::next_budget_knob(w, {{0.02f, 100000u}}, 10), 0.01f);
  EXPECT_EQ(icvk::next_budget_knob(w, {}, 1000), w.accuracy);
}
