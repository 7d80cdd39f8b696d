// Buffers, texel buffers, storage images and specialization constants, through one small kernel.
#include <gtest/gtest.h>

#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "shared/rng.h"
#include "support/gpu_env.h"
#include "support/unit_dispatch.h"
#include "vk/buffer.h"
#include "vk/check.h"
#include "vk/commands.h"
#include "vk/image.h"

namespace icvk::test {
namespace {
using namespace icvk::gpu;

using Resources = GpuTest;

TEST_F(Resources, UploadDownloadRoundTripsForEveryMemoryUse) {
  std::vector<uint32_t> data(1000);
  std::iota(data.begin(), data.end(), 17u);
  for (vk::MemoryUse use : {vk::MemoryUse::DeviceLocal, vk::MemoryUse::Upload, vk::MemoryUse::Readback}) {
    vk::Buffer b(ctx(), 4096 + 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, use, "round trip");
    b.upload<uint32_t>(ctx(), data, 64);
    EXPECT_EQ(b.download<uint32_t>(ctx(), data.size(), 64), data);
  }
}

// The device-memory limit (ICVK_DEVICE_MEMORY_LIMIT_MB): every allocation is counted while it lives,
// and one that would pass the limit is refused with its name, its size and what is in use.
TEST_F(Resources, DeviceMemoryLimitRefusesWhatWouldNotFitAndCountsFrees) {
  const uint64_t base = ctx().device_memory_in_use();
  ctx().set_device_memory_limit(base + (3u << 20));
  {
    vk::Buffer fits(ctx(), 2u << 20, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "fits");
    EXPECT_GE(ctx().device_memory_in_use(), base + (2u << 20));
    try {
      vk::Buffer too_big(ctx(), 2u << 20, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "too big");
      ADD_FAILURE() << "a buffer past the limit was allocated";
    } catch (const vk::VulkanError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("buffer 'too big' (2 MiB, with"), std::string::npos) << m;
      EXPECT_NE(m.find("MiB limit ICVK_DEVICE_MEMORY_LIMIT_MB sets"), std::string::npos) << m;
    }
  }
  EXPECT_EQ(ctx().device_memory_in_use(), base) << "freed memory was not given back";
  // What was freed fits again.
  { vk::Buffer again(ctx(), 2u << 20, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "again"); }
  ctx().set_device_memory_limit(0);
}

// The staging path discrete GPUs take (lavapipe's only memory type is mappable, so force it).
TEST_F(Resources, StagedUploadsAndDownloadsRoundTrip) {
  ctx().set_force_staging(true);
  std::vector<uint32_t> data(5000);
  std::iota(data.begin(), data.end(), 3u);
  vk::Buffer b(ctx(), data.size() * 4 + 128, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "staged");
  ctx().set_force_staging(false);
  ASSERT_FALSE(b.mapped());
  b.upload<uint32_t>(ctx(), data, 128);
  EXPECT_EQ(b.download<uint32_t>(ctx(), data.size(), 128), data);
  // And a kernel reads what the staging copy wrote: the RNG probe hashes the staged keys.
  std::vector<uvec4> keys(64);
  for (uint32_t i = 0; i < keys.size(); ++i) keys[i] = uvec4(i, 1u, 2u, 3u);
  ctx().set_force_staging(true);
  std::vector<uvec4> out = unit_dispatch<uvec4, uvec4>("tests/rng_probe", keys, 64, 128);
  ctx().set_force_staging(false);
  for (uint32_t i = 0; i < keys.size(); ++i) EXPECT_EQ(out[2 * i], rng_hash(i, 1u, 2u, 3u));
}

TEST_F(Resources, OutOfRangeCopiesAndEmptyBuffersAreClearErrors) {
  vk::Buffer b(ctx(), 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "small");
  std::vector<uint32_t> big(32);
  try {
    b.upload<uint32_t>(ctx(), big);
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("'small'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(vk::Buffer(ctx(), 0, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "empty"), std::invalid_argument);
  EXPECT_THROW(vk::TexelBuffer(ctx(), VK_FORMAT_R32G32B32A32_UINT, VkDeviceSize(ctx().info().max_texel_buffer_elements) + 1, "huge"),
               std::runtime_error);
  EXPECT_THROW(vk::StorageImage(ctx(), 0, 16, VK_FORMAT_R32G32B32A32_SFLOAT, "flat"), std::invalid_argument);
}

// Texel fetches, storage-buffer writes, image stores and the specialization constant k_scale.
TEST_F(Resources, TexelBufferImageAndSpecConstant) {
  const uint32_t count = 300, width = 16, height = (count + width - 1) / width;
  vk::TexelBuffer texels(ctx(), VK_FORMAT_R32G32B32A32_UINT, count, "texels");
  std::vector<uvec4> in(count);
  for (uint32_t i = 0; i < count; ++i) in[i] = uvec4(i, 2 * i, 3 * i + 1, 0xFFFFu - i);
  texels.buffer().upload<uvec4>(ctx(), in);
  vk::StorageImage image(ctx(), width, height, VK_FORMAT_R32G32B32A32_SFLOAT, "target");

  for (uint32_t scale : {1u, 3u}) {
    vk::PipelineDesc desc;
    desc.shader = &test_shader("tests/resource_probe");
    desc.bindings = {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE};
    desc.push_constant_size = sizeof(UnitDispatchParams);
    desc.constants = {{1, scale}};
    const vk::ComputePipeline& pipeline = pipelines().get(desc);

    vk::Buffer out(ctx(), count * sizeof(uvec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "values");
    UnitDispatchParams p{};
    p.count = count;
    vk::CommandBatch batch(ctx(), "resource probe");
    batch.begin_pass("resource probe");
    batch.dispatch(pipeline, {vk::Binding::texel(texels), vk::Binding::storage(out), vk::Binding::storage_image(image)}, p,
                   batch.groups_for(pipeline, count));
    batch.end_pass();
    batch.submit_and_wait();

    std::vector<uvec4> values = out.download<uvec4>(ctx(), count);
    for (uint32_t i = 0; i < count; ++i) ASSERT_EQ(values[i], in[i] * scale) << "texel " << i << ", scale " << scale;
    std::vector<uint8_t> bytes = image.download(ctx());
    ASSERT_EQ(bytes.size(), size_t(width) * height * 16);
    for (uint32_t i = 0; i < count; ++i) {
      vec4 px;
      std::memcpy(&px, bytes.data() + 16 * i, 16);
      ASSERT_EQ(px, vec4(float(i), float(scale), 0.0f, 1.0f)) << "pixel " << i;
    }
  }
}

TEST_F(Resources, MismatchedDispatchesAreRejectedBeforeTheGpuSeesThem) {
  vk::PipelineDesc desc;
  desc.shader = &test_shader("tests/rng_probe");
  desc.bindings = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
  desc.push_constant_size = sizeof(UnitDispatchParams);
  const vk::ComputePipeline& pipeline = pipelines().get(desc);
  vk::Buffer a(ctx(), 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "a");
  vk::TexelBuffer t(ctx(), VK_FORMAT_R32G32B32A32_UINT, 4, "t");
  UnitDispatchParams p{};
  vk::CommandBatch batch(ctx(), "mismatch");
  EXPECT_THROW(batch.dispatch(pipeline, {vk::Binding::storage(a)}, p, 1), std::invalid_argument);  // too few
  EXPECT_THROW(batch.dispatch(pipeline, {vk::Binding::storage(a), vk::Binding::texel(t)}, p, 1), std::invalid_argument);
  uint32_t small_push = 0;
  EXPECT_THROW(batch.dispatch(pipeline, {vk::Binding::storage(a), vk::Binding::storage(a)}, small_push, 1), std::invalid_argument);
}

}  // namespace
}  // namespace icvk::test
