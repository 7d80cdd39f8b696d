#include "ic/cache_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/image_io.h"
#include "shared/hsh.h"
#include "shared/ic_common.h"
#include "shared/rc_layout.h"
#include "study/reference.h"
#include "util/hash.h"

namespace icvk {
namespace {

uint32_t metric_code(IcMetric m) {
  return m == IcMetric::Ward ? gpu::k_ic_metric_ward
         : m == IcMetric::TabellionLamorlette ? gpu::k_ic_metric_tl
                                              : gpu::k_ic_metric_hessian;
}

constexpr char k_magic[8] = {'I', 'C', 'V', 'K', 'C', 'A', 'C', 'H'};

// Records go to disk word by word: every field is made of 4-byte components and there is no
// padding, so 64 little-endian words are the record whatever the host's byte order.
#define ICVK_CACHE_FIELD_BYTES(type, name) +sizeof(gpu::IcRecord::name)
constexpr size_t k_record_field_bytes = 0 ICVK_FIELDS_IcRecord(ICVK_CACHE_FIELD_BYTES);
#undef ICVK_CACHE_FIELD_BYTES
static_assert(sizeof(gpu::IcRecord) == k_cache_record_bytes, "docs/cache-file.md: a record is 256 bytes");
static_assert(k_record_field_bytes == sizeof(gpu::IcRecord), "IcRecord must have no padding");
constexpr size_t k_record_words = k_cache_record_bytes / 4;

class Writer {
 public:
  void bytes(const void* p, size_t n) {
    const uint8_t* b = static_cast<const uint8_t*>(p);
    out.insert(out.end(), b, b + n);
  }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void u64(uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void f32(float v) { u32(std::bit_cast<uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<uint64_t>(v)); }
  // One settings word (ICVK_CACHE_FILE_SETTINGS_FIELDS), by the field's type.
  void word(float v) { f32(v); }
  void word(uint32_t v) { u32(v); }
  void word(IcMetric m) { u32(metric_code(m)); }
  void vec3(const glm::vec3& v) {
    for (int i = 0; i < 3; ++i) f32(v[i]);
  }
  std::vector<uint8_t> out;
};

// Reads from a buffer whose length was checked before: running past it is a bug, not bad input.
class Reader {
 public:
  Reader(const std::vector<uint8_t>& b, size_t at) : b_(b), at_(at) {}
  uint32_t u32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= uint32_t{b_.at(at_ + size_t(i))} << (8 * i);
    at_ += 4;
    return v;
  }
  uint64_t u64() {
    const uint64_t lo = u32();
    return lo | (uint64_t{u32()} << 32);
  }
  float f32() { return std::bit_cast<float>(u32()); }
  double f64() { return std::bit_cast<double>(u64()); }
  // One settings word (ICVK_CACHE_FILE_SETTINGS_FIELDS), by the field's type.
  void word(float& v, const std::filesystem::path&) { v = f32(); }
  void word(uint32_t& v, const std::filesystem::path&) { v = u32(); }
  void word(IcMetric& m, const std::filesystem::path& path);
  glm::vec3 vec3() {
    glm::vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = f32();
    return v;
  }
  size_t at() const { return at_; }

