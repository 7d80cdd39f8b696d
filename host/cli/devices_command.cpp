// `icvk devices`: every Vulkan device the loader sees, with the limits icvk depends on.
#include <cstdio>
#include <iostream>

#include "commands.h"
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
  std::printf("      workgroup invocations  %u\n", d.max_workgroup_invocations);
  std::printf("      float32 atomic add     %s\n", yes_no(d.float32_atomic_add));
  std::printf("      int64 atomics          %s\n", yes_no(d.int64_atomics));
  if (d.timestamp_valid_bits)
    std::printf("      timestamps             yes (%u valid bits, %g ns per tick)\n", d.timestamp_valid_bits, d.timestamp_period_ns);
  else
    std::printf("      timestamps             no\n");
  if (!d.suitable()) std::printf("      unusable by icvk:      %s\n", d.unsuitable_reason.c_str());
}

}  // namespace

int run_devices(const GlobalOptions& options) {
  vk::ContextOptions co;
  co.device = options.device;
  co.validation = options.validation;
  vk::Context ctx(co);
  for (const vk::DeviceInfo& d : ctx.all_devices()) print_device(d, d.index == ctx.info().index);
  std::printf("(* = the device icvk uses with these options)\n");
  return 0;
}

}  // namespace icvk::cli
