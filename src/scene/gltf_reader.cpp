#include "scene/gltf_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "scene/gltf_accessors.h"
#include "scene/gltf_images.h"
#include "scene/gltf_materials.h"
#include "scene/gltf_model.h"
#include "scene/scene_loader.h"
#include "scene/tangent_frames.h"
#include "util/paths.h"

namespace icvk {
namespace {

namespace fs = std::filesystem;

// tinygltf takes sizes as unsigned int; a .gltf's JSON or a .glb beyond this is refused.
constexpr uint64_t k_max_file_bytes = (uint64_t{1} << 32) - 1;

const std::set<std::string> k_supported_extensions = {"KHR_texture_transform", "KHR_materials_emissive_strength",
                                                      "KHR_materials_specular"};

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

// ---- File access for tinygltf: only files beside the glTF (no search of the working directory,
// no shell-style expansion), and never a directory or a device.

struct FsContext {
  std::string prefix;  // "dir/": every path tinygltf asks for must start with it
};

bool file_exists(const std::string& path, void* user) {
  const auto* c = static_cast<const FsContext*>(user);
  return path.rfind(c->prefix, 0) == 0 && is_file(path);
}

std::string expand_path(const std::string& path, void*) { return path; }

bool read_bytes(const fs::path& path, std::vector<unsigned char>& out, std::string& err) {
  std::error_code ec;
  if (!is_file(path)) {
    err = "not a file";
    return false;
  }
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) {
    err = ec.message();
    return false;
  }
  if (size > k_max_file_bytes) {
    err = std::to_string(size) + " bytes is too large (at most " + std::to_string(k_max_file_bytes) + ")";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out.resize(size_t(size));
  if (!in || !in.read(reinterpret_cast<char*>(out.data()), std::streamsize(size))) {
    err = "read error";
    return false;
  }
  return true;
}

bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  return read_bytes(path, *out, *err);
}

bool write_whole_file(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  *err = "icvk writes no glTF files";
  return false;
}

uint32_t le32(const unsigned char* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24; }

// The GLB container (glTF 2.0 §4.4), checked before tinygltf reads it: tinygltf 2.7.0 lets a BIN
// chunk run 8 bytes past the end of the file.
void check_glb(const std::vector<unsigned char>& bytes, const std::string& display) {
  const auto fail = [&](const std::string& problem) { throw InputError(display + ": " + problem); };
  if (bytes.size() < 20) fail("truncated binary glTF: " + std::to_string(bytes.size()) + " bytes, the header needs 20");
  const uint32_t version = le32(&bytes[4]), length = le32(&bytes[8]);
  if (version != 2) fail("binary glTF version " + std::to_string(version) + " (only 2 is supported)");
  if (length > bytes.size()) {
    fail("truncated binary glTF: the header says " + std::to_string(length) + " bytes, the file has " +
         std::to_string(bytes.size()));
  }
  const uint64_t json_length = le32(&bytes[12]);
  if (le32(&bytes[16]) != 0x4E4F534Au) fail("binary glTF: the first chunk is not JSON");
  if (20 + json_length > length) fail("truncated binary glTF: the JSON chunk runs past the end of the file");
  const uint64_t bin_start = 20 + json_length;
  if (bin_start == length) return;
  if (bin_start + 8 > length) fail("truncated binary glTF: an incomplete chunk header after the JSON chunk");
  const uint64_t bin_length = le32(&bytes[size_t(bin_start)]);
  if (bin_start + 8 + bin_length > length) fail("truncated binary glTF: the BIN chunk runs past the end of the file");
}

tinygltf::Model parse(const fs::path& file, const std::string& display) {
  std::vector<unsigned char> bytes;
  std::string err, warn;
  if (!read_bytes(file, bytes, err)) throw InputError(display + ": cannot read: " + err);
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".glb" && !binary) throw InputError(display + ": not a binary glTF (no 'glTF' magic at its start)");
  if (binary) check_glb(bytes, display);

