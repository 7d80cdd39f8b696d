// load_scene (src/scene/scene_loader.h): the asset scenes load as documented in
// docs/scene-format.md, and every kind of bad input is an InputError that names the file and the
// place in it. Inputs are written into a fresh temporary directory per test.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <unistd.h>

#include "scene/scene.h"
#include "scene/scene_loader.h"

namespace {

namespace fs = std::filesystem;
using icvk::InputError;
using icvk::Scene;
using icvk::Material;
using icvk::MaterialType;
using icvk::effective_type;
using icvk::scene_content_hash;
using icvk::scene_features;

const fs::path k_scenes = fs::path(ICVK_SOURCE_DIR) / "assets" / "scenes";

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "in: " << (text) << "\nmissing: " << (part)

glm::vec3 geometric_normal(const Scene& s, size_t t) {
  return glm::normalize(glm::cross(s.positions[3 * t + 1] - s.positions[3 * t], s.positions[3 * t + 2] - s.positions[3 * t]));
}

const icvk::Material& material_of(const Scene& s, size_t t) { return s.materials.at(s.material_ids.at(t)); }

size_t count_material(const Scene& s, const std::string& name) {
  size_t n = 0;
  for (size_t t = 0; t < s.triangle_count(); ++t) n += material_of(s, t).name == name;
  return n;
}

bool near(const glm::vec3& a, const glm::vec3& b, float tol = 1e-5f) { return glm::length(a - b) <= tol; }

// The smallest scene that loads: a floor and a lamp facing it. Tests change one part at a time.
struct SceneText {
  std::string camera = R"({"position": [0, 1, 3], "target": [0, 0, 0]})";
  std::string materials = R"({"white": {"albedo": 0.8}, "lamp": {"emission": 5}})";
  std::string floor = R"({"type": "quad", "corners": [[-1, 0, -1], [-1, 0, 1], [1, 0, 1], [1, 0, -1]], "material": "white"})";
  std::string lamp =
      R"({"type": "quad", "corners": [[-0.2, 2, -0.2], [0.2, 2, -0.2], [0.2, 2, 0.2], [-0.2, 2, 0.2]], "material": "lamp"})";
  std::string extra_meshes;  // appended to "meshes", each with a leading comma
  std::string extra;         // more top-level members, each with a leading comma

