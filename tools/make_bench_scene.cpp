// make_bench_scene: writes the large scene used for traversal benchmarks, bench-large.{obj,mtl,json},
// into the directory given as its argument. Deterministic: hashed random numbers, shortest
// round-trip float formatting.
//
// Contents (about 354k triangles, with varied sizes and real occlusion, like a real scene): a
// closed room (20 x 8 x 20) with an emissive panel under the ceiling, a displaced heightfield floor
// (180k small triangles), two displaced icospheres with smooth vertex normals (82k and 20k), and
// 6000 boxes of log-uniform sizes, turned about y, standing on the floor (72k triangles).
#include <charconv>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace {

constexpr float k_half_room = 10.0f;
constexpr float k_room_height = 8.0f;
constexpr int k_terrain_cells = 300;  // per side, 2 triangles each
constexpr int k_box_count = 6000;

// A 32-bit integer hash (lowbias32): random numbers that do not depend on a library's engine.
uint32_t hash(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}
float uniform(uint32_t i, uint32_t stream) {
  return float(hash(i * 0x9e3779b9U + hash(stream)) >> 8) * (1.0f / 16777216.0f);
}

float terrain_height(float x, float z) {
  return 0.45f + 0.35f * std::sin(0.45f * x) * std::cos(0.37f * z) + 0.12f * std::sin(1.7f * x + 0.6f * z) +
         0.05f * std::cos(4.1f * z - 2.3f * x);
}

// An OBJ under construction: vertex and face text, and the running vertex count.
class ObjWriter {
 public:
  uint32_t vertex(const glm::vec3& p) {
    text_ += "v";
    for (int i = 0; i < 3; ++i) number(p[i]);
    text_ += '\n';
    return ++vertices_;  // OBJ indices start at 1
  }
  uint32_t normal(const glm::vec3& n) {
    text_ += "vn";
    for (int i = 0; i < 3; ++i) number(n[i]);
    text_ += '\n';
    return ++normals_;
  }
  void usemtl(const char* name) { text_ += std::string("usemtl ") + name + "\n"; }
  void group(const char* name) { text_ += std::string("g ") + name + "\n"; }
  void face(std::initializer_list<uint32_t> v) {
    text_ += "f";
    for (uint32_t i : v) index(i);
    text_ += '\n';
    triangles_ += v.size() - 2;
  }
  // "f v//n v//n v//n": a triangle with shading normals.
  void face_with_normals(const uint32_t v[3], const uint32_t n[3]) {
    text_ += "f";
    for (int i = 0; i < 3; ++i) {
      index(v[i]);
      text_ += "//";
      append_uint(n[i]);
    }
    text_ += '\n';
    ++triangles_;
  }
  void line(const std::string& l) { text_ += l + "\n"; }
  const std::string& text() const { return text_; }
  size_t triangles() const { return triangles_; }

 private:
  void number(float v) {
    char buffer[32];
    buffer[0] = ' ';
    const auto r = std::to_chars(buffer + 1, buffer + sizeof buffer, v);
    text_.append(buffer, r.ptr);
  }
  void index(uint32_t i) {
    text_ += ' ';
    append_uint(i);
  }
  void append_uint(uint32_t i) {
    char buffer[16];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, i);
    text_.append(buffer, r.ptr);
  }

  std::string text_;
  uint32_t vertices_ = 0, normals_ = 0;
  size_t triangles_ = 0;
};

// An axis-aligned-in-its-frame box as 6 quads facing out: the corner order of each face is
// checked against the direction from the box's centre, so no table of windings can be wrong.
void write_box(ObjWriter& obj, const glm::vec3& centre, const glm::vec3& half, float angle) {
  const float c = std::cos(angle), s = std::sin(angle);
  uint32_t v[8];
  glm::vec3 p[8];
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 l((i & 1 ? 1.0f : -1.0f) * half.x, (i & 2 ? 1.0f : -1.0f) * half.y, (i & 4 ? 1.0f : -1.0f) * half.z);
    p[i] = centre + glm::vec3(c * l.x + s * l.z, l.y, -s * l.x + c * l.z);
    v[i] = obj.vertex(p[i]);
  }
  const int faces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  for (const auto& f : faces) {
    const glm::vec3 n = glm::cross(p[f[1]] - p[f[0]], p[f[2]] - p[f[0]]);
    const glm::vec3 out = 0.25f * (p[f[0]] + p[f[1]] + p[f[2]] + p[f[3]]) - centre;
    if (glm::dot(n, out) > 0.0f) {
      obj.face({v[f[0]], v[f[1]], v[f[2]], v[f[3]]});
    } else {
      obj.face({v[f[3]], v[f[2]], v[f[1]], v[f[0]]});
    }
  }
}

