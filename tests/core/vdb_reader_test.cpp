// Heterogeneous media from OpenVDB files (src/scene/vdb_reader.cpp, media_reader.cpp): the grid is
// read densely over its active voxels, placed by its transform or by the medium's box, and every
// bad file or grid is an error naming the scene, the field and the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include <openvdb/openvdb.h>

#include "scene/scene_loader.h"

namespace icvk {
namespace {

namespace fs = std::filesystem;

class VdbReader : public ::testing::Test {
 protected:
  void SetUp() override {
    openvdb::initialize();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("icvk_vdb_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A 4 x 3 x 2 block of voxels from index (2, 5, -1), value 0.5 + x / 10, voxel size 0.25.
  static openvdb::FloatGrid::Ptr block(const std::string& name) {
    openvdb::FloatGrid::Ptr g = openvdb::FloatGrid::create(0.0f);
    g->setName(name);
    g->setTransform(openvdb::math::Transform::createLinearTransform(0.25));
    openvdb::FloatGrid::Accessor a = g->getAccessor();
    for (int z = -1; z < 1; ++z)
      for (int y = 5; y < 8; ++y)
        for (int x = 2; x < 6; ++x) a.setValue(openvdb::Coord(x, y, z), 0.5f + 0.1f * float(x));
    return g;
  }
  void write_vdb(const std::string& file, openvdb::GridPtrVec grids) const {
    openvdb::io::File f((dir_ / file).string());
    f.write(grids);
    f.close();
  }
  fs::path scene(const std::string& medium) const {
    const fs::path p = dir_ / "scene.json";
    std::ofstream(p, std::ios::binary) << R"({"camera": {"position": [0, 1, 3], "target": [0, 0, 0]},
      "materials": {"lamp": {"emission": 5}},
      "meshes": [{"type": "quad", "corners": [[-1, 2, -1], [1, 2, -1], [1, 2, 1], [-1, 2, 1]], "material": "lamp"}],
      "media": [)" + medium + "]}";
    return p;
  }
  std::string error_of(const std::string& medium) const {
    try {
      load_scene(scene(medium));
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << medium << " loaded";
    return {};
  }
  std::string at(const std::string& rest) const { return (dir_ / "scene.json").string() + ": media[0].density.file: " + rest; }

  fs::path dir_;
};

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "in: " << (text) << "\nmissing: " << (part)

TEST_F(VdbReader, ReadsTheActiveBlockDenselyWhereItsTransformPutsIt) {
  write_vdb("block.vdb", {block("density")});
  const Scene s = load_scene(scene(R"({"sigma_s": 2, "density": {"file": "block.vdb", "scale": 2}})"));
  ASSERT_EQ(s.media.size(), 1u);
  const Medium& m = s.media[0];
  ASSERT_TRUE(m.heterogeneous());
  EXPECT_EQ(m.density.dims, glm::uvec3(4, 3, 2));
  EXPECT_EQ(m.density.source, "block.vdb#density");
  ASSERT_EQ(m.density.values.size(), 24u);
  EXPECT_FLOAT_EQ(m.density.values[0], 2.0f * 0.7f);  // voxel (2, 5, -1), times scale
  EXPECT_FLOAT_EQ(m.density.values[3], 2.0f * 1.0f);  // x fastest
  EXPECT_FLOAT_EQ(m.density.max_value, 2.0f);
  EXPECT_EQ(m.bounds, MediumBounds::box);
  // Voxel centres at index * 0.25; a voxel covers +- half a voxel.
  EXPECT_FLOAT_EQ(m.box_min.x, 0.25f * 1.5f);
  EXPECT_FLOAT_EQ(m.box_max.y, 0.25f * 7.5f);
  EXPECT_FLOAT_EQ(m.box_min.z, 0.25f * -1.5f);
  EXPECT_EQ(scene_features(s).media_grid_count, 1u);
  // A box places the grid instead.
  const Scene placed = load_scene(scene(R"({"sigma_s": 2, "density": {"file": "block.vdb"}, "box": {"min": [0, 0, 0], "max": [4, 3, 2]}})"));
  EXPECT_EQ(placed.media[0].box_max, glm::vec3(4, 3, 2));
}

TEST_F(VdbReader, BadFilesAndGridsAreNamed) {
  write_vdb("block.vdb", {block("smoke"), block("heat")});
  EXPECT_EQ(error_of(R"({"sigma_s": 1, "density": {"file": "block.vdb"}})"),
            at("block.vdb: no grid named 'density' (grids: heat, smoke)"));
  openvdb::Vec3SGrid::Ptr vec = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
  vec->setName("density");
  vec->getAccessor().setValue(openvdb::Coord(0, 0, 0), openvdb::Vec3s(1.0f));
  write_vdb("vec.vdb", {vec});
  EXPECT_EQ(error_of(R"({"sigma_s": 1, "density": {"file": "vec.vdb"}})"),
            at("vec.vdb: grid 'density' holds vec3s values; a density grid holds float"));
  write_vdb("empty.vdb", {openvdb::FloatGrid::create(0.0f)});
  EXPECT_CONTAINS(error_of(R"({"sigma_s": 1, "density": {"file": "empty.vdb", "grid": ""}})"), "has no active voxels");
  openvdb::FloatGrid::Ptr negative = block("density");
  negative->getAccessor().setValue(openvdb::Coord(3, 6, 0), -0.5f);
  write_vdb("negative.vdb", {negative});
  EXPECT_CONTAINS(error_of(R"({"sigma_s": 1, "density": {"file": "negative.vdb"}})"),
                  at("negative.vdb: grid 'density' voxel (3, 6, 0) has density -0.500000"));
  openvdb::FloatGrid::Ptr turned = block("density");
  openvdb::math::Transform::Ptr xf = openvdb::math::Transform::createLinearTransform(0.25);
  xf->postRotate(0.3, openvdb::math::Y_AXIS);
  turned->setTransform(xf);
  write_vdb("turned.vdb", {turned});
  EXPECT_EQ(error_of(R"({"sigma_s": 1, "density": {"file": "turned.vdb"}})"),
            at("turned.vdb: grid 'density' has a rotated or sheared transform; icvk reads axis-aligned grids only"));
  std::ofstream(dir_ / "text.vdb") << "not a vdb\n";
  EXPECT_CONTAINS(error_of(R"({"sigma_s": 1, "density": {"file": "text.vdb"}})"), at("text.vdb: not a readable OpenVDB file ("));
  EXPECT_CONTAINS(error_of(R"({"sigma_s": 1, "density": {"file": "none.vdb"}})"), at("cannot open 'none.vdb' (resolved to "));
  EXPECT_CONTAINS(error_of(R"({"sigma_s": 1, "density": {"file": "block.vdb", "grid": "heat", "scale": 0}})"),
                  "media[0].density.scale: must be in (0, 1e+12], got 0");
}

}  // namespace
}  // namespace icvk