  std::string str() const {
    return "{\n\"camera\": " + camera + ",\n\"materials\": " + materials + ",\n\"meshes\": [" + floor + ", " + lamp +
           extra_meshes + "]" + extra + "\n}\n";
  }
};

class SceneLoader : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("icvk_scene_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  fs::path write_scene(const SceneText& s) const { return write("scene.json", s.str()); }

  // The message of the InputError loading `p` throws; fails the test if it loads.
  static std::string error_of(const fs::path& p) {
    try {
      icvk::load_scene(p);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << p << " loaded, but should not have";
    return {};
  }
  std::string scene_error(const SceneText& s) const { return error_of(write_scene(s)); }
  // "<dir>/scene.json: " + rest
  std::string at_scene(const std::string& rest) const { return (dir_ / "scene.json").string() + ": " + rest; }

  fs::path dir_;
};

// --- the asset scenes ----------------------------------------------------------------------------

TEST_F(SceneLoader, CornellBoxLoadsWithItsMaterialsAndCamera) {
  const Scene s = icvk::load_scene(k_scenes / "cornell-box.json");
  EXPECT_EQ(s.name, "cornell-box");
  // 5 walls, 6 + 6 box faces and the light: 18 quads.
  EXPECT_EQ(s.triangle_count(), 36u);
  EXPECT_EQ(s.positions.size(), 3 * s.triangle_count());
  EXPECT_TRUE(s.normals.empty());  // the OBJ has no vn
  EXPECT_EQ(s.dropped_degenerate, 0u);
  EXPECT_EQ(s.materials.size(), 8u);
  const std::map<std::string, size_t> expected = {{"floor", 2},    {"ceiling", 2},  {"backWall", 2}, {"rightWall", 2},
                                                  {"leftWall", 2}, {"shortBox", 12}, {"tallBox", 12}, {"light", 2}};
  for (const auto& [name, count] : expected) EXPECT_EQ(count_material(s, name), count) << name;

  for (size_t t = 0; t < s.triangle_count(); ++t) {
    const icvk::Material& m = material_of(s, t);
    if (m.name == "light") {
      EXPECT_TRUE(near(m.emission, {17.0f, 12.0f, 4.0f}));
      EXPECT_TRUE(near(m.albedo, glm::vec3(0.78f)));
      // One-sided emission: the light must face down, into the box.
      EXPECT_TRUE(near(geometric_normal(s, t), {0.0f, -1.0f, 0.0f}));
    } else {
      EXPECT_EQ(m.emission, glm::vec3(0.0f)) << m.name;
    }
    if (m.name == "floor") {
      EXPECT_TRUE(near(geometric_normal(s, t), {0.0f, 1.0f, 0.0f}));
    }
    if (m.name == "ceiling") {
      EXPECT_TRUE(near(geometric_normal(s, t), {0.0f, -1.0f, 0.0f}));
    }
    if (m.name == "leftWall") {
      EXPECT_GT(geometric_normal(s, t).x, 0.99f);
    }
    if (m.name == "rightWall") {
      EXPECT_LT(geometric_normal(s, t).x, -0.99f);
    }
  }
  for (const icvk::Material& m : s.materials) {
    if (m.name == "leftWall") {
      EXPECT_TRUE(near(m.albedo, {0.63f, 0.065f, 0.05f}));
    }
    if (m.name == "floor") {
      EXPECT_TRUE(near(m.albedo, {0.725f, 0.71f, 0.68f}));
    }
  }

  EXPECT_EQ(s.camera.position, glm::vec3(0.0f, 1.0f, 3.9f));
  EXPECT_EQ(s.camera.forward, glm::vec3(0.0f, 0.0f, -1.0f));
  EXPECT_EQ(s.camera.up, glm::vec3(0.0f, 1.0f, 0.0f));
  EXPECT_FLOAT_EQ(s.camera.vertical_fov_deg, 39.3f);
  EXPECT_EQ(s.camera.width, 512u);
  EXPECT_EQ(s.camera.height, 512u);

  const icvk::SceneFeatures f = icvk::scene_features(s);
  EXPECT_FALSE(f.has_sky);
  EXPECT_TRUE(f.has_emissive_triangles);
  EXPECT_EQ(f.emissive_triangle_count, 2u);
  EXPECT_EQ(icvk::feature_names(f), std::vector<std::string>{"emissive-triangles (2)"});
}

// Every edge of a closed, consistently wound mesh is used twice, once in each direction.
void expect_closed(const Scene& s) {
  std::map<std::pair<std::array<float, 3>, std::array<float, 3>>, int> edges;
  const auto key = [](const glm::vec3& v) { return std::array<float, 3>{v.x, v.y, v.z}; };
  for (size_t t = 0; t < s.triangle_count(); ++t) {
    for (size_t k = 0; k < 3; ++k) {
      const glm::vec3 a = s.positions[3 * t + k], b = s.positions[3 * t + (k + 1) % 3];
      ++edges[{key(a), key(b)}];
    }
  }
  for (const auto& [edge, count] : edges) {
    EXPECT_EQ(count, 1);
    const auto reverse = edges.find({edge.second, edge.first});
    EXPECT_TRUE(reverse != edges.end() && reverse->second == 1);
  }
}

TEST_F(SceneLoader, FurnaceIsAClosedInwardBoxWithTheCameraInside) {
  const Scene s = icvk::load_scene(k_scenes / "furnace.json");
  ASSERT_EQ(s.triangle_count(), 12u);
  expect_closed(s);
  const glm::vec3 centre(0.0f);
  for (size_t t = 0; t < s.triangle_count(); ++t) {
    const glm::vec3 mid = (s.positions[3 * t] + s.positions[3 * t + 1] + s.positions[3 * t + 2]) / 3.0f;
    EXPECT_LT(glm::dot(geometric_normal(s, t), mid - centre), 0.0f) << "triangle " << t << " faces out";
    EXPECT_EQ(material_of(s, t).albedo, glm::vec3(0.5f));
    EXPECT_EQ(material_of(s, t).emission, glm::vec3(1.0f));
  }
  EXPECT_TRUE(glm::all(glm::lessThan(glm::abs(s.camera.position), glm::vec3(1.0f))));
  EXPECT_EQ(s.sky_radiance, glm::vec3(0.0f));
  EXPECT_EQ(s.settings.max_depth, 64u);
  EXPECT_EQ(icvk::scene_features(s).emissive_triangle_count, 12u);
}

TEST_F(SceneLoader, SkyPlaneIsALargeUpwardPlaneUnderTheSky) {
  const Scene s = icvk::load_scene(k_scenes / "sky-plane.json");
  ASSERT_EQ(s.triangle_count(), 2u);
  for (size_t t = 0; t < 2; ++t) {
    EXPECT_TRUE(near(geometric_normal(s, t), {0.0f, 1.0f, 0.0f}));
    EXPECT_EQ(material_of(s, t).albedo, glm::vec3(0.5f));
    EXPECT_EQ(material_of(s, t).emission, glm::vec3(0.0f));
  }
  for (const glm::vec3& p : s.positions) {
    EXPECT_EQ(std::fabs(p.x), 1000.0f);
    EXPECT_EQ(std::fabs(p.z), 1000.0f);
  }
  EXPECT_EQ(s.sky_radiance, glm::vec3(1.0f));
  EXPECT_TRUE(near(s.camera.forward, {0.0f, -1.0f, 0.0f}));
  const icvk::SceneFeatures f = icvk::scene_features(s);
  EXPECT_TRUE(f.has_sky);
  EXPECT_FALSE(f.has_emissive_triangles);
  EXPECT_EQ(icvk::feature_names(f), std::vector<std::string>{"sky"});
}

TEST_F(SceneLoader, GeneratedBenchSceneLoads) {
  const Scene s = icvk::load_scene(ICVK_BENCH_SCENE);
  EXPECT_GE(s.triangle_count(), 350000u);
  EXPECT_EQ(s.dropped_degenerate, 0u);
  // The spheres carry vertex normals; the rest get geometric ones, so the array stays complete.
  ASSERT_EQ(s.normals.size(), s.positions.size());
  size_t light = 0;
  for (size_t t = 0; t < s.triangle_count(); ++t) {
    const glm::vec3 g = geometric_normal(s, t);
    for (size_t k = 0; k < 3; ++k) {
      EXPECT_NEAR(glm::length(s.normals[3 * t + k]), 1.0f, 1e-5f);
      // Smooth normals of a displaced sphere stay within ~60 degrees of the faces they shade.
      if (glm::dot(s.normals[3 * t + k], g) < 0.5f) ADD_FAILURE() << "triangle " << t << " normal disagrees";
    }
    if (material_of(s, t).name == "light") {
      ++light;
      EXPECT_TRUE(near(g, {0.0f, -1.0f, 0.0f}));
    }
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_EQ(light, 2u);
}

TEST_F(SceneLoader, FeatureNamesForSkyAndTriangles) {
  icvk::SceneFeatures f;
  EXPECT_EQ(icvk::feature_names(f), std::vector<std::string>{"none"});
  f.has_sky = true;
  f.has_emissive_triangles = true;
  f.emissive_triangle_count = 7;
  EXPECT_EQ(icvk::feature_names(f), (std::vector<std::string>{"sky", "emissive-triangles (7)"}));
}

// --- bare OBJ and the automatic camera -----------------------------------------------------------

// True if p projects inside the image of `cam`.
bool in_view(const icvk::Camera& cam, const glm::vec3& p) {
  const glm::vec3 right = glm::cross(cam.forward, cam.up);
  const glm::vec3 d = p - cam.position;
  const float z = glm::dot(d, cam.forward);
  const float tan_v = std::tan(glm::radians(0.5f * cam.vertical_fov_deg));
  const float tan_h = tan_v * float(cam.width) / float(cam.height);
  return z > 0.0f && std::fabs(glm::dot(d, right)) <= z * tan_h && std::fabs(glm::dot(d, cam.up)) <= z * tan_v;
}

TEST_F(SceneLoader, BareObjGetsItsMaterialsAndAFramingCamera) {
  const Scene s = icvk::load_scene(k_scenes / "cornell-box" / "CornellBox-Original.obj");
  EXPECT_EQ(s.name, "CornellBox-Original");
  EXPECT_EQ(s.triangle_count(), 36u);
  EXPECT_EQ(s.materials.size(), 8u);
  EXPECT_EQ(s.camera.width, 512u);
  EXPECT_EQ(s.camera.height, 512u);
  EXPECT_FLOAT_EQ(s.camera.vertical_fov_deg, 45.0f);
  EXPECT_EQ(s.camera.forward, glm::vec3(0.0f, 0.0f, -1.0f));
  EXPECT_GT(s.camera.position.z, 0.99f);
  for (const glm::vec3& p : s.positions) EXPECT_TRUE(in_view(s.camera, p)) << p.x << " " << p.y << " " << p.z;
  EXPECT_EQ(s.settings.spp, icvk::RenderSettings{}.spp);
  EXPECT_EQ(s.sky_radiance, glm::vec3(0.0f));
  EXPECT_TRUE(s.camera_framed);
  // Framed again for a tall or a wide image (what `icvk render --resolution` does), it still sees all.
  for (const auto& [w, h] : {std::pair(64u, 256u), std::pair(512u, 64u)}) {
    const icvk::Camera cam = icvk::framed_camera(s, w, h);
    for (const glm::vec3& p : s.positions) EXPECT_TRUE(in_view(cam, p)) << w << "x" << h << ": " << p.x << " " << p.y;
  }
}

TEST(FrameCamera, FitsTheBoundingSphereInTheNarrowerFieldOfView) {
  const glm::vec3 lo(-1.0f, 2.0f, -3.0f), hi(3.0f, 4.0f, 1.0f);
  for (const auto& [w, h] : {std::pair{512u, 512u}, std::pair{200u, 800u}, std::pair{800u, 200u}}) {
    const icvk::Camera cam = icvk::frame_camera(lo, hi, w, h);
    EXPECT_EQ(cam.width, w);
    EXPECT_EQ(cam.height, h);
    for (int i = 0; i < 8; ++i) {
      const glm::vec3 corner(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
      EXPECT_TRUE(in_view(cam, corner)) << w << "x" << h << " corner " << i;
    }
    // Tight: the sphere touches the narrower side, so twice the distance would waste the image.
    const float radius = 0.5f * glm::length(hi - lo);
    const float distance = glm::length(cam.position - 0.5f * (lo + hi));
    const float half_v = glm::radians(22.5f);
    const float half = std::min(half_v, std::atan(std::tan(half_v) * float(w) / float(h)));
    EXPECT_NEAR(distance, radius / std::sin(half), 1e-4f);
  }
}

// --- geometry --------------------------------------------------------------------------------------

TEST_F(SceneLoader, DegenerateTrianglesAreDroppedAndCounted) {
  write("tri.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n"
        "f 1 2 3\n"   // fine
        "f 1 2 4\n"   // collinear
        "f 1 1 3\n"   // repeated corner
        "f 1 2 3\n");  // fine (duplicates are not our business)
  SceneText t;
  t.extra_meshes = R"(, {"file": "tri.obj", "material": "white"})";
  const Scene s = icvk::load_scene(write_scene(t));
  EXPECT_EQ(s.dropped_degenerate, 2u);
  EXPECT_EQ(s.triangle_count(), 4u + 2u);
}

TEST_F(SceneLoader, TheDegenerateTestIsScaleInvariant) {
  for (const char* scale : {"1e-3", "1e3", "1e-6"}) {
    SceneText t;
    t.extra_meshes = std::string(R"(, {"file": "thin.obj", "material": "white", "transform": {"scale": )") + scale + "}}";
    // A 1000:1 sliver: thin but a real triangle at any scale.
    write("thin.obj", "v 0 0 0\nv 1 0 0\nv 0.5 0.001 0\nf 1 2 3\n");
    const Scene s = icvk::load_scene(write_scene(t));
    EXPECT_EQ(s.dropped_degenerate, 0u) << scale;
    EXPECT_EQ(s.triangle_count(), 5u) << scale;
  }
}

TEST_F(SceneLoader, TransformsPlaceMeshesAndKeepTheirFrontFaces) {
  write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\nf 1//1 2//2 3//3\n");
  const auto load_with = [&](const std::string& mesh_options) {
    SceneText t;
    t.extra_meshes = R"(, {"file": "tri.obj", "material": "white")" + mesh_options + "}";
    return icvk::load_scene(write_scene(t));
  };
  // The obj is the third mesh: triangles 4 (after floor and lamp).
  const Scene trs = load_with(R"(, "transform": {"translate": [1, 2, 3], "rotate": {"axis": [0, 1, 0], "degrees": 90}, "scale": 2})");
  EXPECT_TRUE(near(trs.positions[12], {1.0f, 2.0f, 3.0f}));
  EXPECT_TRUE(near(trs.positions[13], {1.0f, 2.0f, 1.0f}));  // (2, 0, 0) turned about +y to (0, 0, -2)
  EXPECT_TRUE(near(trs.positions[14], {1.0f, 4.0f, 3.0f}));
  EXPECT_TRUE(near(trs.normals[12], {1.0f, 0.0f, 0.0f}));
  EXPECT_TRUE(near(geometric_normal(trs, 4), {1.0f, 0.0f, 0.0f}));

  const Scene matrix = load_with(R"(, "transform": {"matrix": [[0, 0, 2, 1], [0, 2, 0, 2], [-2, 0, 0, 3], [0, 0, 0, 1]]})");
  for (size_t i = 12; i < 15; ++i) EXPECT_TRUE(near(matrix.positions[i], trs.positions[i]));

  // Non-uniform scale: normals go through the inverse transpose. A plane z = x tilted...
  write("tilt.obj", "v 0 0 0\nv 1 0 1\nv 0 1 0\nvn -1 0 1\nf 1//1 2//1 3//1\n");
  SceneText t;
  t.extra_meshes = R"(, {"file": "tilt.obj", "material": "white", "transform": {"scale": [2, 1, 1]}})";
  const Scene tilt = icvk::load_scene(write_scene(t));
  EXPECT_TRUE(near(tilt.normals[12], glm::normalize(glm::vec3(-1.0f, 0.0f, 2.0f))));
  EXPECT_TRUE(near(tilt.normals[12], geometric_normal(tilt, 4)));

  // A mirror keeps the front face on the same side of the surface; "flip" turns it around.
  const Scene mirrored = load_with(R"(, "transform": {"scale": [1, 1, -1]})");
  EXPECT_TRUE(near(geometric_normal(mirrored, 4), {0.0f, 0.0f, -1.0f}));
  EXPECT_TRUE(near(mirrored.normals[12], {0.0f, 0.0f, -1.0f}));
  const Scene flipped = load_with(R"(, "flip": true)");
  EXPECT_TRUE(near(geometric_normal(flipped, 4), {0.0f, 0.0f, -1.0f}));
  EXPECT_TRUE(near(flipped.normals[12], {0.0f, 0.0f, -1.0f}));
  const Scene both = load_with(R"(, "flip": true, "transform": {"scale": [-1, 1, 1]})");
  EXPECT_TRUE(near(geometric_normal(both, 4), {0.0f, 0.0f, -1.0f}));
}

TEST_F(SceneLoader, MeshesWithoutNormalsGetGeometricOnesWhenOthersHaveThem) {
  write("smooth.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0.1 0 1\nf 1//1 2//1 3//1\nf 1 3 2\n");
  SceneText t;
  t.extra_meshes = R"(, {"file": "smooth.obj", "material": "white"})";
  const Scene s = icvk::load_scene(write_scene(t));
  ASSERT_EQ(s.triangle_count(), 6u);
  ASSERT_EQ(s.normals.size(), 18u);
  for (size_t t2 : {0u, 1u, 2u, 3u, 5u}) {
    for (size_t k = 0; k < 3; ++k) EXPECT_TRUE(near(s.normals[3 * t2 + k], geometric_normal(s, t2))) << t2;
  }
  EXPECT_TRUE(near(s.normals[12], glm::normalize(glm::vec3(0.1f, 0.0f, 1.0f))));
}

TEST_F(SceneLoader, PolygonsAreTriangulatedKeepingWindingAndArea) {
  // A concave "L" hexagon in the z = 0 plane, counter-clockwise seen from +z, area 3.
  write("poly.obj", "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n"
                    // An arrowhead, concave at its notch (0, 0): only the longer diagonal, notch to
                    // tip, lies inside it, so the usual shorter-diagonal split would fold it.
                    "v 0 0 1\nv 1 -1 1\nv 0 3 1\nv -1 -1 1\nf 7 8 9 10\n");
  SceneText t;
  t.extra_meshes = R"(, {"file": "poly.obj", "material": "white"})";
  const Scene s = icvk::load_scene(write_scene(t));
  ASSERT_EQ(s.triangle_count(), 4u + 4u + 2u);
  float hexagon = 0.0f, arrow = 0.0f;
  for (size_t tri = 4; tri < s.triangle_count(); ++tri) {
    const glm::vec3 c = glm::cross(s.positions[3 * tri + 1] - s.positions[3 * tri], s.positions[3 * tri + 2] - s.positions[3 * tri]);
    EXPECT_GT(c.z, 0.0f) << "triangle " << tri << " turned around";
    (tri < 8 ? hexagon : arrow) += 0.5f * c.z;
  }
  EXPECT_NEAR(hexagon, 3.0f, 1e-5f);
  EXPECT_NEAR(arrow, 3.0f, 1e-5f);
}

TEST_F(SceneLoader, InlineBoxFacesOutUnlessInward) {
  SceneText t;
  t.extra_meshes = R"(, {"type": "box", "min": [-1, -1, -1], "max": [1, 2, 3], "material": "white"})";
  const Scene s = icvk::load_scene(write_scene(t));
  ASSERT_EQ(s.triangle_count(), 4u + 12u);
  Scene box = s;
  box.positions.erase(box.positions.begin(), box.positions.begin() + 12);
  box.material_ids.erase(box.material_ids.begin(), box.material_ids.begin() + 4);
  expect_closed(box);
  for (size_t tri = 0; tri < 12; ++tri) {
    const glm::vec3 mid = (box.positions[3 * tri] + box.positions[3 * tri + 1] + box.positions[3 * tri + 2]) / 3.0f;
    EXPECT_GT(glm::dot(geometric_normal(box, tri), mid - glm::vec3(0.0f, 0.5f, 1.0f)), 0.0f);
  }
}

// --- materials -------------------------------------------------------------------------------------

TEST_F(SceneLoader, SceneMaterialsOverrideMtlFieldsByName) {
  write("m.mtl", "newmtl paint\nKd 0.2 0.3 0.4\nKe 0 0 0\n");
  write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nusemtl paint\nf 1 2 3\n");
  SceneText t;
  t.materials = R"({"white": {"albedo": 0.8}, "lamp": {"emission": 5}, "paint": {"emission": [1, 2, 3]}, "default": {"albedo": 0.25}})";
  t.extra_meshes = R"(, {"file": "m.obj"})";
  const Scene s = icvk::load_scene(write_scene(t));
  ASSERT_EQ(s.triangle_count(), 6u);
  EXPECT_EQ(material_of(s, 4).name, "default");  // the face before any usemtl
  EXPECT_EQ(material_of(s, 4).albedo, glm::vec3(0.25f));
  EXPECT_EQ(material_of(s, 5).name, "paint");
  EXPECT_TRUE(near(material_of(s, 5).albedo, {0.2f, 0.3f, 0.4f}));  // kept from the MTL
  EXPECT_EQ(material_of(s, 5).emission, glm::vec3(1.0f, 2.0f, 3.0f));  // from the scene
  EXPECT_EQ(icvk::scene_features(s).emissive_triangle_count, 3u);
}

TEST_F(SceneLoader, ObjFacesWithoutMaterialAreDefaultWhite) {
  const fs::path obj = write("plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  SceneText t;
  t.extra_meshes = R"(, {"file": "plain.obj"})";
  t.extra = R"(, "sky": {"radiance": [0.1, 0.2, 0.3]})";
  const Scene s = icvk::load_scene(write_scene(t));
  EXPECT_EQ(material_of(s, 4).name, "default");
  EXPECT_EQ(material_of(s, 4).albedo, glm::vec3(0.8f));
  EXPECT_EQ(material_of(s, 4).emission, glm::vec3(0.0f));
  EXPECT_EQ(s.sky_radiance, glm::vec3(0.1f, 0.2f, 0.3f));
}

TEST_F(SceneLoader, UsemtlMayNameAMaterialOnlyTheSceneDefines) {
  write("u.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl lamp\nf 1 2 3\n");
  SceneText t;
  t.extra_meshes = R"(, {"file": "u.obj"})";
  const Scene s = icvk::load_scene(write_scene(t));
  EXPECT_EQ(material_of(s, 4).name, "lamp");
  EXPECT_EQ(material_of(s, 4).emission, glm::vec3(5.0f));
}

// --- settings and camera ---------------------------------------------------------------------------

TEST_F(SceneLoader, RenderSettingsAndCameraAreRead) {
  SceneText t;
  t.camera = R"({"position": [0, 1, 3], "direction": [0, 0, -2], "up": [0, 5, 1], "fov": 30, "resolution": [640, 360]})";
  t.extra = R"(, "render": {"spp": 7, "max_depth": 5, "rr_start_depth": 2, "seed": 4294967295}, "description": "x")";
  const Scene s = icvk::load_scene(write_scene(t));
  EXPECT_EQ(s.settings.spp, 7u);
  EXPECT_EQ(s.settings.max_depth, 5u);
  EXPECT_EQ(s.settings.rr_start_depth, 2u);
  EXPECT_EQ(s.settings.seed, 4294967295u);
  EXPECT_EQ(s.camera.forward, glm::vec3(0.0f, 0.0f, -1.0f));
  EXPECT_TRUE(near(s.camera.up, {0.0f, 1.0f, 0.0f}));  // made orthogonal to forward
  EXPECT_EQ(s.camera.width, 640u);
  EXPECT_EQ(s.camera.height, 360u);
  EXPECT_FLOAT_EQ(s.camera.vertical_fov_deg, 30.0f);
}

TEST_F(SceneLoader, WithoutACameraTheSceneIsFramed) {
  const fs::path p = write("scene.json", R"({"materials": {"lamp": {"emission": 1}},
    "meshes": [{"type": "box", "min": [0, 0, 0], "max": [1, 1, 1], "material": "lamp"}]})");
  const Scene s = icvk::load_scene(p);
  for (const glm::vec3& v : s.positions) EXPECT_TRUE(in_view(s.camera, v));
  EXPECT_EQ(s.camera.width, 512u);
}

// --- errors: files and JSON syntax -----------------------------------------------------------------

TEST_F(SceneLoader, MissingFileIsAnError) {
  const fs::path p = dir_ / "nope.json";
  EXPECT_EQ(error_of(p), p.string() + ": cannot open (no such file)");
  EXPECT_EQ(error_of(dir_ / "model.gltf"), (dir_ / "model.gltf").string() + ": cannot open (no such file)");
  EXPECT_EQ(error_of(dir_ / "model.fbx"), (dir_ / "model.fbx").string() +
                                              ": unsupported scene file type '.fbx' (expected .json, .obj, .gltf or .glb)");
}

TEST_F(SceneLoader, MalformedJsonGivesLineAndColumn) {
  const std::string e = error_of(write("scene.json", "{\n  \"camera\": {},\n}\n"));
  EXPECT_CONTAINS(e, at_scene("parse error at line 3, column 1: syntax error"));
  EXPECT_CONTAINS(error_of(write("scene.json", "{\"camera\": 1e999}")), at_scene("number overflow parsing '1e999'"));
  EXPECT_CONTAINS(error_of(write("scene.json", "")), at_scene("parse error at line 1, column 1"));
  EXPECT_EQ(error_of(write("scene.json", "[1, 2]")), at_scene("must be an object, got an array"));
  // JSON has no NaN or Infinity literals.
  EXPECT_CONTAINS(error_of(write("scene.json", "{\"sky\": {\"radiance\": NaN}}")), at_scene("parse error at line 1"));
}

TEST_F(SceneLoader, DuplicateKeysAreErrorsWithTheirPath) {
  SceneText t;
  t.camera = R"({"position": [0, 1, 3], "target": [0, 0, 0], "fov": 40, "fov": 50})";
  EXPECT_EQ(scene_error(t), at_scene("camera.fov: duplicate key"));
  t = SceneText();
  t.floor = R"({"type": "quad", "type": "box"})";
  EXPECT_EQ(scene_error(t), at_scene("meshes[0].type: duplicate key"));
  t = SceneText();
  t.extra = R"(, "sky": {"radiance": 1}, "sky": {"radiance": 2})";
  EXPECT_EQ(scene_error(t), at_scene("sky: duplicate key"));
}

// --- errors: keys, types, lengths, ranges ----------------------------------------------------------

TEST_F(SceneLoader, UnknownKeysNameTheirPath) {
  SceneText t;
  t.materials = R"({"white": {"albdo": 0.8}, "lamp": {"emission": 5}})";
  EXPECT_EQ(scene_error(t), at_scene("materials.white.albdo: unknown key (expected one of: type, albedo, emission)"));
  t = SceneText();
  t.extra = R"(, "camrea": {})";
  EXPECT_CONTAINS(scene_error(t), at_scene("camrea: unknown key (expected one of: description, camera,"));
  t = SceneText();
  t.lamp = R"({"type": "quad", "corners": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], "inward": true})";
  EXPECT_CONTAINS(scene_error(t), at_scene("meshes[1].inward: unknown key"));
  t = SceneText();
  t.floor = R"({"file": "x.obj", "transform": {"translate": [0, 0, 0], "shear": 1}})";
  EXPECT_CONTAINS(scene_error(t), at_scene("meshes[0].transform.shear: unknown key"));
}

TEST_F(SceneLoader, WrongTypesAndLengthsAreErrors) {
  SceneText t;
  t.camera = R"({"position": [0, 1, 3], "target": [0, 0, 0], "fov": "wide"})";
  EXPECT_EQ(scene_error(t), at_scene("camera.fov: must be a number, got a string"));
  t.camera = R"({"position": [0, 1], "target": [0, 0, 0]})";
  EXPECT_EQ(scene_error(t), at_scene("camera.position: must have 3 elements, got 2"));
  t.camera = R"({"position": [0, "1", 3], "target": [0, 0, 0]})";
  EXPECT_EQ(scene_error(t), at_scene("camera.position[1]: must be a number, got a string"));
  t.camera = R"({"position": [0, 1, 3], "target": [0, 0, 0], "resolution": [640.5, 480]})";
  EXPECT_EQ(scene_error(t), at_scene("camera.resolution[0]: must be an integer, got 640.5"));
  t.camera = R"({"position": [0, 1, 3]})";
  EXPECT_EQ(scene_error(t), at_scene("camera: missing required key 'target' (or 'direction')"));
  t.camera = R"({"position": [0, 1, 3], "target": [0, 0, 0], "direction": [0, 0, -1]})";
  EXPECT_EQ(scene_error(t), at_scene("camera: give 'target' or 'direction', not both"));
  t = SceneText();
  t.materials = R"({"white": {"albedo": [0.8, 0.8]}, "lamp": {"emission": 5}})";
  EXPECT_EQ(scene_error(t), at_scene("materials.white.albedo: must have 3 elements, got 2"));
  t.materials = R"({"white": {"albedo": "white"}, "lamp": {"emission": 5}})";
  EXPECT_EQ(scene_error(t), at_scene("materials.white.albedo: must be a number or [r, g, b], got a string"));
  t.materials = R"([])";
  EXPECT_EQ(scene_error(t), at_scene("materials: must be an object, got an array"));
  t = SceneText();
  t.lamp = R"({"type": "sphere"})";
  EXPECT_EQ(scene_error(t), at_scene("meshes[1].type: must be \"obj\", \"quad\", \"box\" or \"gltf\", got \"sphere\""));
  t.lamp = R"({"type": "quad", "corners": [[0, 0, 0], [1, 0, 0], [1, 1, 0]]})";
  EXPECT_EQ(scene_error(t), at_scene("meshes[1].corners: must have 4 elements, got 3"));
  t.lamp = R"({"type": "box", "min": [0, 0, 0], "max": [1, 0, 1]})";
  EXPECT_EQ(scene_error(t), at_scene("meshes[1].max: must exceed 'min' in every axis"));
  t.lamp = R"({"type": "quad", "corners": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], "flip": 1})";
  EXPECT_EQ(scene_error(t), at_scene("meshes[1].flip: must be true or false, got a number"));
  t.lamp = R"(7)";
  EXPECT_EQ(scene_error(t), at_scene("meshes[1]: must be an object, got a number"));
  EXPECT_EQ(error_of(write("scene.json", R"({"description": 3, "meshes": []})")),
            at_scene("description: must be a string, got a number"));
  EXPECT_EQ(error_of(write("scene.json", R"({"camera": {"position": [0, 0, 1], "target": [0, 0, 0]}})")),
            at_scene("missing required key 'meshes'"));
}

TEST_F(SceneLoader, OutOfRangeValuesAreErrors) {
  const std::map<std::string, std::string> cases = {
      {R"("camera": {"position": [0, 1, 3], "target": [0, 0, 0], "fov": 200})", "camera.fov: must be in (0, 180), got 200"},
      {R"("camera": {"position": [0, 1, 3], "target": [0, 0, 0], "fov": 0})", "camera.fov: must be in (0, 180), got 0"},
      {R"("camera": {"position": [0, 1, 3], "target": [0, 0, 0], "resolution": [0, 5]})",
       "camera.resolution[0]: must be in [1, 16384], got 0"},
      {R"("camera": {"position": [0, 1, 3], "target": [0, 0, 0], "resolution": [5, 16385]})",
       "camera.resolution[1]: must be in [1, 16384], got 16385"},
      {R"("camera": {"position": [0, 1, 3], "target": [0, 0, 0], "resolution": [-5, 5]})",
       "camera.resolution[0]: must be in [1, 16384], got -5"},
      {R"("camera": {"position": [0, 1, 3], "target": [0, 0, 0], "resolution": [16384, 8192]})",
       "camera.resolution: has 134217728 pixels, at most 67108864"},
      {R"("camera": {"position": [0, 1, 3], "target": [0, 1, 3]})", "camera.target: must differ from camera.position"},
      {R"("camera": {"position": [0, 1, 3], "direction": [0, -2, 0], "up": [0, 1, 0]})",
       "camera.up: is parallel to the view direction"},
      {R"("camera": {"position": [0, 1, 3], "direction": [0, -1, 0]})",
       "camera: the default up (0, 1, 0) is parallel to the view direction; give 'up'"},
      {R"("camera": {"position": [0, 1, 3], "direction": [0, 0, 0]})", "camera.direction: must not be zero"},
      {R"("materials": {"white": {"albedo": 1.5}, "lamp": {"emission": 5}})", "materials.white.albedo: must be in [0, 1], got 1.5"},
      {R"("materials": {"white": {"albedo": [0.5, 2, 0.5]}, "lamp": {"emission": 5}})",
       "materials.white.albedo[1]: must be in [0, 1], got 2"},
      {R"("materials": {"white": {"albedo": 0.5}, "lamp": {"emission": -1}})", "materials.lamp.emission: must be >= 0, got -1"},
      {R"("materials": {"white": {"albedo": 0.5}, "lamp": {"emission": 1e300}})",
       "materials.lamp.emission: must be within float range, got 1e+300"},
      {R"("sky": {"radiance": [1, -0.5, 1]})", "sky.radiance[1]: must be >= 0, got -0.5"},
      {R"("render": {"spp": 0})", "render.spp: must be in [1, 1000000], got 0"},
      {R"("render": {"spp": 1000001})", "render.spp: must be in [1, 1000000], got 1000001"},
      {R"("render": {"max_depth": 0})", "render.max_depth: must be in [1, 64], got 0"},
      {R"("render": {"max_depth": 65})", "render.max_depth: must be in [1, 64], got 65"},
      {R"("render": {"seed": 4294967296})", "render.seed: must be in [0, 4294967295], got 4294967296"},
      {R"("render": {"spp": 18446744073709551615})", "render.spp: must be in [1, 1000000], got 18446744073709551615"},
  };
  for (const auto& [member, message] : cases) {
    SceneText t;
    // Replace the section the case is about; "camera" and "materials" are members of SceneText.
    if (member.rfind("\"camera\"", 0) == 0) {
      t.camera = member.substr(member.find(':') + 2);
    } else if (member.rfind("\"materials\"", 0) == 0) {
      t.materials = member.substr(member.find(':') + 2);
    } else {
      t.extra = ", " + member;
    }
    EXPECT_EQ(scene_error(t), at_scene(message)) << member;
  }
}

TEST_F(SceneLoader, TransformErrors) {
  const std::map<std::string, std::string> cases = {
      {R"({"scale": 0})", "meshes[2].transform.scale: must not be zero in any axis"},
      {R"({"scale": [1, 0, 1]})", "meshes[2].transform.scale: must not be zero in any axis"},
      {R"({"rotate": {"axis": [0, 0, 0], "degrees": 10}})", "meshes[2].transform.rotate.axis: must not be zero"},
      {R"({"rotate": {"axis": [0, 0, 1]}})", "meshes[2].transform.rotate: missing required key 'degrees'"},
      {R"({"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]})",
       "meshes[2].transform.matrix[3]: must be [0, 0, 0, 1] (affine only)"},
      {R"({"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [1, 1, 0, 0], [0, 0, 0, 1]]})", "meshes[2].transform.matrix: is singular"},
      {R"({"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]})", "meshes[2].transform.matrix: must have 4 elements, got 3"},
      {R"({"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], "scale": 2})",
       "meshes[2].transform: 'matrix' cannot be combined with 'translate', 'rotate' or 'scale'"},
  };
  for (const auto& [transform, message] : cases) {
    SceneText t;
    t.extra_meshes = R"(, {"type": "quad", "corners": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], "transform": )" + transform + "}";
    EXPECT_EQ(scene_error(t), at_scene(message)) << transform;
  }
  // A transform that overflows float: the vertex is named.
  write("far.obj", "v 1e30 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n");
  SceneText t;
  t.extra_meshes = R"(, {"file": "far.obj", "material": "white", "transform": {"scale": 1e10}})";
  EXPECT_CONTAINS(scene_error(t), at_scene("meshes[2].file: vertex ("));
  EXPECT_CONTAINS(scene_error(t), "is not finite after the transform");
}

