# Host: the thin Vulkan layer and everything that drives the GPU. Formulas live in
# shaders/shared, not here.
add_library(icvk_host STATIC
  vk/check.cpp
  vk/context.cpp
  vk/device_info.cpp
  vk/buffer.cpp
  vk/image.cpp
  vk/pipeline.cpp
  vk/commands.cpp
  vk/timing.cpp
  render/gpu_bvh_buffers.cpp
  render/ray_tracer.cpp
  render/render_passes.cpp
  render/renderer.cpp
  ic/cache_builder.cpp
  ic/ic_render.cpp
  bench/traversal_bench.cpp
  bench/ic_bench.cpp
  study/reference_render.cpp
  study/study_runner.cpp)
target_include_directories(icvk_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(icvk_host PUBLIC icvk_core icvk_pass_shaders Vulkan::Vulkan)
icvk_warnings(icvk_host)
icvk_float_checks(icvk_host)

# The preview window (`icvk view`): GLFW, a swapchain, Dear ImGui (Debian's libimgui-dev: its
# static library holds the GLFW and Vulkan backends). Imported targets: their headers are SYSTEM.
find_package(glfw3 3.3 REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
add_library(icvk_view STATIC view/camera_controls.cpp view/view_image.cpp view/progressive_renderer.cpp
  view/view_window.cpp view/presenter.cpp view/view_panel.cpp view/view_app.cpp)
target_include_directories(icvk_view SYSTEM PRIVATE /usr/include/imgui/backends)
target_link_libraries(icvk_view PUBLIC icvk_host PRIVATE glfw PkgConfig::IMGUI PkgConfig::STB nlohmann_json::nlohmann_json)
icvk_warnings(icvk_view)
icvk_float_checks(icvk_view)

add_executable(icvk cli/main.cpp cli/devices_command.cpp cli/bench_command.cpp cli/render_command.cpp
  cli/cli_parsing.cpp cli/reference_command.cpp cli/diff_command.cpp cli/study_command.cpp
  cli/cache_command.cpp cli/cache_reuse.cpp cli/view_command.cpp)
target_link_libraries(icvk PRIVATE icvk_host icvk_view CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(icvk PRIVATE ICVK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
icvk_warnings(icvk)
