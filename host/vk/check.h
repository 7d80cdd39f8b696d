#pragma once
// VK_CHECK and the errors the Vulkan layer throws. Every failing Vulkan call becomes an
// exception naming the VkResult, the call and where it was made; nothing is assert-only.
#include <vulkan/vulkan.h>

#include <source_location>
#include <stdexcept>
#include <string>

namespace icvk::vk {

// The enumerator's name, e.g. "VK_ERROR_OUT_OF_DEVICE_MEMORY".
const char* result_name(VkResult result);

class VulkanError : public std::runtime_error {
 public:
  VulkanError(VkResult result, const std::string& message) : std::runtime_error(message), result_(result) {}
  VkResult result() const { return result_; }

 private:
  VkResult result_;
};

// A GPU batch that did not finish within its timeout; names the pass it was stuck in.
class GpuTimeoutError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void throw_vk_error(VkResult result, const char* call, std::source_location where);

}  // namespace icvk::vk

#define VK_CHECK(call)                                                                     \
  do {                                                                                     \
    VkResult icvk_vk_result_ = (call);                                                     \
    if (icvk_vk_result_ != VK_SUCCESS)                                                     \
      ::icvk::vk::throw_vk_error(icvk_vk_result_, #call, std::source_location::current()); \
  } while (0)