TEST_F(SceneLoader, ReservedMaterialKeysAreNotSupportedYet) {
  SceneText t;
  t.materials = R"({"white": {"medium": {}}, "lamp": {"emission": 5}})";
  EXPECT_EQ(scene_error(t), at_scene("materials.white.medium: not supported yet (reserved for a later issue)"));
}

TEST_F(SceneLoader, MediaLoadWithTheirBoundsAndJoinTheFeaturesAndTheHash) {
  SceneText t;
  const Scene plain = icvk::load_scene(write_scene(t));
  t.extra = R"(, "media": [{"name": "fog", "sigma_s": [0.1, 0.2, 0.3], "sigma_a": 0.05, "g": -0.4,
                            "box": {"min": [-1, 0, -1], "max": [1, 2, 1]}},
                           {"sigma_a": 1, "box": {"min": [1, 0, -1], "max": [2, 1, 1]}}])";
  const Scene s = icvk::load_scene(write_scene(t));
  ASSERT_EQ(s.media.size(), 2u);
  EXPECT_EQ(s.media[0].name, "fog");
  EXPECT_TRUE(near(s.media[0].sigma_s, {0.1f, 0.2f, 0.3f}));
  EXPECT_TRUE(near(s.media[0].sigma_a, glm::vec3(0.05f)));
  EXPECT_FLOAT_EQ(s.media[0].g, -0.4f);
  EXPECT_EQ(s.media[0].bounds, icvk::MediumBounds::box);
  EXPECT_TRUE(near(s.media[0].box_max, {1, 2, 1}));
  EXPECT_EQ(s.media[1].name, "media[1]");  // boxes that only touch do not overlap
  EXPECT_EQ(s.media[1].g, 0.0f);
  EXPECT_EQ(scene_features(s).media_count, 2u);
  EXPECT_EQ(scene_features(plain).media_count, 0u);
  EXPECT_NE(scene_content_hash(s), scene_content_hash(plain));
  // A medium without a box fills the scene; one that neither scatters nor absorbs is no feature.
  t.extra = R"(, "media": [{"sigma_s": 0}])";
  const Scene empty = icvk::load_scene(write_scene(t));
  EXPECT_EQ(empty.media.at(0).bounds, icvk::MediumBounds::everywhere);
  EXPECT_FALSE(scene_features(empty).has_media());
}

