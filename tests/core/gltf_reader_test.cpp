// glTF 2.0 loading (src/scene/gltf_reader.h through load_scene): the committed textured scene
// and box.glb load with their materials, textures and cameras; node transforms place meshes
// keeping their front faces; every kind of bad file is an InputError naming the file and the
// problem; what icvk ignores is a warning. Small files are written per test, their buffers as
// data: URIs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <unistd.h>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/scene.h"
#include "scene/scene_loader.h"

namespace {

namespace fs = std::filesystem;
using icvk::InputError;
using icvk::Scene;
using nlohmann::json;

const fs::path k_textured = fs::path(ICVK_SOURCE_DIR) / "assets" / "scenes" / "textured";

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "in: " << (text) << "\nmissing: " << (part)

bool near(const glm::vec3& a, const glm::vec3& b, float tol = 1e-5f) { return glm::length(a - b) <= tol; }

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 2]));
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? k[v & 63] : '=';
  }
  return out;
}

template <class T>
void append(std::string& bytes, const std::vector<T>& values) {
  const size_t at = bytes.size();
  bytes.resize(at + values.size() * sizeof(T));
  std::memcpy(&bytes[at], values.data(), values.size() * sizeof(T));
}

// One triangle (or more), indexed, its buffer a data: URI: the base the tests change.
json triangle_doc(const std::vector<float>& positions = {0, 0, 0, 1, 0, 0, 0, 1, 0},
                  const std::vector<uint16_t>& indices = {0, 1, 2}) {
  std::string buffer;
  append(buffer, positions);
  append(buffer, indices);
  while (buffer.size() % 4) buffer += '\0';
  const size_t pbytes = positions.size() * 4;
  return {{"asset", {{"version", "2.0"}}},
          {"buffers", {{{"byteLength", buffer.size()}, {"uri", "data:application/octet-stream;base64," + base64(buffer)}}}},
          {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", pbytes}},
                           {{"buffer", 0}, {"byteOffset", pbytes}, {"byteLength", indices.size() * 2}}}},
          {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", positions.size() / 3}, {"type", "VEC3"}},
                         {{"bufferView", 1}, {"componentType", 5123}, {"count", indices.size()}, {"type", "SCALAR"}}}},
          {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
          {"nodes", {{{"mesh", 0}}}},
          {"scenes", {{{"nodes", {0}}}}},
          {"scene", 0}};
}

class GltfReader : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("icvk_gltf_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& bytes) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  fs::path write(const json& doc) const { return write("in.gltf", doc.dump()); }

  // The InputError's message; the test fails if the file loads. Every message names the file.
  static std::string error_of(const fs::path& p) {
    try {
      icvk::load_scene(p);
    } catch (const InputError& e) {
      EXPECT_CONTAINS(e.what(), p.string() + ": ");
      return e.what();
    }
    ADD_FAILURE() << p << " loaded, but should not have";
    return {};
  }
  std::string error_of(const json& doc) const { return error_of(write(doc)); }

  fs::path dir_;
};

