// The irradiance-cache file (src/ic/cache_file.h, docs/cache-file.md): every field survives a round
// trip bit for bit, the bytes sit where the document says, and every kind of damage (truncation at
// any length, a flipped byte, another magic or version, non-finite records) is an IoError naming
// the file, never garbage.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "ic/cache_compat.h"
#include "ic/cache_file.h"
#include "util/hash.h"
#include "io/image_io.h"
#include "shared/ic_common.h"
#include "study/reference.h"

namespace {

namespace fs = std::filesystem;
using icvk::CacheFile;
using icvk::IoError;
using icvk::gpu::IcRecord;

class CacheFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("icvk-cache-file-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path file(const std::string& name) const { return dir_ / name; }

  static void write_bytes(const fs::path& path, const std::vector<uint8_t>& bytes, size_t count) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(count));
  }

  // The message of the IoError reading `path` throws ("" when it reads fine).
  static std::string read_error(const fs::path& path) {
    try {
      icvk::read_cache_file(path);
    } catch (const IoError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

// A record whose every field has its own value (radius > 0, unit normal, radius_v >= radius, a
// unit tangent axis_u: a valid record).
IcRecord record(uint32_t i) {
  IcRecord r{};
  float v = 0.25f + float(i);
  auto next = [&v] { return v += 0.125f; };
  r.position = glm::vec3(next(), -next(), next());
  r.radius = next();
  r.normal = glm::normalize(glm::vec3(1.0f, 2.0f + float(i), -3.0f));
  r.harmonic_distance = next();
  r.irradiance = glm::vec3(next(), next(), next());
  r.min_distance = next();
  r.rot_grad_r = glm::vec3(next(), -next(), next());
  r.radius_unclamped = next();
  r.rot_grad_g = glm::vec3(next(), next(), -next());
  r.radius_min = next();
  r.rot_grad_b = glm::vec3(-next(), next(), next());
  r.radius_max = next();
  r.trans_grad_r = glm::vec3(next(), next(), next());
  r.pixel_width = next();
  r.trans_grad_g = glm::vec3(-next(), next(), next());
  r.site = 1000u + i;
  r.trans_grad_b = glm::vec3(next(), next(), -next());
  r.level_flags = (i % 5u) | icvk::gpu::k_ic_record_min_clamped | icvk::gpu::k_ic_record_aspect_clamped;
  r.axis_u = glm::normalize(glm::cross(r.normal, glm::vec3(0.0f, 0.0f, 1.0f)));  // a unit tangent
  r.radius_v = next();
  r.hess_r = glm::vec3(-next(), next(), next());
  r.lambda_u = -next();
  r.hess_g = glm::vec3(next(), -next(), next());
  r.lambda_v = next();
  r.hess_b = glm::vec3(next(), next(), -next());
  r.radius_v_unclamped = next();
  return r;
}

CacheFile sample_file(uint32_t records) {
  CacheFile f;
  f.scene_hash = 0x0123456789abcdefull;
  f.origin = glm::dvec3(1e6, -2.5, 0.1);
  f.camera.position = glm::vec3(0.5f, 1.0f, 3.0f);
  f.camera.forward = glm::vec3(0.0f, 0.0f, -1.0f);
  f.camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
  f.camera.vertical_fov_deg = 39.5f;
  f.camera.width = 320;
  f.camera.height = 240;
  icvk::IcSettings s;
  s.accuracy = 0.3f;
  s.metric = icvk::IcMetric::TabellionLamorlette;
  s.rays = 800;
  s.gradients = false;
  s.min_px = 3.5f;
  s.max_px = 40.0f;
  s.cache_direct = true;
  s.error = 5e-6f;       // Hessian settings: stored whatever the metric
  s.max_aspect = 2.5f;
  f.settings = icvk::cache_file_settings(s, 6, 2);
  f.icvk_version = "9.8.7-test";
  for (uint32_t i = 0; i < records; ++i) f.records.push_back(record(i));
  return f;
}

TEST_F(CacheFileTest, RoundTripKeepsEveryFieldExactly) {
  const CacheFile in = sample_file(5);
  icvk::write_cache_file(file("a.icc"), in);
  const CacheFile out = icvk::read_cache_file(file("a.icc"));
  EXPECT_EQ(out.version, icvk::k_cache_file_version);
  EXPECT_EQ(out.scene_hash, in.scene_hash);
  EXPECT_EQ(out.origin, in.origin);
  EXPECT_EQ(out.camera.position, in.camera.position);
  EXPECT_EQ(out.camera.forward, in.camera.forward);
  EXPECT_EQ(out.camera.up, in.camera.up);
  EXPECT_EQ(out.camera.vertical_fov_deg, in.camera.vertical_fov_deg);
  EXPECT_EQ(out.camera.width, 320u);
  EXPECT_EQ(out.camera.height, 240u);
  const icvk::CacheFileSettings &a = in.settings, &b = out.settings;
  EXPECT_EQ(b.accuracy, 0.3f);
  EXPECT_EQ(b.metric, icvk::IcMetric::TabellionLamorlette);
  EXPECT_EQ(b.rays, 800u);
  EXPECT_EQ(b.strata_m, a.strata_m);
  EXPECT_EQ(b.strata_n, a.strata_n);
  EXPECT_EQ(b.bounces, 5u);  // max depth 6 - 1
  EXPECT_EQ(b.max_depth, 6u);
  EXPECT_EQ(b.rr_start_depth, 2u);
  EXPECT_EQ(b.flags, a.flags);
  EXPECT_EQ(b.flags & icvk::gpu::k_ic_gradients, 0u);
  EXPECT_NE(b.flags & icvk::gpu::k_ic_cache_direct, 0u);
  EXPECT_EQ(b.min_px, 3.5f);
  EXPECT_EQ(b.max_px, 40.0f);
  EXPECT_EQ(b.coverage_threshold, a.coverage_threshold);
  EXPECT_EQ(b.world_min_fraction, a.world_min_fraction);
  EXPECT_EQ(b.world_max_fraction, a.world_max_fraction);
  EXPECT_EQ(b.hessian, icvk::gpu::k_ic_hessian_none);  // tl with Ward & Heckbert gradients
  EXPECT_EQ(b.error, 5e-6f);
  EXPECT_EQ(b.max_aspect, 2.5f);
  EXPECT_EQ(out.icvk_version, "9.8.7-test");
  ASSERT_EQ(out.records.size(), in.records.size());
  for (size_t i = 0; i < in.records.size(); ++i) {
    EXPECT_EQ(std::memcmp(&out.records[i], &in.records[i], sizeof(IcRecord)), 0) << "record " << i;
    // The Hessian fields by name too (memcmp would pass a struct that lost them both sides).
    const IcRecord &x = in.records[i], &y = out.records[i];
    EXPECT_EQ(y.axis_u, x.axis_u);
    EXPECT_EQ(y.radius_v, x.radius_v);
    EXPECT_EQ(y.hess_r, x.hess_r);
    EXPECT_EQ(y.hess_g, x.hess_g);
    EXPECT_EQ(y.hess_b, x.hess_b);
    EXPECT_EQ(y.lambda_u, x.lambda_u);
    EXPECT_EQ(y.lambda_v, x.lambda_v);
    EXPECT_EQ(y.radius_v_unclamped, x.radius_v_unclamped);
    EXPECT_NE(y.level_flags & icvk::gpu::k_ic_record_aspect_clamped, 0u);
  }
}

TEST_F(CacheFileTest, RoundTripKeepsTheHessianSettings) {
  CacheFile in = sample_file(2);
  icvk::IcSettings s;
  icvk::use_metric(s, icvk::IcMetric::Hessian);
  s.hessian = icvk::IcHessian::Radiometric;
  s.error = 3e-6f;
  s.max_aspect = 3.5f;
  s.second_order = true;
  in.settings = icvk::cache_file_settings(s, 8, 3);
  icvk::write_cache_file(file("h.icc"), in);
  const CacheFile out = icvk::read_cache_file(file("h.icc"));
  const icvk::CacheFileSettings& b = out.settings;
  EXPECT_EQ(b.metric, icvk::IcMetric::Hessian);
  EXPECT_EQ(b.hessian, icvk::gpu::k_ic_hessian_radiometric);
  EXPECT_EQ(b.error, 3e-6f);
  EXPECT_EQ(b.max_aspect, 3.5f);
  EXPECT_EQ(b.min_px, 1.5f);  // the Hessian metric's pixel clamps
  EXPECT_EQ(b.max_px, 64.0f);
  EXPECT_NE(b.flags & icvk::gpu::k_ic_second_order, 0u);
  for (icvk::IcHessian h : {icvk::IcHessian::Occlusion, icvk::IcHessian::Geometric}) {
    s.hessian = h;
    in.settings = icvk::cache_file_settings(s, 8, 3);
    EXPECT_EQ(icvk::decode_cache_file(icvk::encode_cache_file(in), "x.icc").settings.hessian, in.settings.hessian);
  }
  // An unknown variant is a corrupt header.
  in.settings.hessian = 7;
  icvk::write_cache_file(file("h7.icc"), in);
  EXPECT_NE(read_error(file("h7.icc")).find("unknown Hessian variant 7"), std::string::npos) << read_error(file("h7.icc"));
}

TEST_F(CacheFileTest, BytesSitWhereTheFormatDocumentSays) {
  const CacheFile in = sample_file(2);
  const std::vector<uint8_t> b = icvk::encode_cache_file(in);
  ASSERT_EQ(b.size(), 216u + 2u * 256u + 8u);
  auto u32 = [&b](size_t at) {
    uint32_t v = 0;
    for (size_t i = 0; i < 4; ++i) v |= uint32_t{b[at + i]} << (8 * i);
    return v;
  };
  auto u64 = [&](size_t at) { return uint64_t{u32(at)} | (uint64_t{u32(at + 4)} << 32); };
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data()), 8), "ICVKCACH");
  EXPECT_EQ(u32(8), 4u);
  EXPECT_EQ(u32(12), 216u);
  EXPECT_EQ(u32(16), 256u);
  EXPECT_EQ(u32(20), 0u);  // irradiance records: order 0
  EXPECT_EQ(u64(24), 2u);
  EXPECT_EQ(u64(32), in.scene_hash);
  EXPECT_EQ(std::bit_cast<double>(u64(40)), 1e6);
  EXPECT_EQ(std::bit_cast<float>(u32(64 + 36)), 39.5f);  // fov after three vec3s
  EXPECT_EQ(u32(104), 320u);
  EXPECT_EQ(std::bit_cast<float>(u32(112)), 0.3f);
  EXPECT_EQ(u32(116), 1u);  // tl
  EXPECT_EQ(u32(120), 800u);
  EXPECT_EQ(u32(144), in.settings.flags);
  EXPECT_EQ(std::bit_cast<float>(u32(148)), 3.5f);
  EXPECT_EQ(std::bit_cast<float>(u32(152)), 40.0f);
  EXPECT_EQ(std::bit_cast<float>(u32(164)), in.settings.world_max_fraction);
  // Version 2's Hessian settings after world_max_fraction, then a reserved word.
  EXPECT_EQ(u32(168), icvk::gpu::k_ic_hessian_none);
  EXPECT_EQ(std::bit_cast<float>(u32(172)), 5e-6f);
  EXPECT_EQ(std::bit_cast<float>(u32(176)), 2.5f);
  EXPECT_EQ(u32(180), 0u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data() + 184)), "9.8.7-test");
  // Records: the fields in types.h order, one 32-bit word per component.
  const size_t r0 = 216, r1 = 216 + 256;
  const IcRecord &a = in.records[0], &c = in.records[1];
  EXPECT_EQ(std::bit_cast<float>(u32(r0)), a.position.x);
  EXPECT_EQ(std::bit_cast<float>(u32(r0 + 12)), a.radius);
  EXPECT_EQ(std::bit_cast<float>(u32(r0 + 16 + 4)), a.normal.y);
  EXPECT_EQ(std::bit_cast<float>(u32(r0 + 60)), a.radius_unclamped);
  EXPECT_EQ(std::bit_cast<float>(u32(r0 + 108)), a.pixel_width);
  EXPECT_EQ(u32(r0 + 124), a.site);
  EXPECT_EQ(u32(r1 + 124), c.site);
  EXPECT_EQ(u32(r1 + 140), c.level_flags);
  for (const size_t at : {r0, r1}) {
    const IcRecord& r = at == r0 ? a : c;
    EXPECT_EQ(std::bit_cast<float>(u32(at + 144)), r.axis_u.x);
    EXPECT_EQ(std::bit_cast<float>(u32(at + 152)), r.axis_u.z);
    EXPECT_EQ(std::bit_cast<float>(u32(at + 156)), r.radius_v);
    EXPECT_EQ(std::bit_cast<float>(u32(at + 160)), r.hess_r.x);
    EXPECT_EQ(std::bit_cast<float>(u32(at + 168)), r.hess_r.z);
    EXPECT_EQ(std::bit_cast<float>(u32(at + 172)), r.lambda_u);
    EXPECT_EQ(std::bit_cast<float>(u32(at + 176 + 4)), r.hess_g.y);
    EXPECT_EQ(std::bit_cast<float>(u32(at + 188)), r.lambda_v);
    EXPECT_EQ(std::bit_cast<float>(u32(at + 192)), r.hess_b.x);
    EXPECT_EQ(std::bit_cast<float>(u32(at + 204)), r.radius_v_unclamped);
  }
  EXPECT_EQ(u64(b.size() - 8), icvk::fnv1a(b.data(), b.size() - 8));
  // The checksum is the standard FNV-1a 64 (its published test vectors), as the document says.
  EXPECT_EQ(icvk::fnv1a("a", 1), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(icvk::fnv1a("foobar", 6), 0x85944171f73967e8ull);
}