TEST_F(SceneLoader, BadMediaNameTheFieldAndTheProblem) {
  const auto media_error = [&](const std::string& media) {
    SceneText t;
    t.extra = ", \"media\": " + media;
    return scene_error(t);
  };
  EXPECT_EQ(media_error(R"([{"sigma_s": -0.1}])"), at_scene("media[0].sigma_s: must be >= 0, got -0.1"));
  EXPECT_EQ(media_error(R"([{"sigma_a": [0, 1e39, 0]}])"), at_scene("media[0].sigma_a[1]: must be within float range, got 1e+39"));
  EXPECT_EQ(media_error(R"([{"sigma_s": 1, "g": 1}])"), at_scene("media[0].g: must be in [-0.999, 0.999], got 1"));
  EXPECT_EQ(media_error(R"([{"sigma_s": 1, "g": -0.9999}])"), at_scene("media[0].g: must be in [-0.999, 0.999], got -0.9999"));
  EXPECT_EQ(media_error(R"([{"g": 0.5}])"), at_scene("media[0]: a medium needs 'sigma_s' or 'sigma_a' (1 / scene unit)"));
  EXPECT_EQ(media_error(R"([{"sigma_s": 1, "box": {"min": [0, 0, 0], "max": [1, 0, 1]}}])"),
            at_scene("media[0].box.max: must exceed 'min' in every axis"));
  EXPECT_EQ(media_error(R"([{"sigma_s": 1, "box": {"min": [0, 0, 0]}}])"), at_scene("media[0].box: missing required key 'max'"));
  EXPECT_CONTAINS(media_error(R"([{"sigma_s": 1, "colour": 1}])"), at_scene("media[0].colour: unknown key"));
  EXPECT_EQ(media_error(R"([{"sigma_s": 1, "box": {"min": [0, 0, 0], "max": [2, 2, 2]}},
                            {"sigma_s": 1, "box": {"min": [1, 1, 1], "max": [3, 3, 3]}}])"),
            at_scene("media[1]: overlaps 'media[0]' (media[0]); media must not overlap (a medium without a box fills "
                     "the whole scene)"));
  EXPECT_CONTAINS(media_error(R"([{"name": "air", "sigma_s": 1}, {"sigma_a": 1, "box": {"min": [0, 0, 0], "max": [1, 1, 1]}}])"),
                  at_scene("media[1]: overlaps 'air' (media[0])"));
  EXPECT_CONTAINS(media_error(R"([{"sigma_s": 1, "density": {"file": "cloud.vdb"}}])"),
                  at_scene("media[0].density.file: cannot open 'cloud.vdb' (resolved to "));
  EXPECT_EQ(media_error(R"([{"sigma_s": 1, "density": {"grid": "density"}}])"),
            at_scene("media[0].density: missing required key 'file'"));
  EXPECT_CONTAINS(media_error(R"([{"sigma_s": 1, "mesh": "ball.obj"}])"),
                  at_scene("media[0].mesh: not supported yet: media bounded by a mesh"));
  std::string nine = "[";
  for (int i = 0; i < 9; ++i)
    nine += (i ? ", " : "") + std::string(R"({"sigma_s": 1, "box": {"min": [)") + std::to_string(2 * i) +
            R"(, 0, 0], "max": [)" + std::to_string(2 * i + 1) + ", 1, 1]}}";
  EXPECT_EQ(media_error(nine + "]"), at_scene("media: has 9 media; at most 8 are supported"));
  EXPECT_EQ(media_error("{}"), at_scene("media: must be an array, got an object"));
}