const icvk::Material* find_material(const Scene& s, const std::string& name) {
  for (const icvk::Material& m : s.materials) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

// --- the committed scenes ------------------------------------------------------------------------

TEST_F(GltfReader, TexturedRoomLoadsWithMaterialsTexturesAndCameras) {
  const Scene s = icvk::load_scene(k_textured / "textured.gltf");
  // 5 walls and the lamp (2 each), the box (12), the 16 x 24 sphere (768, less the 48 at its poles).
  EXPECT_EQ(s.triangle_count(), 10u + 2u + 12u + 720u);
  EXPECT_EQ(s.dropped_degenerate, 48u);
  EXPECT_EQ(s.materials.size(), 8u);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  EXPECT_EQ(s.normals.size(), s.positions.size());
  EXPECT_EQ(s.uvs.size(), s.positions.size());
  EXPECT_EQ(s.tangents.size(), s.positions.size());  // the wall's normal map needs them

  for (const icvk::Material& m : s.materials) EXPECT_EQ(m.type, icvk::MaterialType::plastic) << m.name;
  const icvk::Material* lamp = find_material(s, "lamp");
  ASSERT_TRUE(lamp);
  EXPECT_TRUE(near(lamp->emission, glm::vec3(12.0f, 10.8f, 9.6f), 1e-4f));
  const icvk::Material* floor = find_material(s, "checker floor");
  ASSERT_TRUE(floor && floor->base_color_texture.used());
  EXPECT_EQ(floor->base_color_texture.scale, glm::vec2(4.0f));
  EXPECT_FLOAT_EQ(floor->roughness, 0.8f);
  EXPECT_FLOAT_EQ(floor->metallic, 0.0f);
  const icvk::Texture& checker = s.textures.at(size_t(floor->base_color_texture.texture));
  EXPECT_EQ(checker.width, 64u);
  EXPECT_EQ(checker.height, 64u);
  EXPECT_EQ(checker.rgba.size(), 64u * 64u * 4u);
  EXPECT_TRUE(checker.nearest);
  EXPECT_TRUE(checker.repeat_s && checker.repeat_t);
  EXPECT_EQ(checker.rgba[0], 230);
  EXPECT_EQ(checker.rgba[3], 255);  // RGB decoded to RGBA
  const icvk::Material* wall = find_material(s, "bumpy wall");
  ASSERT_TRUE(wall && wall->normal_texture.used());
  EXPECT_FLOAT_EQ(wall->normal_texture.strength, 1.0f);
  const icvk::Material* box = find_material(s, "striped box");
  ASSERT_TRUE(box && box->metallic_roughness_texture.used());
  EXPECT_FLOAT_EQ(box->specular_weight, 0.5f);
  EXPECT_TRUE(near(box->specular, glm::vec3(1.0f, 0.9f, 0.8f)));
  EXPECT_EQ(s.textures.at(size_t(box->metallic_roughness_texture.texture)).width, 32u);
  const icvk::Material* gold = find_material(s, "glossy gold");
  ASSERT_TRUE(gold);
  EXPECT_FLOAT_EQ(gold->metallic, 1.0f);
  EXPECT_FLOAT_EQ(gold->roughness, 0.3f);
  EXPECT_TRUE(near(gold->albedo, glm::vec3(0.9f, 0.7f, 0.3f)));
  EXPECT_EQ(s.textures.size(), 3u);

  ASSERT_EQ(s.cameras.size(), 2u);
  EXPECT_FALSE(s.camera_framed);
  EXPECT_TRUE(near(s.camera.position, glm::vec3(0.0f, 1.0f, 3.4f)));
  EXPECT_TRUE(near(s.camera.forward, glm::vec3(0.0f, 0.0f, -1.0f)));
  EXPECT_TRUE(near(s.camera.up, glm::vec3(0.0f, 1.0f, 0.0f)));
  EXPECT_NEAR(s.camera.vertical_fov_deg, 0.7 * 180.0 / 3.14159265358979, 1e-3);
  EXPECT_EQ(s.camera.width, 512u);
  EXPECT_EQ(s.camera.height, 512u);
  const icvk::Camera& corner = s.cameras[1];
  EXPECT_TRUE(near(corner.position, glm::vec3(0.8f, 1.6f, 2.4f)));
  EXPECT_TRUE(near(corner.forward, glm::normalize(glm::vec3(-0.8f, -0.8f, -2.9f))));
  EXPECT_EQ(corner.height, 341u);  // 512 / 1.5

  // Tangents on the back wall: +x (u grows to the right), and v grows downwards: w = -1.
  for (size_t t = 0; t < s.triangle_count(); ++t) {
    if (s.materials[s.material_ids[t]].name != "bumpy wall") continue;
    for (size_t k = 0; k < 3; ++k) {
      EXPECT_TRUE(near(glm::vec3(s.tangents[3 * t + k]), glm::vec3(1, 0, 0))) << t;
      EXPECT_EQ(s.tangents[3 * t + k].w, -1.0f);
    }
  }
  // The box's node (T R S) puts its centre at (-0.4, 0.3, -0.3).
  glm::vec3 sum(0.0f);
  size_t n = 0;
  for (size_t t = 0; t < s.triangle_count(); ++t) {
    if (s.materials[s.material_ids[t]].name != "striped box") continue;
    for (size_t k = 0; k < 3; ++k) sum += s.positions[3 * t + k];
    n += 3;
  }
  EXPECT_TRUE(near(sum / float(n), glm::vec3(-0.4f, 0.3f, -0.3f), 1e-4f));
}

TEST_F(GltfReader, SelectCameraPicksAFileCamera) {
  Scene s = icvk::load_scene(k_textured / "textured.gltf");
  icvk::select_camera(s, 1);
  EXPECT_TRUE(near(s.camera.position, glm::vec3(0.8f, 1.6f, 2.4f)));
  try {
    icvk::select_camera(s, 2);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "textured.gltf: camera 2 is out of range (the scene defines 2 cameras: 0 to 1)");
  }
  Scene box = icvk::load_scene(k_textured / "box.glb");
  try {
    icvk::select_camera(box, 0);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "box.glb: camera 0: the scene defines no cameras");
  }
}

