// The Vulkan context: device selection, error reporting, and the validation counter that every
// GPU test relies on.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "support/gpu_env.h"
#include "vk/buffer.h"
#include "vk/check.h"

namespace icvk::test {
namespace {

vk::DeviceInfo fake(uint32_t index, const char* name, VkPhysicalDeviceType type, const char* unsuitable = "") {
  vk::DeviceInfo d;
  d.index = index;
  d.name = name;
  d.type = type;
  d.driver_name = "fake";
  d.unsuitable_reason = unsuitable;
  return d;
}

TEST(DeviceSelection, PrefersDiscreteThenIntegratedThenCpu) {
  std::vector<vk::DeviceInfo> ds = {fake(0, "llvmpipe", VK_PHYSICAL_DEVICE_TYPE_CPU),
                                    fake(1, "Intel UHD", VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU),
                                    fake(2, "NVIDIA H100", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU)};
  EXPECT_EQ(vk::select_device(ds, "").index, 2u);
  ds.pop_back();
  EXPECT_EQ(vk::select_device(ds, "").index, 1u);
  ds.pop_back();
  EXPECT_EQ(vk::select_device(ds, "").index, 0u);
}

TEST(DeviceSelection, SkipsUnsuitableDevices) {
  std::vector<vk::DeviceInfo> ds = {fake(0, "llvmpipe", VK_PHYSICAL_DEVICE_TYPE_CPU),
                                    fake(1, "Old GPU", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, "Vulkan 1.1.0 < 1.2")};
  EXPECT_EQ(vk::select_device(ds, "").index, 0u);
  try {
    vk::select_device(ds, "old");
    FAIL() << "selecting an unsuitable device must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Vulkan 1.1.0 < 1.2"), std::string::npos) << e.what();
  }
}

TEST(DeviceSelection, ByIndexAndByCaseInsensitiveName) {
  std::vector<vk::DeviceInfo> ds = {fake(0, "llvmpipe (LLVM 15)", VK_PHYSICAL_DEVICE_TYPE_CPU),
                                    fake(1, "NVIDIA H100", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU)};
  EXPECT_EQ(vk::select_device(ds, "0").index, 0u);
  EXPECT_EQ(vk::select_device(ds, "nvidia").index, 1u);
  EXPECT_EQ(vk::select_device(ds, "LLVMPIPE").index, 0u);
}

TEST(DeviceSelection, UnknownDeviceListsWhatExists) {
  std::vector<vk::DeviceInfo> ds = {fake(0, "llvmpipe", VK_PHYSICAL_DEVICE_TYPE_CPU)};
  for (const char* sel : {"radeon", "7"}) {
    try {
      vk::select_device(ds, sel);
      FAIL() << "unknown device '" << sel << "' must throw";
    } catch (const std::runtime_error& e) {
      std::string m = e.what();
      EXPECT_NE(m.find(std::string("no Vulkan device matches '") + sel + "'"), std::string::npos) << m;
      EXPECT_NE(m.find("0: llvmpipe [cpu, fake]"), std::string::npos) << m;
    }
  }
}

TEST(DeviceSelection, NoDeviceSaysHowToInstallLavapipe) {
  try {
    vk::select_device({}, "");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("mesa-vulkan-drivers"), std::string::npos) << e.what();
  }
}

TEST(VkCheck, ThrowsWithResultNameCallAndLocation) {
  auto failing_call = [] { return VK_ERROR_OUT_OF_DEVICE_MEMORY; };
  try {
    VK_CHECK(failing_call());
    FAIL();
  } catch (const vk::VulkanError& e) {
    std::string m = e.what();
    EXPECT_EQ(e.result(), VK_ERROR_OUT_OF_DEVICE_MEMORY);
    EXPECT_NE(m.find("VK_ERROR_OUT_OF_DEVICE_MEMORY"), std::string::npos) << m;
    EXPECT_NE(m.find("failing_call()"), std::string::npos) << m;
    EXPECT_NE(m.find("device_test.cpp:"), std::string::npos) << m;
  }
}

TEST(VkCheck, DeviceLostHasAClearMessage) {
  auto lost = [] { return VK_ERROR_DEVICE_LOST; };
  try {
    VK_CHECK(lost());
    FAIL();
  } catch (const vk::VulkanError& e) {
    EXPECT_NE(std::string(e.what()).find("device was lost"), std::string::npos) << e.what();
  }
}

using ContextTest = GpuTest;

TEST_F(ContextTest, HasAComputeQueueAndTimestamps) {
  const vk::DeviceInfo& d = ctx().info();
  EXPECT_GE(d.compute_queue_family, 0);
  EXPECT_GE(d.api_version, static_cast<uint32_t>(VK_API_VERSION_1_2));
  EXPECT_GT(d.subgroup_size, 0u);
  EXPECT_GE(d.max_push_constants, 128u);
  EXPECT_TRUE(ctx().validation_enabled());
  std::cerr << "device " << d.name << ", driver " << d.driver_name << " " << d.driver_info << ", timestamps "
            << d.timestamp_valid_bits << " bits\n";
}

TEST_F(ContextTest, LavapipeIsFoundWhenPinned) {
  const char* pinned = std::getenv("VK_DRIVER_FILES");
  if (!pinned || std::string(pinned).find("lvp_icd") == std::string::npos)
    GTEST_SKIP() << "VK_DRIVER_FILES does not pin lavapipe";
  bool found = false;
  for (const vk::DeviceInfo& d : ctx().all_devices()) found |= d.driver_name == "llvmpipe";
  EXPECT_TRUE(found);
  EXPECT_EQ(ctx().info().type, VK_PHYSICAL_DEVICE_TYPE_CPU);
}

// The guard every GPU test relies on: an invalid call must be counted. Creating a buffer of size 0
// violates VUID-VkBufferCreateInfo-size-00912; the layer reports it (and skips the call).
TEST_F(ContextTest, ValidationErrorsAreCounted) {
  vk::ValidationCounts before = ctx().validation_counts();
  VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  ci.size = 0;
  ci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  VkBuffer b = VK_NULL_HANDLE;
  VkResult r = vkCreateBuffer(ctx().device(), &ci, nullptr, &b);
  if (r == VK_SUCCESS && b != VK_NULL_HANDLE) vkDestroyBuffer(ctx().device(), b, nullptr);
  EXPECT_GT(ctx().validation_counts().errors, before.errors);
  EXPECT_GE(acknowledge_validation_messages(), 1u);
}

// Host-side buffers are always mapped; device-local ones exactly when all device-local memory is
// host-visible (lavapipe), which is what decides between mapping and staging.
TEST_F(ContextTest, MemoryUsesMapWhereTheyShould) {
  for (vk::MemoryUse use : {vk::MemoryUse::DeviceLocal, vk::MemoryUse::Upload, vk::MemoryUse::Readback}) {
    vk::Buffer b(ctx(), 256, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, use, "probe");
    EXPECT_EQ(b.mapped(), use != vk::MemoryUse::DeviceLocal || ctx().unified_memory());
  }
  if (ctx().info().driver_name == "llvmpipe") {
    EXPECT_TRUE(ctx().unified_memory());
  }
}

}  // namespace
}  // namespace icvk::test