TEST_F(CacheFileTest, EmptyCacheIsAllowed) {
  icvk::write_cache_file(file("empty.icc"), sample_file(0));
  EXPECT_EQ(fs::file_size(file("empty.icc")), 224u);
  EXPECT_TRUE(icvk::read_cache_file(file("empty.icc")).records.empty());
}

TEST_F(CacheFileTest, TruncationAtEveryLengthIsAnErrorNamingTheFile) {
  const std::vector<uint8_t> b = icvk::encode_cache_file(sample_file(3));
  const fs::path path = file("cut.icc");
  for (size_t n = 0; n < b.size(); ++n) {
    write_bytes(path, b, n);
    const std::string e = read_error(path);
    ASSERT_NE(e.find(path.string()), std::string::npos) << "length " << n << ": '" << e << "'";
    const char* expected = n == 0 ? "empty" : "truncated";
    EXPECT_NE(e.find(expected), std::string::npos) << "length " << n << ": " << e;
  }
  // Bytes after the end are an error too.
  std::vector<uint8_t> longer = b;
  longer.push_back(0);
  write_bytes(path, longer, longer.size());
  EXPECT_NE(read_error(path).find("1 bytes after the end"), std::string::npos) << read_error(path);
}

TEST_F(CacheFileTest, FlippedByteIsAChecksumError) {
  const std::vector<uint8_t> b = icvk::encode_cache_file(sample_file(2));
  const fs::path path = file("flip.icc");
  // Past the fields read before the checksum (magic, version, sizes, count), any flipped bit is a
  // checksum mismatch; before them, some other clear error.
  for (size_t at = 0; at < b.size(); ++at) {
    std::vector<uint8_t> c = b;
    c[at] ^= 0x10;
    write_bytes(path, c, c.size());
    const std::string e = read_error(path);
    ASSERT_NE(e.find(path.string()), std::string::npos) << "byte " << at << ": '" << e << "'";
    if (at >= 32) {
      EXPECT_NE(e.find("checksum mismatch"), std::string::npos) << "byte " << at << ": " << e;
    }
  }
}