TEST_F(GltfReader, BinaryGltfWithItsImageInABufferView) {
  const Scene s = icvk::load_scene(k_textured / "box.glb");
  EXPECT_EQ(s.triangle_count(), 12u);
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.textures[0].width, 16u);
  EXPECT_CONTAINS(s.textures[0].name, "box.glb#images[0]");
  EXPECT_TRUE(s.camera_framed);
  EXPECT_TRUE(s.cameras.empty());
  // Upper-case extensions load too.
  const fs::path upper = dir_ / "BOX.GLB";
  fs::copy_file(k_textured / "box.glb", upper);
  EXPECT_EQ(icvk::load_scene(upper).triangle_count(), 12u);
}

TEST_F(GltfReader, AJsonSceneMayPlaceAGltfModel) {
  fs::copy_file(k_textured / "box.glb", dir_ / "box.glb");
  const fs::path scene = write("scene.json", R"({"sky": {"radiance": 1},
    "meshes": [{"type": "gltf", "file": "box.glb", "transform": {"translate": [10, 0, 0]}}]})");
  const Scene s = icvk::load_scene(scene);
  EXPECT_EQ(s.triangle_count(), 12u);
  for (const glm::vec3& p : s.positions) EXPECT_NEAR(p.x, 10.0f, 0.5f + 1e-5f);
  EXPECT_EQ(s.textures.size(), 1u);
  EXPECT_TRUE(s.camera_framed);
  const fs::path bad = write("bad.json", R"({"meshes": [{"type": "gltf", "file": "box.glb", "material": "x"}]})");
  EXPECT_CONTAINS(error_of(bad), "meshes[0].material: unknown key (expected one of: type, file, transform)");
  write("broken.glb", "glTF");
  const fs::path broken = write("broken.json", R"({"meshes": [{"type": "gltf", "file": "broken.glb"}]})");
  EXPECT_CONTAINS(error_of(broken), "meshes[0].file: " + (dir_ / "broken.glb").string() + ": truncated binary glTF");
}

// docs/reliability.md's rows for these files quote the messages checked here (with paths relative
// to the repository root there).
TEST_F(GltfReader, CommittedBadFilesGiveTheDocumentedMessages) {
  const fs::path bad = fs::path(ICVK_SOURCE_DIR) / "tests" / "data" / "bad";
  EXPECT_CONTAINS(error_of(bad / "truncated.glb"), "truncated.glb: truncated binary glTF: the header says 2092 bytes, the file has 1046");
  EXPECT_CONTAINS(error_of(bad / "index_out_of_range.gltf"),
                  "index_out_of_range.gltf: meshes[0].primitives[0].indices: index 2 refers to vertex 5 of 3");
  EXPECT_CONTAINS(error_of(bad / "required_extension.gltf"),
                  "required_extension.gltf: requires extension KHR_draco_mesh_compression, which icvk does not support");
}

// --- node transforms ---------------------------------------------------------------------------

TEST_F(GltfReader, NodeTransformsComposeMatrixAndTrs) {
  json doc = triangle_doc();
  // Parent: a matrix (scale 2, then translate (1, 2, 3)); child: TRS (translate (0, 0, 1)).
  doc["nodes"] = {{{"matrix", {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 1, 2, 3, 1}}, {"children", {1}}},
                  {{"mesh", 0}, {"translation", {0, 0, 1}}}};
  const Scene s = icvk::load_scene(write(doc));
  ASSERT_EQ(s.triangle_count(), 1u);
  EXPECT_TRUE(near(s.positions[0], glm::vec3(1, 2, 5)));
  EXPECT_TRUE(near(s.positions[1], glm::vec3(3, 2, 5)));
  EXPECT_TRUE(near(s.positions[2], glm::vec3(1, 4, 5)));
  EXPECT_TRUE(s.camera_framed);
}