// An icosphere subdivided `levels` times, displaced radially, with area-weighted vertex normals.
void write_sphere(ObjWriter& obj, const glm::vec3& centre, float radius, int levels, uint32_t seed) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  std::vector<glm::vec3> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<uint32_t> tri = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2,
                               10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5,
                               2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  for (glm::vec3& q : p) q = glm::normalize(q);
  for (int level = 0; level < levels; ++level) {
    std::unordered_map<uint64_t, uint32_t> midpoints;
    const auto midpoint = [&](uint32_t a, uint32_t b) {
      const uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      const auto [it, inserted] = midpoints.try_emplace(key, uint32_t(p.size()));
      if (inserted) p.push_back(glm::normalize(p[a] + p[b]));
      return it->second;
    };
    std::vector<uint32_t> next;
    next.reserve(tri.size() * 4);
    for (size_t i = 0; i < tri.size(); i += 3) {
      const uint32_t a = tri[i], b = tri[i + 1], c = tri[i + 2];
      const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    tri.swap(next);
  }
  // Counter-clockwise seen from outside; subdivision keeps each parent's winding.
  for (size_t i = 0; i < tri.size(); i += 3) {
    const glm::vec3 a = p[tri[i]], b = p[tri[i + 1]], c = p[tri[i + 2]];
    if (glm::dot(glm::cross(b - a, c - a), a + b + c) < 0.0f) std::swap(tri[i + 1], tri[i + 2]);
  }
  for (size_t i = 0; i < p.size(); ++i) {
    const glm::vec3 d = p[i];
    const float bump = 0.06f * std::sin(7.0f * d.x + 3.0f * d.y) * std::cos(5.0f * d.z) +
                       0.003f * (uniform(uint32_t(i), seed) - 0.5f);
    p[i] = centre + radius * (1.0f + bump) * d;
  }
  std::vector<glm::vec3> n(p.size(), glm::vec3(0.0f));
  for (size_t i = 0; i < tri.size(); i += 3) {
    const glm::vec3 fn = glm::cross(p[tri[i + 1]] - p[tri[i]], p[tri[i + 2]] - p[tri[i]]);
    for (int k = 0; k < 3; ++k) n[tri[i + size_t(k)]] += fn;
  }
  std::vector<uint32_t> vid(p.size()), nid(p.size());
  for (size_t i = 0; i < p.size(); ++i) vid[i] = obj.vertex(p[i]);
  for (size_t i = 0; i < p.size(); ++i) nid[i] = obj.normal(glm::normalize(n[i]));
  for (size_t i = 0; i < tri.size(); i += 3) {
    const uint32_t v[3] = {vid[tri[i]], vid[tri[i + 1]], vid[tri[i + 2]]};
    const uint32_t vn[3] = {nid[tri[i]], nid[tri[i + 1]], nid[tri[i + 2]]};
    obj.face_with_normals(v, vn);
  }
}

void write_terrain(ObjWriter& obj) {
  const int n = k_terrain_cells;
  std::vector<uint32_t> id(size_t(n + 1) * size_t(n + 1));
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const float x = -k_half_room + 2.0f * k_half_room * float(i) / float(n);
      const float z = -k_half_room + 2.0f * k_half_room * float(j) / float(n);
      id[size_t(j) * size_t(n + 1) + size_t(i)] = obj.vertex({x, terrain_height(x, z), z});
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const uint32_t a = id[size_t(j) * size_t(n + 1) + size_t(i)], b = a + 1;
      const uint32_t c = a + uint32_t(n + 1), d = c + 1;
      // +x is i, +z is j: (a, c, d) is counter-clockwise seen from +y.
      obj.face({a, c, d});
      obj.face({a, d, b});
    }
  }
}