TEST_F(CacheFileTest, WrongMagicAndOtherVersionsAreNamed) {
  std::vector<uint8_t> b = icvk::encode_cache_file(sample_file(1));
  const fs::path path = file("bad.icc");
  std::vector<uint8_t> c = b;
  c[0] = 'X';
  write_bytes(path, c, c.size());
  EXPECT_NE(read_error(path).find("not an icvk cache file"), std::string::npos) << read_error(path);
  c = b;
  c[8] = 5;
  write_bytes(path, c, c.size());
  std::string e = read_error(path);
  EXPECT_NE(e.find("version 5"), std::string::npos) << e;
  EXPECT_NE(e.find("only version 4"), std::string::npos) << e;
  // A version 1 file as the icvk before Hessian records wrote it: a 200-byte header, 144-byte
  // records, the checksum. Refused by its version, both named, with what to do.
  std::vector<uint8_t> v1(b.begin(), b.begin() + 8);
  auto put = [&v1](uint32_t v) {
    for (int i = 0; i < 4; ++i) v1.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  put(1);
  put(200);
  put(144);
  put(0);
  put(1);
  put(0);
  v1.resize(200 + 144, 0);
  const uint64_t sum = icvk::fnv1a(v1.data(), v1.size());
  put(static_cast<uint32_t>(sum));
  put(static_cast<uint32_t>(sum >> 32));
  write_bytes(path, v1, v1.size());
  e = read_error(path);
  EXPECT_NE(e.find(path.string() + ": cache file format version 1, but this icvk reads only version 4"), std::string::npos)
      << e;
  EXPECT_NE(e.find("write the cache again"), std::string::npos) << e;
  // Another kind of file altogether.
  const std::string png = "\x89PNG\r\n\x1a\n";
  write_bytes(path, std::vector<uint8_t>(png.begin(), png.end()), png.size());
  EXPECT_NE(read_error(path).find("not an icvk cache file"), std::string::npos) << read_error(path);
  EXPECT_NE(read_error(file("missing.icc")).find("missing.icc: cannot read"), std::string::npos);
  EXPECT_NE(read_error(dir_).find("cannot read"), std::string::npos) << read_error(dir_);
}

TEST_F(CacheFileTest, NonFiniteOrImpossibleRecordsAreRejected) {
  const fs::path path = file("nan.icc");
  CacheFile f = sample_file(3);
  f.records[1].irradiance.y = std::numeric_limits<float>::quiet_NaN();
  icvk::write_cache_file(path, f);  // a valid checksum over a bad value
  std::string e = read_error(path);
  EXPECT_NE(e.find("record 1: field irradiance is not finite"), std::string::npos) << e;
  f = sample_file(3);
  f.records[2].trans_grad_b.z = std::numeric_limits<float>::infinity();
  icvk::write_cache_file(path, f);
  e = read_error(path);
  EXPECT_NE(e.find("record 2: field trans_grad_b is not finite"), std::string::npos) << e;
  f = sample_file(3);
  f.records[0].radius = 0.0f;
  icvk::write_cache_file(path, f);
  EXPECT_NE(read_error(path).find("record 0: radius 0 is not positive"), std::string::npos) << read_error(path);
  f = sample_file(3);
  f.records[0].normal = glm::vec3(0.0f);
  icvk::write_cache_file(path, f);
  EXPECT_NE(read_error(path).find("record 0: normal has length 0"), std::string::npos) << read_error(path);
  f = sample_file(1);
  f.settings.accuracy = std::numeric_limits<float>::quiet_NaN();
  icvk::write_cache_file(path, f);
  EXPECT_NE(read_error(path).find("accuracy"), std::string::npos) << read_error(path);
}

// Radiance records of order 3: 9 coefficients of 15 floats after the records, each with its own value.
CacheFile radiance_file(uint32_t records) {
  CacheFile f = sample_file(records);
  f.rc_order = 3;
  const size_t floats = icvk::cache_coefficient_floats(3);
  for (size_t i = 0; i < records * floats; ++i) f.coefficients.push_back(0.5f - 0.001f * float(i));
  return f;
}

TEST_F(CacheFileTest, RadianceRecordsKeepTheirOrderAndEveryCoefficient) {
  const CacheFile in = radiance_file(3);
  ASSERT_EQ(icvk::cache_coefficient_floats(3), 9u * 15u);
  const std::vector<uint8_t> b = icvk::encode_cache_file(in);
  // The header's order word, the records, then 135 floats per record, then the checksum.
  ASSERT_EQ(b.size(), 216u + 3u * 256u + 3u * 135u * 4u + 8u);
  auto u32 = [&b](size_t at) {
    uint32_t v = 0;
    for (size_t i = 0; i < 4; ++i) v |= uint32_t{b[at + i]} << (8 * i);
    return v;
  };
  EXPECT_EQ(u32(20), 3u);
  const size_t c0 = 216 + 3 * 256;
  EXPECT_EQ(std::bit_cast<float>(u32(c0)), in.coefficients[0]);
  EXPECT_EQ(std::bit_cast<float>(u32(c0 + 4 * 136)), in.coefficients[136]);  // record 1, coefficient 0, mu green
  icvk::write_cache_file(file("rc.icc"), in);
  const CacheFile out = icvk::read_cache_file(file("rc.icc"));
  EXPECT_EQ(out.rc_order, 3u);
  EXPECT_EQ(out.coefficients, in.coefficients);
  ASSERT_EQ(out.records.size(), 3u);
  EXPECT_EQ(out.records[2].site, in.records[2].site);
  // Cut anywhere, it is truncated; a byte more, trailing bytes.
  const fs::path path = file("rc-cut.icc");
  for (size_t n : {size_t{224}, b.size() - 9, b.size() - 1}) {
    write_bytes(path, b, n);
    EXPECT_NE(read_error(path).find("truncated"), std::string::npos) << n << ": " << read_error(path);
  }
  // The coefficients must fit the records (a writer's bug, not bad input).
  CacheFile short_of = in;
  short_of.coefficients.pop_back();
  EXPECT_THROW(icvk::encode_cache_file(short_of), std::logic_error);
}

TEST_F(CacheFileTest, BadRadianceOrdersAndCoefficientsAreRejected) {
  const fs::path path = file("rc-bad.icc");
  CacheFile f = radiance_file(2);
  f.coefficients[135 + 15 * 4 + 7] = std::numeric_limits<float>::infinity();  // record 1, coefficient 4
  icvk::write_cache_file(path, f);
  std::string e = read_error(path);
  EXPECT_NE(e.find(path.string() + ": record 1: radiance coefficient 4 is not finite"), std::string::npos) << e;
  // An order above the highest the kernels have, with a valid checksum.
  f = sample_file(0);
  f.rc_order = 11;
  icvk::write_cache_file(path, f);
  e = read_error(path);
  EXPECT_NE(e.find("radiance records of order 11, above the highest, 10"), std::string::npos) << e;
  // An irradiance file's records read as radiance records (the order word changed): the sizes disagree.
  std::vector<uint8_t> b = icvk::encode_cache_file(sample_file(2));
  b[20] = 2;
  write_bytes(path, b, b.size());
  e = read_error(path);
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
}

TEST_F(CacheFileTest, FailedWriteLeavesTheOldFile) {
  const fs::path path = file("keep.icc");
  icvk::write_cache_file(path, sample_file(1));
  EXPECT_THROW(icvk::write_cache_file(dir_ / "no-such-dir" / "x.icc", sample_file(1)), IoError);
  EXPECT_EQ(icvk::read_cache_file(path).records.size(), 1u);
}

TEST(CacheSceneHash, CoversGeometryMaterialsAndSkyButNotTheCamera) {
  icvk::Scene s;
  icvk::Material white;
  white.name = "white";
  s.materials.push_back(white);
  s.positions = {glm::vec3(0.0f), glm::vec3(1.0f, 0.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f)};
  s.material_ids = {0};
  const uint64_t h = icvk::scene_content_hash(s);
  icvk::Scene t = s;
  t.camera.position = glm::vec3(5.0f);
  t.camera.width = 17;
  EXPECT_EQ(icvk::scene_content_hash(t), h);
  t = s;
  t.materials[0].albedo.y = 0.5f;
  EXPECT_NE(icvk::scene_content_hash(t), h);
  t = s;
  t.materials[0].emission.x = 1.0f;
  EXPECT_NE(icvk::scene_content_hash(t), h);
  t = s;
  t.positions[2].z = 1e-3f;
  EXPECT_NE(icvk::scene_content_hash(t), h);
  t = s;
  t.sky_radiance = glm::vec3(0.1f);
  EXPECT_NE(icvk::scene_content_hash(t), h);
}

}  // namespace