  std::string base = file.parent_path().string();
  if (base.empty()) base = ".";
  FsContext context{base.back() == '/' ? base : base + "/"};
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_encoded_image, nullptr);
  loader.SetFsCallbacks(tinygltf::FsCallbacks{file_exists, expand_path, read_whole_file, write_whole_file, &context});
  tinygltf::Model model;
  bool ok = false;
  try {
    ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base)
                : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                             unsigned(bytes.size()), base);
  } catch (const nlohmann::json::exception& e) {
    // tinygltf reads some values without checking their JSON type first.
    throw InputError(display + ": " + e.what());
  }
  if (!ok) throw InputError(display + ": " + (err.empty() ? std::string("cannot parse") : trim(err)));
  return model;
}

// ---- Placing the node hierarchy.

class Reader {
 public:
  Reader(const tinygltf::Model& model, Scene& scene, GeometryBuilder& builder, const std::string& display)
      : src_{model, display}, scene_(scene), builder_(builder), materials_(src_, scene, scene.warnings) {}

  void run(const glm::mat4& transform) {
    check_extensions();
    std::vector<int> roots = root_nodes();
    count_triangles(roots);
    // Depth first in document order, each node with its parent's transform.
    std::vector<std::pair<int, glm::mat4>> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, transform);
    while (!stack.empty()) {
      const auto [index, parent] = stack.back();
      stack.pop_back();
      const tinygltf::Node& node = model().nodes[size_t(index)];
      const glm::mat4 world = parent * local_transform(node, index);
      if (node.camera >= 0) add_camera(node.camera, world, index);
      if (node.mesh >= 0) add_mesh(node.mesh, world);
      for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.emplace_back(*it, world);
    }
    report_ignored();
  }

 private:
  const tinygltf::Model& model() const { return src_.model; }
  void warn(const std::string& text) { scene_.warnings.push_back(src_.display + ": " + text); }

  void check_extensions() {
    for (const std::string& e : model().extensionsRequired) {
      if (!k_supported_extensions.count(e)) {
        throw InputError(src_.display + ": requires extension " + e + ", which icvk does not support (it reads " +
                         "KHR_texture_transform, KHR_materials_emissive_strength and KHR_materials_specular)");
      }
    }
  }

  // The default scene's nodes, else scene 0's, else every node no other node lists as a child.
  // Each node is checked to exist and to be reached once: a cycle or a node with two parents is
  // an error (glTF 2.0 §3.5.3: the hierarchy is a set of disjoint trees).
  std::vector<int> root_nodes() {
    const tinygltf::Model& m = model();
    std::vector<int> roots;
    if (!m.scenes.empty()) {
      int s = m.defaultScene;
      if (s < -1 || s >= int(m.scenes.size())) {
        src_.fail("scene", std::to_string(s) + " is out of range (the file has " + std::to_string(m.scenes.size()) + " scenes)");
      }
      roots = m.scenes[size_t(std::max(s, 0))].nodes;
    } else {
      std::vector<bool> child(m.nodes.size(), false);
      for (const tinygltf::Node& n : m.nodes) {
        for (int c : n.children) {
          if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = true;
        }
      }
      for (size_t i = 0; i < m.nodes.size(); ++i) {
        if (!child[i]) roots.push_back(int(i));
      }
    }
    std::vector<bool> seen(m.nodes.size(), false);
    std::vector<int> stack(roots.rbegin(), roots.rend());
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      if (n < 0 || size_t(n) >= m.nodes.size()) {
        src_.fail("nodes", "node " + std::to_string(n) + " is out of range (the file has " + std::to_string(m.nodes.size()) + ")");
      }
      if (seen[size_t(n)]) {
        src_.fail("nodes[" + std::to_string(n) + "]", "is reached twice (a cycle, or a node with two parents)");
      }
      seen[size_t(n)] = true;
      const std::vector<int>& children = m.nodes[size_t(n)].children;
      stack.insert(stack.end(), children.rbegin(), children.rend());
    }
    return roots;
  }

  // The triangles every mesh instance will make, before any is built.
  void count_triangles(const std::vector<int>& roots) {
    const tinygltf::Model& m = model();
    std::vector<int> stack(roots.begin(), roots.end());
    size_t total = 0;
    while (!stack.empty()) {
      const tinygltf::Node& node = m.nodes[size_t(stack.back())];
      stack.pop_back();
      stack.insert(stack.end(), node.children.begin(), node.children.end());
      if (node.mesh < 0) continue;
      if (size_t(node.mesh) >= m.meshes.size()) {
        src_.fail("nodes", "mesh " + std::to_string(node.mesh) + " is out of range (the file has " +
                               std::to_string(m.meshes.size()) + ")");
      }
      for (const tinygltf::Primitive& p : m.meshes[size_t(node.mesh)].primitives) {
        const auto pos = p.attributes.find("POSITION");
        const int corners_from = p.indices >= 0 ? p.indices : pos != p.attributes.end() ? pos->second : -1;
        if (corners_from < 0 || size_t(corners_from) >= m.accessors.size()) continue;  // reported when read
        const size_t corners = m.accessors[size_t(corners_from)].count;
        const size_t triangles = p.mode == TINYGLTF_MODE_TRIANGLES ? corners / 3 : corners >= 3 ? corners - 2 : 0;
        total += triangles;
        if (total > k_max_gltf_triangles) {
          throw InputError(src_.display + ": more than " + std::to_string(k_max_gltf_triangles) +
                           " triangles (node instances included)");
        }
      }
    }
  }

  glm::mat4 local_transform(const tinygltf::Node& node, int index) {
    const std::string where = "nodes[" + std::to_string(index) + "]";
    const auto finite_all = [&](const std::vector<double>& v, const char* key, size_t n) {
      if (!v.empty() && v.size() != n) src_.fail(where + "." + key, "must have " + std::to_string(n) + " numbers");
      for (double d : v) {
        if (!std::isfinite(float(d))) src_.fail(where + "." + key, "must be finite");
      }
    };
    finite_all(node.matrix, "matrix", 16);
    finite_all(node.translation, "translation", 3);
    finite_all(node.rotation, "rotation", 4);
    finite_all(node.scale, "scale", 3);
    glm::mat4 m(1.0f);
    if (!node.matrix.empty()) {
      for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) m[c][r] = float(node.matrix[size_t(4 * c + r)]);  // column-major
      }
      return m;
    }
    // T * R * S (glTF 2.0 §3.5.2).
    if (!node.translation.empty()) {
      m = glm::translate(m, glm::vec3(float(node.translation[0]), float(node.translation[1]), float(node.translation[2])));
    }
    if (!node.rotation.empty()) {
      glm::quat q(float(node.rotation[3]), float(node.rotation[0]), float(node.rotation[1]), float(node.rotation[2]));
      const float len = glm::length(q);
      if (!(len > 0.0f)) src_.fail(where + ".rotation", "is not a rotation (zero quaternion)");
      m = m * glm::mat4_cast(q / len);
    }
    if (!node.scale.empty()) m = glm::scale(m, glm::vec3(float(node.scale[0]), float(node.scale[1]), float(node.scale[2])));
    return m;
  }

  void add_camera(int index, const glm::mat4& world, int node) {
    const std::string where = "nodes[" + std::to_string(node) + "].camera";
    if (size_t(index) >= model().cameras.size()) {
      src_.fail(where, std::to_string(index) + " is out of range (the file has " + std::to_string(model().cameras.size()) + ")");
    }
    const tinygltf::Camera& c = model().cameras[size_t(index)];
    const std::string cw = "cameras[" + std::to_string(index) + "]";
    if (c.type == "orthographic") {
      warn(cw + ": orthographic cameras are not supported, ignored");
      return;
    }
    if (c.type != "perspective") src_.fail(cw + ".type", "'" + c.type + "' is not perspective or orthographic");
    const double yfov = c.perspective.yfov, aspect = c.perspective.aspectRatio;
    if (!(yfov > 0.0 && yfov < std::numbers::pi)) src_.fail(cw + ".perspective.yfov", "must be in (0, pi) radians, got " + std::to_string(yfov));
    if (!(aspect >= 0.0 && aspect < 1e30)) src_.fail(cw + ".perspective.aspectRatio", "must be > 0");
    Camera cam;
    cam.vertical_fov_deg = float(yfov * 180.0 / std::numbers::pi);
    cam.width = 512;
    if (aspect > 0.0) cam.height = uint32_t(std::clamp(std::round(512.0 / aspect), 1.0, double(k_max_image_side)));
    const glm::mat3 linear(world);
    cam.position = glm::vec3(world[3]);
    const glm::vec3 forward = linear * glm::vec3(0, 0, -1), up = linear * glm::vec3(0, 1, 0);
    const glm::vec3 side = glm::cross(forward, up);
    if (!(glm::length(forward) > 0.0f) || !(glm::length(side) > 1e-6f * glm::length(forward) * glm::length(up)) ||
        !std::isfinite(glm::length(side)) || !std::isfinite(cam.position.x + cam.position.y + cam.position.z)) {
      src_.fail("nodes[" + std::to_string(node) + "]", "the camera's transform is singular or not finite");
    }
    cam.forward = glm::normalize(forward);
    cam.up = glm::normalize(glm::cross(glm::normalize(side), cam.forward));
    scene_.cameras.push_back(cam);
  }

  void add_mesh(int index, const glm::mat4& world) {
    const tinygltf::Mesh& mesh = model().meshes[size_t(index)];
    if (!mesh.weights.empty()) morph_targets_ = true;
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      add_primitive(mesh.primitives[p], "meshes[" + std::to_string(index) + "].primitives[" + std::to_string(p) + "]", world);
    }
  }

  void add_primitive(const tinygltf::Primitive& p, const std::string& where, const glm::mat4& world) {
    if (p.mode >= TINYGLTF_MODE_POINTS && p.mode <= TINYGLTF_MODE_LINE_STRIP) {
      ++skipped_lines_;
      return;
    }
    if (p.mode < TINYGLTF_MODE_TRIANGLES || p.mode > TINYGLTF_MODE_TRIANGLE_FAN) {
      src_.fail(where + ".mode", std::to_string(p.mode) + " is not a glTF primitive mode (0 to 6)");
    }
    if (!p.targets.empty()) morph_targets_ = true;
    const auto attribute = [&](const char* name) {
      const auto it = p.attributes.find(name);
      return it == p.attributes.end() ? -1 : it->second;
    };
    const int pos = attribute("POSITION");
    if (pos < 0) {
      ++skipped_no_position_;
      return;
    }
    const std::string aw = where + ".attributes.";
    const std::vector<float> positions = read_float_accessor(src_, pos, 3, k_float, aw + "POSITION");
    const size_t vertices = positions.size() / 3;
    const auto same_count = [&](int accessor, const char* name) {
      if (accessor < 0) return false;
      const size_t n = accessor_count(src_, accessor, aw + name);
      if (n != vertices) {
        src_.fail(aw + name, std::to_string(n) + " elements, but POSITION has " + std::to_string(vertices));
      }
      return true;
    };
    const int nor = attribute("NORMAL"), tex = attribute("TEXCOORD_0"), tan = attribute("TANGENT");
    std::vector<float> normals, uvs, tangents;
    if (same_count(nor, "NORMAL")) normals = read_float_accessor(src_, nor, 3, k_float, aw + "NORMAL");
    if (same_count(tex, "TEXCOORD_0")) uvs = read_float_accessor(src_, tex, 2, k_float | k_unorm8 | k_unorm16, aw + "TEXCOORD_0");
    if (same_count(tan, "TANGENT")) tangents = read_float_accessor(src_, tan, 4, k_float, aw + "TANGENT");

    std::vector<uint32_t> corners;
    if (p.indices >= 0) {
      corners = read_index_accessor(src_, p.indices, where + ".indices");
      for (size_t i = 0; i < corners.size(); ++i) {
        if (corners[i] >= vertices) {
          src_.fail(where + ".indices", "index " + std::to_string(i) + " refers to vertex " + std::to_string(corners[i]) +
                                            " of " + std::to_string(vertices));
        }
      }
    } else {
      corners.resize(vertices);
      for (size_t i = 0; i < vertices; ++i) corners[i] = uint32_t(i);
    }
    const std::vector<uint32_t> tri = triangles(p.mode, corners, where);

    const uint32_t material = materials_.id(p.material, where + ".material");
    const bool normal_mapped = scene_.materials[material].normal_texture.used();
    const size_t n = tri.size();
    std::vector<glm::vec3> P(n), N(normals.empty() ? 0 : n);
    std::vector<glm::vec2> UV(uvs.empty() ? 0 : n);
    std::vector<glm::vec4> T(tangents.empty() && !normal_mapped ? 0 : n);
    for (size_t i = 0; i < n; ++i) {
      const size_t v = tri[i];
      P[i] = glm::vec3(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
      if (!N.empty()) N[i] = glm::vec3(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]);
      if (!UV.empty()) UV[i] = glm::vec2(uvs[2 * v], uvs[2 * v + 1]);
      if (!tangents.empty()) T[i] = glm::vec4(tangents[4 * v], tangents[4 * v + 1], tangents[4 * v + 2], tangents[4 * v + 3]);
    }
    if (!T.empty() && tangents.empty()) {
      // A normal map with no TANGENT: the UVs' frame (arbitrary where there are no UVs).
      for (size_t t = 0; t < n / 3; ++t) {
        const glm::vec2 zero[3] = {};
        const glm::vec3 none[3] = {};
        triangle_tangents(&P[3 * t], UV.empty() ? zero : &UV[3 * t], N.empty() ? none : &N[3 * t], &T[3 * t]);
      }
    }
    const std::vector<uint32_t> ids(n / 3, material);
    builder_.append(P, N, ids, world, false, src_.display + ": " + where,
                    CornerAttributes{UV.empty() ? nullptr : &UV, T.empty() ? nullptr : &T});
  }

  // Corner indices, 3 per triangle, counter-clockwise as glTF 2.0 §3.7.2.1 defines each mode.
  std::vector<uint32_t> triangles(int mode, const std::vector<uint32_t>& c, const std::string& where) {
    std::vector<uint32_t> t;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (c.size() % 3) src_.fail(where, std::to_string(c.size()) + " corners is not a multiple of 3");
      return c;
    }
    if (c.size() < 3) return t;
    t.reserve(3 * (c.size() - 2));
    for (size_t i = 0; i + 2 < c.size(); ++i) {
      if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        t.insert(t.end(), {c[i], c[i + 1 + i % 2], c[i + 2 - i % 2]});
      } else {
        t.insert(t.end(), {c[i + 1], c[i + 2], c[0]});
      }
    }
    return t;
  }

  void report_ignored() {
    const tinygltf::Model& m = model();
    if (skipped_lines_) warn("ignoring " + std::to_string(skipped_lines_) + " point and line primitives (only triangles render)");
    if (skipped_no_position_) warn("ignoring " + std::to_string(skipped_no_position_) + " primitives without POSITION");
    if (morph_targets_) warn("ignoring morph targets (meshes keep their base shape)");
    if (!m.skins.empty()) warn("ignoring " + std::to_string(m.skins.size()) + " skins (meshes keep their bind pose)");
    if (!m.animations.empty()) warn("ignoring " + std::to_string(m.animations.size()) + " animations");
    if (!m.lights.empty()) {
      warn("ignoring " + std::to_string(m.lights.size()) +
           " KHR_lights_punctual lights (emissive materials and the sky light icvk scenes)");
    }
    for (const std::string& e : m.extensionsUsed) {
      // Material extensions are reported with their material, lights above.
      if (k_supported_extensions.count(e) || e.rfind("KHR_materials_", 0) == 0 || e == "KHR_lights_punctual") continue;
      warn("ignoring unsupported extension " + e);
    }
  }

  GltfSource src_;
  Scene& scene_;
  GeometryBuilder& builder_;
  GltfMaterials materials_;
  size_t skipped_lines_ = 0, skipped_no_position_ = 0;
  bool morph_targets_ = false;
};

}  // namespace

void append_gltf(Scene& scene, GeometryBuilder& builder, const fs::path& file, const std::string& display,
                 const glm::mat4& transform) {
  const tinygltf::Model model = parse(file, display);
  Reader(model, scene, builder, display).run(transform);
}

}  // namespace icvk