bool write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  return bool(out.flush());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT_DIR\n", argv[0]);
    return 2;
  }
  const auto start = std::chrono::steady_clock::now();
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);

  ObjWriter obj;
  obj.line("# bench-large.obj: generated by tools/make_bench_scene.cpp, do not edit");
  obj.line("mtllib bench-large.mtl");

  obj.group("room");
  obj.usemtl("wall");
  // The room, facing in; its floor lies under the terrain.
  const glm::vec3 lo(-k_half_room, -0.1f, -k_half_room), hi(k_half_room, k_room_height, k_half_room);
  uint32_t r[8];
  glm::vec3 rp[8];
  for (int i = 0; i < 8; ++i) {
    rp[i] = glm::vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
    r[i] = obj.vertex(rp[i]);
  }
  const glm::vec3 room_centre = 0.5f * (lo + hi);
  const int faces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  for (const auto& f : faces) {
    const glm::vec3 n = glm::cross(rp[f[1]] - rp[f[0]], rp[f[2]] - rp[f[0]]);
    const glm::vec3 out = 0.25f * (rp[f[0]] + rp[f[1]] + rp[f[2]] + rp[f[3]]) - room_centre;
    if (glm::dot(n, out) < 0.0f) {
      obj.face({r[f[0]], r[f[1]], r[f[2]], r[f[3]]});
    } else {
      obj.face({r[f[3]], r[f[2]], r[f[1]], r[f[0]]});
    }
  }

  obj.group("light");
  obj.usemtl("light");
  // 4 x 4 under the ceiling; counter-clockwise seen from below, so it shines down.
  const float ly = k_room_height - 0.05f;
  const uint32_t l0 = obj.vertex({-2.0f, ly, -2.0f}), l1 = obj.vertex({2.0f, ly, -2.0f});
  const uint32_t l2 = obj.vertex({2.0f, ly, 2.0f}), l3 = obj.vertex({-2.0f, ly, 2.0f});
  obj.face({l0, l1, l2, l3});

  obj.group("terrain");
  obj.usemtl("ground");
  write_terrain(obj);

  obj.group("spheres");
  obj.usemtl("stone");
  write_sphere(obj, {-3.5f, 3.6f, -2.5f}, 2.4f, 6, 1);
  write_sphere(obj, {4.0f, 2.6f, 3.0f}, 1.2f, 5, 2);

  obj.group("boxes");
  obj.usemtl("box");
  for (uint32_t i = 0; i < uint32_t(k_box_count); ++i) {
    const float x = -9.5f + 19.0f * uniform(i, 10), z = -9.5f + 19.0f * uniform(i, 11);
    // Log-uniform sizes from 5 cm to 80 cm, a few tall columns among them.
    const float size = 0.05f * std::pow(16.0f, uniform(i, 12));
    const float height = i % 97 == 0 ? 3.0f + 3.0f * uniform(i, 13) : size * (0.5f + uniform(i, 14));
    const glm::vec3 half(0.5f * size, 0.5f * height, 0.5f * size * (0.5f + uniform(i, 15)));
    const float base = terrain_height(x, z) - 0.05f;
    write_box(obj, {x, base + half.y, z}, half, 6.2831853f * uniform(i, 16));
  }

  const std::string mtl =
      "# bench-large.mtl: generated by tools/make_bench_scene.cpp, do not edit\n"
      "newmtl wall\nKd 0.7 0.7 0.7\n"
      "newmtl light\nKd 0.8 0.8 0.8\nKe 20 19 17\n"
      "newmtl ground\nKd 0.45 0.4 0.35\n"
      "newmtl stone\nKd 0.6 0.6 0.65\n"
      "newmtl box\nKd 0.5 0.3 0.2\n";
  const std::string json =
      "{\n"
      "  \"description\": \"Traversal benchmark scene generated by tools/make_bench_scene.cpp: a closed room with "
      "a heightfield floor, two displaced spheres and 6000 boxes, " + std::to_string(obj.triangles()) +
      " triangles, lit by a panel under the ceiling.\",\n"
      "  \"camera\": {\"position\": [0, 4.5, 9.5], \"target\": [0, 1.5, 0], \"up\": [0, 1, 0], \"fov\": 60, "
      "\"resolution\": [512, 512]},\n"
      "  \"meshes\": [{\"file\": \"bench-large.obj\"}],\n"
      "  \"render\": {\"spp\": 16, \"max_depth\": 8, \"rr_start_depth\": 3, \"seed\": 0}\n"
      "}\n";
  if (!write_file(dir / "bench-large.obj", obj.text()) || !write_file(dir / "bench-large.mtl", mtl) ||
      !write_file(dir / "bench-large.json", json)) {
    std::fprintf(stderr, "make_bench_scene: cannot write into %s\n", dir.string().c_str());
    return 1;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("make_bench_scene: %zu triangles in %s/bench-large.obj (%.2f s)\n", obj.triangles(),
              dir.string().c_str(), seconds);
  return 0;
}
