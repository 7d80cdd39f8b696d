// Pipelines are created once per (shader, constants) and the driver's pipeline cache survives
// the process in the user's cache directory. (On lavapipe that cache holds only a header: Mesa's
// own disk cache, MESA_SHADER_CACHE_DIR, is what makes later processes fast.)
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include <unistd.h>

#include "support/gpu_env.h"
#include "support/unit_dispatch.h"
#include "vk/buffer.h"
#include "vk/commands.h"

namespace icvk::test {
namespace {
using namespace icvk::gpu;

vk::PipelineDesc unit_desc(const char* shader, uint32_t local_size = ICVK_DEFAULT_LOCAL_SIZE_X) {
  vk::PipelineDesc d;
  d.shader = &test_shader(shader);
  d.bindings = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
  d.push_constant_size = sizeof(UnitDispatchParams);
  d.local_size_x = local_size;
  return d;
}

// Tests that save, damage and reload cache files use a directory of their own: other test
// processes save into the shared one concurrently.
std::filesystem::path private_cache_dir() {
  std::filesystem::path d = std::filesystem::temp_directory_path() / ("icvk-cache-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

using PipelineCache = GpuTest;

TEST_F(PipelineCache, SameKeySamePipelineOtherConstantsOtherPipeline) {
  const vk::ComputePipeline& a = pipelines().get(unit_desc("tests/spin"));
  const vk::ComputePipeline& b = pipelines().get(unit_desc("tests/spin"));
  const vk::ComputePipeline& c = pipelines().get(unit_desc("tests/spin", 32));
  EXPECT_EQ(&a, &b);
  EXPECT_NE(&a, &c);
  EXPECT_EQ(c.local_size_x(), 32u);
  EXPECT_GE(pipelines().reused(), 1u);
}

TEST_F(PipelineCache, InvalidDescriptionsAreRejected) {
  vk::PipelineDesc d = unit_desc("tests/spin");
  d.constants = {{ICVK_SPEC_LOCAL_SIZE_X, 8}};
  EXPECT_THROW(pipelines().get(d), std::invalid_argument);
  EXPECT_THROW(pipelines().get(unit_desc("tests/spin", 0)), std::invalid_argument);
  d = unit_desc("tests/spin");
  d.push_constant_size = 4096;
  EXPECT_THROW(pipelines().get(d), std::invalid_argument);
}

TEST_F(PipelineCache, SavedAndReloadedFromTheCacheDirectory) {
  EXPECT_FALSE(pipelines().cache_file().empty()) << "no user cache directory (ICVK_CACHE_DIR, XDG_CACHE_HOME, HOME)";
  const std::filesystem::path dir = private_cache_dir();
  {
    vk::PipelineLibrary first(ctx(), dir);
    first.get(unit_desc("tests/frame_probe"));
    ASSERT_TRUE(first.save());
    ASSERT_TRUE(std::filesystem::exists(first.cache_file()));
    EXPECT_EQ(first.cache_file().parent_path(), dir);
  }
  vk::PipelineLibrary second(ctx(), dir);
  EXPECT_TRUE(second.loaded_from_disk());
  std::filesystem::remove_all(dir);
}

// A cache file is used only when intact: garbage, a flipped byte anywhere, or a truncated file
// are all ignored (the driver never sees them) and a fresh cache is written back.
TEST_F(PipelineCache, DamagedCacheFilesAreIgnored) {
  const std::filesystem::path dir = private_cache_dir();
  std::filesystem::path f;
  {
    vk::PipelineLibrary lib(ctx(), dir);
    lib.get(unit_desc("tests/frame_probe"));
    ASSERT_TRUE(lib.save());
    f = lib.cache_file();
  }
  std::vector<char> good;
  {
    std::ifstream in(f, std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(good.size(), 48u);
  {
    vk::PipelineLibrary intact(ctx(), dir);
    EXPECT_TRUE(intact.loaded_from_disk());
  }
  auto write = [&](const std::vector<char>& bytes) {
    std::ofstream out(f, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  };
  std::vector<std::vector<char>> damaged;
  damaged.push_back(std::vector<char>(good.size(), 'x'));                   // garbage
  damaged.push_back(good);
  damaged.back()[good.size() / 2] ^= 0x40;                                // one flipped byte
  damaged.push_back(std::vector<char>(good.begin(), good.end() - 5));       // truncated
  damaged.push_back(std::vector<char>(good.begin(), good.begin() + 32));    // header only
  for (size_t i = 0; i < damaged.size(); ++i) {
    write(damaged[i]);
    vk::PipelineLibrary lib(ctx(), dir);
    EXPECT_FALSE(lib.loaded_from_disk()) << "damaged file " << i;
    EXPECT_NO_THROW(lib.get(unit_desc("tests/frame_probe")));
    lib.save();  // puts a valid file back: every damaged case starts from garbage written above
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace icvk::test