TEST_F(GltfReader, MirroringNodesKeepTheFrontFace) {
  json doc = triangle_doc();
  doc["accessors"].push_back({{"bufferView", 2}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}});
  // Normals (0, 0, 1) in a second buffer.
  std::string normals;
  append(normals, std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1});
  doc["buffers"].push_back({{"byteLength", 36}, {"uri", "data:application/octet-stream;base64," + base64(normals)}});
  doc["bufferViews"].push_back({{"buffer", 1}, {"byteLength", 36}});
  doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 2;
  doc["nodes"][0]["scale"] = {-1, 1, 1};
  const Scene s = icvk::load_scene(write(doc));
  ASSERT_EQ(s.triangle_count(), 1u);
  const glm::vec3 geometric = glm::cross(s.positions[1] - s.positions[0], s.positions[2] - s.positions[0]);
  // The mirror keeps the normal (0, 0, 1) and the winding is turned so the front still faces it.
  EXPECT_TRUE(near(s.normals[0], glm::vec3(0, 0, 1)));
  EXPECT_GT(geometric.z, 0.0f);
}

TEST_F(GltfReader, StripsFansAndUnindexedPrimitives) {
  json doc = triangle_doc({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, {0, 1, 2, 3});
  doc["meshes"][0]["primitives"][0]["mode"] = 5;  // strip: (0 1 2), (2 1 3)
  Scene s = icvk::load_scene(write(doc));
  ASSERT_EQ(s.triangle_count(), 2u);
  for (size_t t = 0; t < 2; ++t) {
    EXPECT_GT(glm::cross(s.positions[3 * t + 1] - s.positions[3 * t], s.positions[3 * t + 2] - s.positions[3 * t]).z, 0.0f);
  }
  doc = triangle_doc();
  doc["meshes"][0]["primitives"][0].erase("indices");
  EXPECT_EQ(icvk::load_scene(write(doc)).triangle_count(), 1u);
  doc["meshes"][0]["primitives"][0]["mode"] = 1;  // lines: ignored, and then nothing is left
  EXPECT_CONTAINS(error_of(doc), "no triangles");
}

TEST_F(GltfReader, DefaultMaterialAndDegenerateTriangles) {
  const Scene s = icvk::load_scene(write(triangle_doc({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 1, 2, 2, 2},
                                                      {0, 1, 2, 3, 4, 5})));
  EXPECT_EQ(s.triangle_count(), 1u);
  EXPECT_EQ(s.dropped_degenerate, 1u);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "default");
  EXPECT_FLOAT_EQ(s.materials[0].metallic, 1.0f);
  EXPECT_TRUE(s.uvs.empty());
  EXPECT_TRUE(s.tangents.empty());
  EXPECT_TRUE(s.normals.empty());
}

// --- bad files -----------------------------------------------------------------------------------

TEST_F(GltfReader, TruncatedGlbIsAnError) {
  const std::string glb = read_bytes(k_textured / "box.glb");
  EXPECT_CONTAINS(error_of(write("cut.glb", glb.substr(0, glb.size() / 2))), "truncated binary glTF: the header says");
  EXPECT_CONTAINS(error_of(write("tiny.glb", glb.substr(0, 10))), "truncated binary glTF: 10 bytes");
  EXPECT_CONTAINS(error_of(write("text.glb", "{}")), "not a binary glTF");
  // A BIN chunk whose length runs past the file by less than its own header: tinygltf 2.7.0
  // would read past the end.
  std::string over = glb;
  const uint32_t json_length = uint32_t(uint8_t(over[12])) | uint32_t(uint8_t(over[13])) << 8;
  const size_t bin_header = 20 + json_length;
  uint32_t bin_length;
  std::memcpy(&bin_length, &over[bin_header], 4);
  bin_length += 4;
  std::memcpy(&over[bin_header], &bin_length, 4);
  EXPECT_CONTAINS(error_of(write("over.glb", over)), "the BIN chunk runs past the end of the file");
}

TEST_F(GltfReader, BadJsonIsAnError) {
  EXPECT_CONTAINS(error_of(write("bad.gltf", "{\"asset\": {\"version\": \"2.0\"}, ")), "parse");
  EXPECT_CONTAINS(error_of(write("empty.gltf", "")), "JSON string too short");
}

TEST_F(GltfReader, MissingBufferAndImageFilesAreErrors) {
  json doc = triangle_doc();
  doc["buffers"][0]["uri"] = "nothere.bin";
  EXPECT_CONTAINS(error_of(doc), "nothere.bin");
  // The buffer file is not searched for in the working directory either.
  doc = triangle_doc();
  doc["images"] = {{{"uri", "missing.png"}}};
  doc["textures"] = {{{"source", 0}}};
  doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  EXPECT_CONTAINS(error_of(doc), "images[0] ('missing.png'): cannot read the image file");
}