const Material* find_material(const Scene& s, const std::string& name) {
  for (const Material& m : s.materials)
    if (m.name == name) return &m;
  return nullptr;
}

TEST_F(SceneLoader, MaterialTypesReadTheirParameters) {
  SceneText t;
  t.materials = R"({"white": {"type": "conductor", "f0": [0.9, 0.6, 0.3], "roughness": 0.2},
                    "lamp": {"emission": 5}})";
  Scene s = icvk::load_scene(write_scene(t));
  const Material* m = find_material(s, "white");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->type, MaterialType::conductor);
  EXPECT_EQ(m->specular, glm::vec3(0.9f, 0.6f, 0.3f));
  EXPECT_FLOAT_EQ(m->roughness, 0.2f);
  EXPECT_EQ(m->albedo, glm::vec3(0.0f));  // no Lambertian part
  EXPECT_TRUE(scene_features(s).has_lobe[uint32_t(MaterialType::conductor)]);

  t.materials = R"({"white": {"type": "plastic", "albedo": 0.5, "roughness": 0.4, "metallic": 0.25,
                    "specular": 0.5, "specular_color": [1, 2, 1]}, "lamp": {"emission": 5}})";
  s = icvk::load_scene(write_scene(t));
  m = find_material(s, "white");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->type, MaterialType::plastic);
  EXPECT_FLOAT_EQ(m->metallic, 0.25f);
  EXPECT_FLOAT_EQ(m->specular_weight, 0.5f);
  EXPECT_EQ(m->specular, glm::vec3(1.0f, 2.0f, 1.0f));

  t.materials = R"({"white": {"type": "phong", "albedo": 0.3, "specular": 0.6, "exponent": 50},
                    "lamp": {"emission": 5}})";
  s = icvk::load_scene(write_scene(t));
  m = find_material(s, "white");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->type, MaterialType::phong);
  EXPECT_FLOAT_EQ(m->exponent, 50.0f);
  EXPECT_EQ(m->specular, glm::vec3(0.6f));
}

