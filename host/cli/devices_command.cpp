// `icvk devices`: every Vulkan device the loader sees, with the limits icvk depends on. Needs
// only an instance, so it lists devices even when none of them can run icvk.
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "commands.h"
#include "util/env.h"
#include "vk/context.h"

namespace icvk::cli {
namespace {

const char* yes_no(bool b) { return b ? "yes" : "no"; }

void print_device(const vk::DeviceInfo& d, bool selected) {
  std::printf("%s %u: %s\n", selected ? "*" : " ", d.index, d.name.c_str());
  std::printf("      type                   %s\n", vk::device_type_name(d.type));
  std::printf("      driver                 %s (%s)\n", d.driver_name.c_str(), d.driver_info.c_str());
  std::printf("      Vulkan                 %s\n", vk::api_version_string(d.api_version).c_str());
  std::printf("      subgroup size          %u\n", d.subgroup_size);
  std::printf("      shared memory          %u bytes\n", d.max_shared_memory);
  std::printf("      max storage buffer     %u bytes\n", d.max_storage_buffer_range);
  std::printf("      max texel buffer       %u texels\n", d.max_texel_buffer_elements);
  std::printf("      push constants         %u bytes\n", d.max_push_constants);
  std::printf("      push descriptors       %u\n", d.max_push_descriptors);
  std::printf("      workgroup invocations  %u\n", d.max_workgroup_invocations);
  std::printf("      float32 atomic add     %s\n", yes_no(d.float32_atomic_add));
  std::printf("      int64 atomics          %s\n", yes_no(d.int64_atomics));
  if (d.timestamp_valid_bits)
    std::printf("      timestamps             yes (%u valid bits, %g ns per tick)\n", d.timestamp_valid_bits,
                static_cast<double>(d.timestamp_period_ns));
  else
    std::printf("      timestamps             no\n");
  if (!d.suitable()) std::printf("      unusable by icvk:      %s\n", d.unsuitable_reason.c_str());
}

}  // namespace

int run_devices(const GlobalOptions& options) {
  std::vector<vk::DeviceInfo> devices = vk::list_devices(options.validation);
  std::string selector = options.device.empty() ? env_string("ICVK_DEVICE") : options.device;
  const vk::DeviceInfo* chosen = nullptr;
  std::string why_none;
  try {
    chosen = &vk::select_device(devices, selector);
  } catch (const std::runtime_error& e) {
    why_none = e.what();
  }
  for (const vk::DeviceInfo& d : devices) print_device(d, chosen && d.index == chosen->index);
  if (!chosen) throw std::runtime_error(why_none);
  std::printf("(* = the device icvk uses with these options)\n");
  return 0;
}

}  // namespace icvk::cli

namespace icvk::cli {

vk::ContextOptions context_options(const GlobalOptions& options) {
  vk::ContextOptions o;
  o.device = options.device;
  o.validation = options.validation;
  return o;
}

}  // namespace icvk::cli