namespace {

icvk::CacheFileSettings settings_of(const icvk::IcSettings& s, uint32_t max_depth = 8) {
  return icvk::cache_file_settings(s, max_depth, 3);
}

// Whether `list` holds an entry starting with `prefix`.
bool has(const std::vector<std::string>& list, const std::string& prefix) {
  for (const std::string& s : list)
    if (s.rfind(prefix, 0) == 0) return true;
  return false;
}

TEST(CacheCompatibility, SameSettingsAgree) {
  const icvk::CacheCompatibility c = icvk::compare_cache_settings(settings_of({}), settings_of({}));
  EXPECT_TRUE(c.errors.empty());
  EXPECT_TRUE(c.notes.empty());
}

TEST(CacheCompatibility, WhatRecordsMeanMustAgree) {
  icvk::IcSettings tl;
  tl.metric = icvk::IcMetric::TabellionLamorlette;
  icvk::CacheCompatibility c = icvk::compare_cache_settings(settings_of({}), settings_of(tl));
  EXPECT_TRUE(has(c.errors, "metric: the file's ward, this render's tl")) << ::testing::PrintToString(c.errors);
  icvk::IcSettings direct;
  direct.cache_direct = true;
  c = icvk::compare_cache_settings(settings_of({}), settings_of(direct));
  EXPECT_TRUE(has(c.errors, "--ic-cache-direct: the file's off, this render's on")) << ::testing::PrintToString(c.errors);
  // Bounces compare as the kernels see them: --bounces 7 is the same as max depth 8's default.
  icvk::IcSettings seven;
  seven.bounces = 7;
  EXPECT_TRUE(icvk::compare_cache_settings(settings_of({}), settings_of(seven)).errors.empty());
  c = icvk::compare_cache_settings(settings_of({}), settings_of({}, 4));
  EXPECT_TRUE(has(c.errors, "gather bounces: the file's 7, this render's 3")) << ::testing::PrintToString(c.errors);
}

TEST(CacheCompatibility, PlacementSettingsAreNotedNotRefused) {
  icvk::IcSettings other;
  other.accuracy = 0.25f;
  other.rays = 400;
  other.min_px = 3.0f;
  other.gradients = false;
  other.neighbor_clamp = true;
  const icvk::CacheCompatibility c = icvk::compare_cache_settings(settings_of({}), settings_of(other));
  EXPECT_TRUE(c.errors.empty()) << ::testing::PrintToString(c.errors);
  for (const char* what : {"--ic-accuracy: the file's 0.4, this render's 0.25", "strata:", "footprint px: the file's 6..48, this render's 3..48",
                           "gradients: the file's on, this render's off", "neighbor-clamp: the file's off, this render's on"})
    EXPECT_TRUE(has(c.notes, what)) << what << " in " << ::testing::PrintToString(c.notes);
}

}  // namespace