TEST_F(GltfReader, AccessorsOutOfRangeAreErrors) {
  json doc = triangle_doc();
  doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 7;
  EXPECT_CONTAINS(error_of(doc), "meshes[0].primitives[0].attributes.POSITION: accessor 7 is out of range (the file has 2)");

  doc = triangle_doc({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 5});
  EXPECT_CONTAINS(error_of(doc), "meshes[0].primitives[0].indices: index 2 refers to vertex 5 of 3");

  doc = triangle_doc();
  doc["accessors"][0]["count"] = 10;
  EXPECT_CONTAINS(error_of(doc), "accessors[0]: 10 elements of 12 bytes from byteOffset 0 (stride 12) read past the end of bufferViews[0]");

  doc = triangle_doc();
  doc["bufferViews"][0]["byteLength"] = 1000;
  EXPECT_CONTAINS(error_of(doc), "bufferViews[0]: bytes 0 + 1000 lie past the end of buffers[0]");

  doc = triangle_doc();
  doc["accessors"][0]["componentType"] = 5121;
  EXPECT_CONTAINS(error_of(doc), "UNSIGNED_BYTE is not allowed here (allowed: FLOAT)");

  doc = triangle_doc();
  doc["accessors"][0].erase("bufferView");
  doc["accessors"][0]["count"] = 1000000000;
  EXPECT_CONTAINS(error_of(doc), "without a bufferView");

  doc = triangle_doc();
  doc["nodes"][0]["children"] = {0};
  EXPECT_CONTAINS(error_of(doc), "nodes[0]: is reached twice");
}

TEST_F(GltfReader, SparseAccessorsSubstituteValues) {
  // Base positions of the triangle, the second vertex replaced through a sparse accessor.
  json doc = triangle_doc({0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0}, {0, 1, 2, 0});
  // indices: the last uint16 (value 0) is reused as bufferView 1's second half; values: (5, 0, 0).
  doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 12}});
  doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 2}});
  doc["accessors"][0]["count"] = 3;
  doc["accessors"][0]["sparse"] = {{"count", 1},
                                   {"indices", {{"bufferView", 3}, {"componentType", 5123}}},
                                   {"values", {{"bufferView", 2}}}};
  doc["accessors"][1]["count"] = 3;
  const Scene s = icvk::load_scene(write(doc));
  ASSERT_EQ(s.triangle_count(), 1u);
  EXPECT_TRUE(near(s.positions[0], glm::vec3(5, 0, 0)));
  doc["accessors"][0]["sparse"]["count"] = 4;
  EXPECT_CONTAINS(error_of(doc), "sparse.count 4 must be in [1, 3]");
}

TEST_F(GltfReader, NonFinitePositionsAreErrors) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_CONTAINS(error_of(triangle_doc({0, 0, 0, nan, 0, 0, 0, 1, 0})), "accessors[0]: element 1 is not finite");
  json doc = triangle_doc();
  doc["nodes"][0]["scale"] = {1e38, 1e38, 1e38};
  doc["nodes"][0]["translation"] = {3e38, 0, 0};
  EXPECT_CONTAINS(error_of(doc), "is not finite after the transform");
}

TEST_F(GltfReader, MaterialErrors) {
  json doc = triangle_doc();
  doc["meshes"][0]["primitives"][0]["material"] = 3;
  EXPECT_CONTAINS(error_of(doc), "meshes[0].primitives[0].material: material 3 is out of range (the file has 0)");
  doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorFactor", {2, 0, 0, 1}}}}}};
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  EXPECT_CONTAINS(error_of(doc), "materials[0].pbrMetallicRoughness.baseColorFactor: must be in [0, 1], got 2");
}