TEST_F(SceneLoader, PlasticWithoutSpecularOrMetalIsDiffuse) {
  SceneText t;
  t.materials = R"({"white": {"type": "plastic", "albedo": 0.5, "specular": 0}, "lamp": {"emission": 5}})";
  const Scene s = icvk::load_scene(write_scene(t));
  EXPECT_EQ(effective_type(*find_material(s, "white")), MaterialType::diffuse);
  EXPECT_FALSE(scene_features(s).has_glossy());
}

TEST_F(SceneLoader, DiffuseSceneHashIsUnchangedByTheGlossyFields) {
  // A diffuse material's lobe fields are not hashed: cache files made before glossy materials
  // existed still match.
  SceneText t;
  Scene a = icvk::load_scene(write_scene(t));
  Scene b = a;
  for (Material& m : b.materials) m.roughness = 0.9f;
  EXPECT_EQ(scene_content_hash(a), scene_content_hash(b));
  for (Material& m : b.materials) m.type = MaterialType::conductor;
  EXPECT_NE(scene_content_hash(a), scene_content_hash(b));
}

TEST_F(SceneLoader, BadMaterialParametersAreNamed) {
  SceneText t;
  t.materials = R"({"white": {"type": "velvet"}, "lamp": {"emission": 5}})";
  EXPECT_EQ(scene_error(t),
            at_scene("materials.white.type: unknown material type 'velvet' (expected diffuse, conductor, plastic or phong)"));
  t.materials = R"({"white": {"type": "conductor", "albedo": 0.5}, "lamp": {"emission": 5}})";
  EXPECT_CONTAINS(scene_error(t), at_scene("materials.white.albedo: unknown key"));
  t.materials = R"({"white": {"type": "plastic", "roughness": 1.5}, "lamp": {"emission": 5}})";
  EXPECT_CONTAINS(scene_error(t), at_scene("materials.white.roughness: must be"));
  t.materials = R"({"white": {"type": "phong", "albedo": 0.6, "specular": 0.6}, "lamp": {"emission": 5}})";
  EXPECT_CONTAINS(scene_error(t), at_scene("materials.white: albedo + specular must be at most 1"));
  t.materials = R"({"white": {"glossy": {}}, "lamp": {"emission": 5}})";
  EXPECT_CONTAINS(scene_error(t), at_scene("materials.white.glossy: unknown key"));
}