 private:
  const std::vector<uint8_t>& b_;
  size_t at_;
};

[[noreturn]] void bad(const std::filesystem::path& path, const std::string& what) { throw_io_error(path, what); }

void Reader::word(IcMetric& m, const std::filesystem::path& path) {
  const uint32_t metric = u32();
  if (metric != gpu::k_ic_metric_ward && metric != gpu::k_ic_metric_tl && metric != gpu::k_ic_metric_hessian)
    bad(path, "corrupt header: unknown metric " + std::to_string(metric));
  m = metric == gpu::k_ic_metric_ward ? IcMetric::Ward
      : metric == gpu::k_ic_metric_tl ? IcMetric::TabellionLamorlette
                                      : IcMetric::Hessian;
}

bool finite(float v) { return std::isfinite(v); }
bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(uint32_t) { return true; }
bool finite(IcMetric) { return true; }
// The horizon's eight half floats (shared/ic_horizon.h): reaches, never NaN or negative.
bool finite(const glm::uvec4& h) {
  for (int i = 0; i < 4; ++i) {
    const glm::vec2 v = glm::unpackHalf2x16(h[i]);
    if (!(v.x >= 0.0f && v.y >= 0.0f)) return false;
  }
  return true;
}

// The first field of `r` that is not finite, or null.
const char* non_finite_field(const gpu::IcRecord& r) {
#define ICVK_CACHE_FINITE(type, name) \
  if (!finite(r.name)) return #name;
  ICVK_FIELDS_IcRecord(ICVK_CACHE_FINITE)
#undef ICVK_CACHE_FINITE
  return nullptr;
}

std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

void check_record(const gpu::IcRecord& r, size_t i, const std::filesystem::path& path) {
  const std::string which = "record " + std::to_string(i) + ": ";
  if (const char* field = non_finite_field(r)) bad(path, which + "field " + field + " is not finite");
  // A zero radius makes the weights 0/0; a normal off unit length skews every weight.
  if (!(r.radius > 0.0f)) bad(path, which + "radius " + num(double(r.radius)) + " is not positive");
  const float n = glm::length(r.normal);
  if (std::fabs(n - 1.0f) > 1e-3f) bad(path, which + "normal has length " + num(double(n)) + ", not 1");
  // The footprint: radius_v < radius would bin a record into fewer tiles than its weight reaches,
  // and an axis off the tangent plane skews the ellipse distance.
  if (!(r.radius_v >= r.radius))
    bad(path, which + "radius_v " + num(double(r.radius_v)) + " is below radius " + num(double(r.radius)));
  const float u = glm::length(r.axis_u);
  if (std::fabs(u - 1.0f) > 1e-3f) bad(path, which + "axis_u has length " + num(double(u)) + ", not 1");
  if (std::fabs(glm::dot(r.axis_u, r.normal)) > 1e-3f) bad(path, which + "axis_u is not in the tangent plane");
}

void check_header(const CacheFile& f, const std::filesystem::path& path) {
  const CacheFileSettings& s = f.settings;
  const Camera& c = f.camera;
  if (!(std::isfinite(s.accuracy) && s.accuracy > 0.0f && s.accuracy <= 1.0f))
    bad(path, "corrupt header: accuracy " + num(double(s.accuracy)) + " is not in (0, 1]");
  if (!(std::isfinite(f.origin.x) && std::isfinite(f.origin.y) && std::isfinite(f.origin.z)))
    bad(path, "corrupt header: the scene origin is not finite");
  if (!(finite(c.position) && finite(c.forward) && finite(c.up) && std::isfinite(c.vertical_fov_deg)))
    bad(path, "corrupt header: the camera is not finite");
#define ICVK_CACHE_FINITE_SETTING(type, member) \
  if (!finite(s.member)) bad(path, "corrupt header: a setting is not finite");
  ICVK_CACHE_FILE_SETTINGS_FIELDS(ICVK_CACHE_FINITE_SETTING)
#undef ICVK_CACHE_FINITE_SETTING
}

}  // namespace

size_t cache_coefficient_floats(uint32_t rc_order) {
  return size_t{rc_order} * rc_order * gpu::k_rc_coefficient_floats;
}

CacheFileSettings cache_file_settings(const IcSettings& s, uint32_t max_depth, uint32_t rr_start_depth) {
  const gpu::IcPush p = ic_push(s, 1.0f, max_depth);
  CacheFileSettings c;
  c.accuracy = s.accuracy;
  c.metric = s.metric;
  c.rays = s.rays;
  c.strata_m = p.strata_m;
  c.strata_n = p.strata_n;
  c.bounces = p.bounces;
  c.max_depth = max_depth;
  c.rr_start_depth = rr_start_depth;
  c.flags = p.flags;
  c.min_px = s.min_px;
  c.max_px = s.max_px;
  c.coverage_threshold = coverage_threshold(s);
  c.world_min_fraction = s.world_min_fraction;
  c.world_max_fraction = s.world_max_fraction;
  c.hessian = ic_hessian_mode(s);
  c.error = s.error;
  c.max_aspect = s.max_aspect;
  return c;
}

std::vector<uint8_t> encode_cache_file(const CacheFile& f) {
  Writer w;
  const size_t floats = cache_coefficient_floats(f.rc_order);
  if (f.coefficients.size() != f.records.size() * floats) throw std::logic_error("cache file: coefficients per record");
  w.out.reserve(k_cache_header_bytes + f.records.size() * (k_cache_record_bytes + 4 * floats) + k_cache_checksum_bytes);
  w.bytes(k_magic, sizeof k_magic);
  w.u32(k_cache_file_version);
  w.u32(k_cache_header_bytes);
  w.u32(k_cache_record_bytes);
  w.u32(f.rc_order);
  w.u64(f.records.size());
  w.u64(f.scene_hash);
  for (int i = 0; i < 3; ++i) w.f64(f.origin[i]);
  w.vec3(f.camera.position);
  w.vec3(f.camera.forward);
  w.vec3(f.camera.up);
  w.f32(f.camera.vertical_fov_deg);
  w.u32(f.camera.width);
  w.u32(f.camera.height);
  const CacheFileSettings& s = f.settings;
#define ICVK_CACHE_WRITE(type, member) w.word(s.member);
  ICVK_CACHE_FILE_SETTINGS_FIELDS(ICVK_CACHE_WRITE)
#undef ICVK_CACHE_WRITE
  w.u32(0);  // reserved
  char version[k_cache_version_string_bytes] = {};
  std::memcpy(version, f.icvk_version.data(), std::min(f.icvk_version.size(), sizeof version - 1));
  w.bytes(version, sizeof version);
  if (w.out.size() != k_cache_header_bytes) throw std::logic_error("cache file header size");
  for (const gpu::IcRecord& r : f.records) {
    uint32_t words[k_record_words];
    std::memcpy(words, &r, sizeof words);
    for (uint32_t v : words) w.u32(v);
  }
  for (float v : f.coefficients) w.f32(v);
  w.u64(fnv1a(w.out.data(), w.out.size()));
  return std::move(w.out);
}

CacheFile decode_cache_file(const std::vector<uint8_t>& b, const std::filesystem::path& path) {
  const size_t size = b.size();
  if (size == 0) bad(path, "empty file, not an icvk cache file");
  const size_t magic_seen = std::min(size, sizeof k_magic);
  if (std::memcmp(b.data(), k_magic, magic_seen) != 0)
    bad(path, "not an icvk cache file (it does not start with \"ICVKCACH\")");
  if (size < 12) bad(path, "truncated: " + std::to_string(size) + " bytes, too short for the format version");
  CacheFile f;
  Reader r(b, sizeof k_magic);
  f.version = r.u32();
  if (f.version != k_cache_file_version)
    bad(path, "cache file format version " + std::to_string(f.version) + ", but this icvk reads only version " +
                  std::to_string(k_cache_file_version) + " (write the cache again with this icvk)");
  const size_t minimum = k_cache_header_bytes + k_cache_checksum_bytes;
  if (size < minimum)
    bad(path, "truncated: " + std::to_string(size) + " bytes, less than the " + std::to_string(minimum) +
                  " of a header and checksum");
  const uint32_t header_bytes = r.u32(), record_bytes = r.u32();
  f.rc_order = r.u32();
  const uint64_t count = r.u64();
  if (header_bytes != k_cache_header_bytes)
    bad(path, "corrupt header: header size " + std::to_string(header_bytes) + ", expected " +
                  std::to_string(k_cache_header_bytes));
  if (record_bytes != k_cache_record_bytes)
    bad(path, "records of " + std::to_string(record_bytes) + " bytes, but this icvk's records have " +
                  std::to_string(k_cache_record_bytes));
  if (f.rc_order > gpu::k_hsh_max_order)
    bad(path, "corrupt header: radiance records of order " + std::to_string(f.rc_order) + ", above the highest, " +
                  std::to_string(gpu::k_hsh_max_order));
  // A record and its coefficients (none for irradiance records).
  const uint64_t per_record = k_cache_record_bytes + 4 * cache_coefficient_floats(f.rc_order);
  const uint64_t room = (size - minimum) / per_record;
  const std::string counted = "the header announces " + std::to_string(count) + " records";
  if (count > room)
    bad(path, "truncated: " + std::to_string(size) + " bytes, but " + counted + " (" +
                  (count <= (UINT64_MAX - minimum) / per_record ? std::to_string(minimum + count * per_record) + " bytes"
                                                                : std::string("more than can exist")) +
                  ")");
  const uint64_t expected = minimum + count * per_record;
  if (size != expected)
    bad(path, std::to_string(size - expected) + " bytes after the end: " + counted + " (" + std::to_string(expected) +
                  " bytes)");
  Reader tail(b, size - k_cache_checksum_bytes);
  const uint64_t stored = tail.u64(), computed = fnv1a(b.data(), size - k_cache_checksum_bytes);
  if (stored != computed)
    bad(path, "checksum mismatch (stored " + hex_key(stored) + ", computed " + hex_key(computed) +
                  "): the file is corrupt");

  f.scene_hash = r.u64();
  for (int i = 0; i < 3; ++i) f.origin[i] = r.f64();
  f.camera.position = r.vec3();
  f.camera.forward = r.vec3();
  f.camera.up = r.vec3();
  f.camera.vertical_fov_deg = r.f32();
  f.camera.width = r.u32();
  f.camera.height = r.u32();
  CacheFileSettings& s = f.settings;
#define ICVK_CACHE_READ(type, member) r.word(s.member, path);
  ICVK_CACHE_FILE_SETTINGS_FIELDS(ICVK_CACHE_READ)
#undef ICVK_CACHE_READ
  if (s.hessian > gpu::k_ic_hessian_geometric) bad(path, "corrupt header: unknown Hessian variant " + std::to_string(s.hessian));
  r.u32();  // reserved
  const char* version = reinterpret_cast<const char*>(b.data() + r.at());
  const size_t length = strnlen(version, k_cache_version_string_bytes);
  if (length == k_cache_version_string_bytes) bad(path, "corrupt header: the icvk version is not terminated");
  f.icvk_version.assign(version, length);
  check_header(f, path);

  f.records.resize(count);
  Reader rec(b, k_cache_header_bytes);
  for (size_t i = 0; i < count; ++i) {
    uint32_t words[k_record_words];
    for (uint32_t& v : words) v = rec.u32();
    std::memcpy(&f.records[i], words, sizeof words);
    check_record(f.records[i], i, path);
  }
  const size_t floats = cache_coefficient_floats(f.rc_order);
  f.coefficients.resize(count * floats);
  for (size_t i = 0; i < f.coefficients.size(); ++i) {
    f.coefficients[i] = rec.f32();
    if (!std::isfinite(f.coefficients[i]))
      bad(path, "record " + std::to_string(i / floats) + ": radiance coefficient " +
                    std::to_string(i % floats / gpu::k_rc_coefficient_floats) + " is not finite");
  }
  return f;
}

void write_cache_file(const std::filesystem::path& path, const CacheFile& file) {
  const std::vector<uint8_t> bytes = encode_cache_file(file);
  AtomicFile out(path);
  out.write(bytes.data(), bytes.size());
  out.commit();
}

CacheFile read_cache_file(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw_io_error(path, "cannot read", errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const int err = S_ISDIR(st.st_mode) ? EISDIR : errno;
    ::close(fd);
    throw_io_error(path, "cannot read: not a regular file", err);
  }
  std::vector<uint8_t> bytes(static_cast<size_t>(st.st_size));
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : 0;
      ::close(fd);
      throw_io_error(path, n < 0 ? "cannot read" : "cannot read: the file shrank while being read", err);
    }
    done += static_cast<size_t>(n);
  }
  ::close(fd);
  return decode_cache_file(bytes, path);
}

}  // namespace icvk