TEST_F(GltfReader, ImagesThatDoNotDecodeOrAreTooLargeAreErrors) {
  json doc = triangle_doc();
  doc["textures"] = {{{"source", 0}}};
  doc["materials"] = {{{"emissiveTexture", {{"index", 0}}}}};
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  doc["images"] = {{{"uri", "data:image/png;base64," + base64("not a png at all")}}};
  EXPECT_CONTAINS(error_of(doc), "images[0]: cannot decode");
  write("junk.png", "\x89PNG but not really");
  doc["images"] = {{{"uri", "junk.png"}}};
  EXPECT_CONTAINS(error_of(doc), "images[0] ('junk.png'): cannot decode");
  // A PNG header announcing 17000 x 17000 pixels: refused before any pixel is allocated.
  std::string png = "\x89PNG\r\n\x1a\n";
  png += std::string("\0\0\0\x0dIHDR", 8);
  png += std::string("\0\0\x42\x68\0\0\x42\x68\x08\x02\0\0\0", 13);
  png += std::string("\0\0\0\0", 4);
  doc["images"] = {{{"uri", "data:image/png;base64," + base64(png)}}};
  EXPECT_CONTAINS(error_of(doc), "images[0]: 17000x17000 pixels is out of range");
}

TEST_F(GltfReader, RequiredExtensionsMustBeSupported) {
  json doc = triangle_doc();
  doc["extensionsUsed"] = {"KHR_draco_mesh_compression", "KHR_texture_transform"};
  doc["extensionsRequired"] = {"KHR_texture_transform", "KHR_draco_mesh_compression"};
  EXPECT_CONTAINS(error_of(doc), "requires extension KHR_draco_mesh_compression, which icvk does not support");
  doc["extensionsRequired"] = {"KHR_texture_transform"};
  const Scene s = icvk::load_scene(write(doc));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_CONTAINS(s.warnings[0], "in.gltf: ignoring unsupported extension KHR_draco_mesh_compression");
}

TEST_F(GltfReader, IgnoredFeaturesAreOneWarningEach) {
  json doc = triangle_doc();
  doc["extensionsUsed"] = {"KHR_materials_clearcoat", "KHR_lights_punctual"};
  doc["extensions"] = {{"KHR_lights_punctual", {{"lights", {{{"type", "point"}}}}}}};
  doc["materials"] = {{{"name", "coat"},
                       {"alphaMode", "BLEND"},
                       {"extensions", {{"KHR_materials_clearcoat", {{"clearcoatFactor", 1}}}}},
                       {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}, {"texCoord", 1}}}}}}};
  doc["textures"] = {{{"source", 0}}};
  doc["images"] = {{{"uri", (k_textured / "checker.png").string()}}};
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  doc["images"][0]["uri"] = "checker.png";
  fs::copy_file(k_textured / "checker.png", dir_ / "checker.png");
  const Scene s = icvk::load_scene(write(doc));
  const std::string file = (dir_ / "in.gltf").string() + ": ";
  std::string all;
  for (const std::string& w : s.warnings) all += w + "\n";
  EXPECT_EQ(s.warnings.size(), 4u) << all;
  EXPECT_CONTAINS(all, file + "ignoring unsupported extension KHR_materials_clearcoat (material 'coat')\n");
  EXPECT_CONTAINS(all, file + "alphaMode BLEND is not supported, rendered opaque (material 'coat')\n");
  EXPECT_CONTAINS(all, file + "materials[0].pbrMetallicRoughness.baseColorTexture: texCoord 1 is not supported");
  EXPECT_CONTAINS(all, file + "ignoring 1 KHR_lights_punctual lights");
}

TEST_F(GltfReader, CamerasFollowTheirNodes) {
  json doc = triangle_doc();
  doc["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"aspectRatio", 2.0}, {"znear", 0.1}}}},
                    {{"type", "orthographic"}, {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"zfar", 10}, {"znear", 0.1}}}}};
  // Turned 90 degrees about +y: it looks down -x.
  const double h = std::sqrt(0.5);
  doc["nodes"].push_back({{"camera", 0}, {"translation", {5, 0, 0}}, {"rotation", {0, h, 0, h}}});
  doc["nodes"].push_back({{"camera", 1}});
  doc["scenes"][0]["nodes"] = {0, 1, 2};
  const Scene s = icvk::load_scene(write(doc));
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_TRUE(near(s.camera.position, glm::vec3(5, 0, 0)));
  EXPECT_TRUE(near(s.camera.forward, glm::vec3(-1, 0, 0)));
  EXPECT_TRUE(near(s.camera.up, glm::vec3(0, 1, 0)));
  EXPECT_EQ(s.camera.height, 256u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_CONTAINS(s.warnings[0], "cameras[1]: orthographic cameras are not supported, ignored");
  doc["cameras"][0]["perspective"]["yfov"] = 4.0;
  EXPECT_CONTAINS(error_of(doc), "cameras[0].perspective.yfov: must be in (0, pi)");
}

}  // namespace