// --- errors: meshes, materials, light ----------------------------------------------------------------

TEST_F(SceneLoader, MissingMeshFileNamesTheResolvedPath) {
  write("box.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  SceneText t;
  t.lamp = R"({"file": "boxx.obj"})";
  EXPECT_EQ(scene_error(t), at_scene("meshes[1].file: cannot open 'boxx.obj' (resolved to " + (dir_ / "boxx.obj").string() + ")"));
  t.lamp = R"({"file": "sub/../nope/box.obj"})";
  EXPECT_EQ(scene_error(t), at_scene("meshes[1].file: cannot open 'sub/../nope/box.obj' (resolved to " +
                                     (dir_ / "nope" / "box.obj").string() + ")"));
  t.lamp = R"({"type": "obj"})";
  EXPECT_EQ(scene_error(t), at_scene("meshes[1]: missing required key 'file'"));
}

TEST_F(SceneLoader, UnknownMaterialsAreErrors) {
  SceneText t;
  t.floor = R"({"type": "quad", "corners": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], "material": "whte"})";
  EXPECT_EQ(scene_error(t), at_scene("meshes[0].material: unknown material 'whte'"));
  write("u.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl paint\nf 1 2 3\n");
  t = SceneText();
  t.extra_meshes = R"(, {"file": "u.obj"})";
  EXPECT_EQ(scene_error(t), at_scene("meshes[2].file: " + (dir_ / "u.obj").string() +
                                     ": line 4: usemtl 'paint': no such material in its MTL files or the scene's \"materials\""));
  // With a material override the OBJ's own names do not matter.
  t.extra_meshes = R"(, {"file": "u.obj", "material": "white"})";
  EXPECT_NO_THROW(icvk::load_scene(write_scene(t)));
}

// A scene without light loads (it renders black: tests/gpu/hard_case_test.cpp), and its features
// say so; the same scene with a dim sky has one.
TEST_F(SceneLoader, NoLightLoadsWithNoLightFeatures) {
  SceneText t;
  t.materials = R"({"white": {"albedo": 0.8}, "lamp": {"emission": 0}})";
  icvk::Scene dark = icvk::load_scene(write_scene(t));
  icvk::SceneFeatures f = icvk::scene_features(dark);
  EXPECT_FALSE(f.has_sky || f.has_emissive_triangles);
  t.extra = R"(, "sky": {"radiance": 0})";
  f = icvk::scene_features(icvk::load_scene(write_scene(t)));
  EXPECT_FALSE(f.has_sky || f.has_emissive_triangles);
  t.extra = R"(, "sky": {"radiance": [0, 0, 0.01]})";
  EXPECT_TRUE(icvk::scene_features(icvk::load_scene(write_scene(t))).has_sky);
  const fs::path obj = write("dark.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const icvk::Scene bare = icvk::load_scene(obj);
  EXPECT_EQ(bare.triangle_count(), 1u);
  EXPECT_FALSE(icvk::scene_features(bare).has_emissive_triangles);
}

TEST_F(SceneLoader, ZeroTrianglesIsAnError) {
  EXPECT_EQ(error_of(write("scene.json", R"({"meshes": []})")), at_scene("no triangles"));
  const fs::path empty = write("empty.obj", "# nothing\nv 0 0 0\nv 1 0 0\n");
  EXPECT_EQ(error_of(empty), empty.string() + ": no triangles");
  const fs::path flat = write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 3 2 1\n");
  EXPECT_EQ(error_of(flat), flat.string() + ": no triangles (all 2 were degenerate)");
}

// --- errors: OBJ and MTL -----------------------------------------------------------------------------

TEST_F(SceneLoader, MalformedObjNamesFileAndLine) {
  const std::map<std::string, std::string> cases = {
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 9\n", "line 5: face refers to vertex 9 of 3"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "line 4: face refers to vertex -4 of 3"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "line 4: face corner '0': index 0 is invalid (OBJ indices start at 1)"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n", "line 4: face refers to normal 1 of 0"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/2 2/1 3/1\n", "line 5: face refers to texture coordinate 2 of 1"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "line 4: face has 2 corners, needs at least 3"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", "line 4: bad face corner 'x'"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/ 2 3\n", "line 4: bad face corner '1/'"},
      {"v 0 0 0\nhello world\n", "line 2: unknown statement 'hello'"},
      {"v 0 0 0\ncurv 0 1 1 2\n", "line 2: 'curv' is not supported"},
      {"v 0 x 0\n", "line 1: 'x' is not a number"},
      {"v 0 1.5.2 0\n", "line 1: '1.5.2' is not a number"},
      {"v 0 0\n", "line 1: 'v' needs x y z (optionally w, or r g b), got 2 numbers"},
      {"vn 0 0\n", "line 1: 'vn' needs x y z, got 2 numbers"},
      {"usemtl\n", "line 1: 'usemtl' needs a material name"},
  };
  for (const auto& [text, message] : cases) {
    const fs::path p = write("bad.obj", text);
    EXPECT_EQ(error_of(p), p.string() + ": " + message) << text;
  }
  // Inside a scene the message says which mesh, then the OBJ and line.
  SceneText t;
  write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  t.extra_meshes = R"(, {"file": "bad.obj"})";
  EXPECT_EQ(scene_error(t), at_scene("meshes[2].file: " + (dir_ / "bad.obj").string() + ": line 4: face refers to vertex 4 of 3"));
}

TEST_F(SceneLoader, NonFiniteVerticesAreErrors) {
  for (const char* bad : {"nan", "-nan", "inf", "-inf", "infinity", "1e39", "1e999"}) {
    const fs::path p = write("nan.obj", std::string("v 0 0 0\nv 1 ") + bad + " 0\nv 0 1 0\nf 1 2 3\n");
    const std::string e = error_of(p);
    EXPECT_CONTAINS(e, p.string() + ": line 2: '" + bad + "' is ");
    EXPECT_TRUE(e.find("not a finite number") != std::string::npos || e.find("out of range") != std::string::npos) << e;
  }
  const fs::path p = write("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan 0 1\nf 1//1 2//1 3//1\n");
  EXPECT_EQ(error_of(p), p.string() + ": line 4: 'nan' is not a finite number");
}

TEST_F(SceneLoader, ObjTolerancesThatAreNotErrors) {
  // Comments after data, CRLF line ends, tabs, '+' signs, w coordinates, vertex colours, groups,
  // smoothing groups, lines and points: all real-world OBJ.
  const fs::path p = write("ok.obj",
                           "# header\r\nmtllib ok.mtl\r\no thing\r\ng part\r\ns 1\r\n"
                           "v\t0 0 0 1\r\nv +1 0 0 # right\r\nv 0 1 0 0.5 0.5 0.5\r\nvt 0 0\r\nvt 1\r\n"
                           "l 1 2\r\np 3\r\nusemtl glow\r\nf 1/1 2/2 3/1\r\n");
  write("ok.mtl", "newmtl glow\nKa 1 1 1\nKd 0.5 0.5 0.5\nKe 2 2 2\nNs 10\nillum 2\nmap_Kd tex.png\n");
  const Scene s = icvk::load_scene(p);
  EXPECT_EQ(s.triangle_count(), 1u);
  EXPECT_EQ(s.positions[1], glm::vec3(1.0f, 0.0f, 0.0f));
  EXPECT_EQ(material_of(s, 0).name, "glow");
  EXPECT_EQ(material_of(s, 0).emission, glm::vec3(2.0f));
}

TEST_F(SceneLoader, MtlColoursAreReadStrictly) {
  // One value is grey (tinyobjloader alone would give (0.5, 0, 0)); CRLF and comments are fine.
  const fs::path p = write("c.obj", "mtllib c.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl glow\nf 1 2 3\n");
  write("c.mtl", "newmtl glow\r\nKd 0.5 # grey\r\nKe 2\r\n");
  const Scene s = icvk::load_scene(p);
  EXPECT_EQ(material_of(s, 0).albedo, glm::vec3(0.5f));
  EXPECT_EQ(material_of(s, 0).emission, glm::vec3(2.0f));
  // Numbers tinyobjloader would silently read as 0 are errors naming the MTL, its line and key.
  write("c.mtl", "newmtl glow\nKd 0.5 0.5 0.5\nKe 1 one 1\n");
  EXPECT_CONTAINS(error_of(p), "c.mtl: line 3: Ke: 'one' is not a finite number");
  write("c.mtl", "newmtl glow\nKd nan 0.5 0.5\nKe 1 1 1\n");
  EXPECT_CONTAINS(error_of(p), "c.mtl: line 2: Kd: 'nan' is not a finite number");
  write("c.mtl", "newmtl glow\nKd 0.5 0.5\nKe 1 1 1\n");
  EXPECT_CONTAINS(error_of(p), "c.mtl: line 2: Kd: needs 1 or 3 numbers");
}

TEST_F(SceneLoader, MissingMtlNamesTheObjAndTheMtl) {
  const fs::path p = write("m.obj", "v 0 0 0\nmtllib missing.mtl\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(error_of(p), p.string() + ": line 2: cannot open material library 'missing.mtl' (resolved to " +
                             (dir_ / "missing.mtl").string() + ")");
  SceneText t;
  t.extra_meshes = R"(, {"file": "m.obj"})";
  EXPECT_EQ(scene_error(t), at_scene("meshes[2].file: " + p.string() + ": line 2: cannot open material library 'missing.mtl' (resolved to " +
                                     (dir_ / "missing.mtl").string() + ")"));
  // A name with spaces is taken whole when such a file exists.
  write("my model.mtl", "newmtl glow\nKe 1 1 1\n");
  const fs::path spaced = write("s.obj", "mtllib my model.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl glow\nf 1 2 3\n");
  EXPECT_EQ(material_of(icvk::load_scene(spaced), 0).emission, glm::vec3(1.0f));
}

TEST_F(SceneLoader, MtlValuesOutOfRangeNameTheMtl) {
  write("hot.mtl", "newmtl hot\nKd 1.5 0.5 0.5\nKe 1 1 1\n");
  const fs::path p = write("hot.obj", "mtllib hot.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl hot\nf 1 2 3\n");
  EXPECT_EQ(error_of(p), (dir_ / "hot.mtl").string() + ": material 'hot': Kd must be in [0, 1], got (1.5, 0.5, 0.5)");
  // The scene can fix it.
  SceneText t;
  t.materials = R"({"white": {"albedo": 0.8}, "lamp": {"emission": 5}, "hot": {"albedo": 0.5}})";
  t.extra_meshes = R"(, {"file": "hot.obj"})";
  EXPECT_EQ(material_of(icvk::load_scene(write_scene(t)), 4).albedo, glm::vec3(0.5f));
  write("neg.mtl", "newmtl neg\nKd 0.5 0.5 0.5\nKe -1 0 0\n");
  const fs::path n = write("neg.obj", "mtllib neg.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl neg\nf 1 2 3\n");
  EXPECT_EQ(error_of(n), (dir_ / "neg.mtl").string() + ": material 'neg': Ke must be >= 0 and finite, got (-1, 0, 0)");
}

TEST_F(SceneLoader, OneNameMeansOneMaterialAcrossObjFiles) {
  write("a.mtl", "newmtl paint\nKd 0.2 0.2 0.2\n");
  write("b.mtl", "newmtl paint\nKd 0.7 0.7 0.7\n");
  write("a.obj", "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl paint\nf 1 2 3\n");
  write("b.obj", "mtllib b.mtl\nv 0 0 1\nv 1 0 1\nv 0 1 1\nusemtl paint\nf 1 2 3\n");
  SceneText t;
  t.extra_meshes = R"(, {"file": "a.obj"}, {"file": "b.obj"})";
  EXPECT_CONTAINS(scene_error(t), at_scene("meshes[3].file: " + (dir_ / "b.mtl").string() + ": material 'paint' differs from the one in " +
                                           at_scene("meshes[2].file: ") + (dir_ / "a.mtl").string()));
  t.materials = R"({"white": {"albedo": 0.8}, "lamp": {"emission": 5}, "paint": {"albedo": 0.4}})";
  const Scene s = icvk::load_scene(write_scene(t));
  EXPECT_EQ(material_of(s, 4).albedo, glm::vec3(0.4f));
  EXPECT_EQ(s.material_ids[4], s.material_ids[5]);
}

}  // namespace
