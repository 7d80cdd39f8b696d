#include "vk/check.h"

#include <filesystem>
#include <sstream>

namespace icvk::vk {

const char* result_name(VkResult result) {
  switch (result) {
#define ICVK_RESULT_CASE(r) \
  case r:                   \
    return #r;
    ICVK_RESULT_CASE(VK_SUCCESS)
    ICVK_RESULT_CASE(VK_NOT_READY)
    ICVK_RESULT_CASE(VK_TIMEOUT)
    ICVK_RESULT_CASE(VK_EVENT_SET)
    ICVK_RESULT_CASE(VK_EVENT_RESET)
    ICVK_RESULT_CASE(VK_INCOMPLETE)
    ICVK_RESULT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    ICVK_RESULT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    ICVK_RESULT_CASE(VK_ERROR_INITIALIZATION_FAILED)
    ICVK_RESULT_CASE(VK_ERROR_DEVICE_LOST)
    ICVK_RESULT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    ICVK_RESULT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    ICVK_RESULT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    ICVK_RESULT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    ICVK_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    ICVK_RESULT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    ICVK_RESULT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    ICVK_RESULT_CASE(VK_ERROR_FRAGMENTED_POOL)
    ICVK_RESULT_CASE(VK_ERROR_UNKNOWN)
    ICVK_RESULT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    ICVK_RESULT_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    ICVK_RESULT_CASE(VK_ERROR_FRAGMENTATION)
    ICVK_RESULT_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
    ICVK_RESULT_CASE(VK_PIPELINE_COMPILE_REQUIRED)
    ICVK_RESULT_CASE(VK_ERROR_SURFACE_LOST_KHR)
    ICVK_RESULT_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
    ICVK_RESULT_CASE(VK_SUBOPTIMAL_KHR)
    ICVK_RESULT_CASE(VK_ERROR_OUT_OF_DATE_KHR)
    ICVK_RESULT_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
#undef ICVK_RESULT_CASE
    default:
      return "VK_RESULT_UNKNOWN";
  }
}

void throw_vk_error(VkResult result, const char* call, std::source_location where) {
  std::ostringstream msg;
  msg << result_name(result) << " (" << static_cast<int>(result) << ") from " << call << " at "
      << std::filesystem::path(where.file_name()).filename().string() << ":" << where.line();
  if (result == VK_ERROR_DEVICE_LOST)
    msg << ": the GPU device was lost (driver crash, reset, or a kernel that ran too long); "
           "results of this run are unusable. On a desktop GPU, a shorter dispatch or a driver "
           "watchdog setting may help; rerun with --validation to look for invalid usage.";
  else if (result == VK_ERROR_OUT_OF_DEVICE_MEMORY || result == VK_ERROR_OUT_OF_HOST_MEMORY)
    msg << ": not enough memory; try a smaller resolution, scene or record budget.";
  throw VulkanError(result, msg.str());
}

}  // namespace icvk::vk
