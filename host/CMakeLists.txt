# Host: the thin Vulkan layer and everything that drives the GPU. Formulas live in
# shaders/shared, not here.
#
# One static library per layer (README.md, "Where things are"), each linking only the layers below
# it; tests/check_layers.cmake fails when a file includes a header from a layer above its own.
#   icvk_vk -> icvk_render -> icvk_ic -> icvk_methods -> icvk_bench, icvk_study, icvk_view -> icvk
function(icvk_host_layer target)
  add_library(${target} STATIC ${ARGN})
  icvk_warnings(${target})
  icvk_float_checks(${target})
endfunction()

# The thin Vulkan layer.
icvk_host_layer(icvk_vk vk/check.cpp vk/context.cpp vk/device_info.cpp vk/buffer.cpp vk/image.cpp vk/pipeline.cpp
                vk/commands.cpp vk/timing.cpp)
target_include_directories(icvk_vk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(icvk_vk PUBLIC icvk_core Vulkan::Vulkan)

# The GPU renderer's buffers and passes, and the ray tracer.
icvk_host_layer(icvk_render render/gpu_bvh_buffers.cpp render/ray_tracer.cpp render/render_passes.cpp)
target_link_libraries(icvk_render PUBLIC icvk_vk PRIVATE icvk_pass_shaders)

# The irradiance cache's GPU build and render.
icvk_host_layer(icvk_ic ic/cache_builder.cpp ic/ic_render.cpp ic/radiance_tables.cpp ic/volume_cache.cpp)
target_link_libraries(icvk_ic PUBLIC icvk_render)

# The method table and render_gpu: every method, per-pixel sample or cache.
icvk_host_layer(icvk_methods methods/render_methods.cpp methods/renderer.cpp)
target_link_libraries(icvk_methods PUBLIC icvk_ic)

# `icvk bench`, and the reference renderer and sweep of `icvk study`.
icvk_host_layer(icvk_bench bench/traversal_bench.cpp bench/ic_bench.cpp bench/material_bench.cpp)
target_link_libraries(icvk_bench PUBLIC icvk_methods)
icvk_host_layer(icvk_study study/reference_render.cpp study/study_runner.cpp)
target_link_libraries(icvk_study PUBLIC icvk_methods)

# Every library but the preview's, for the tests and tools that link them all.
add_library(icvk_host INTERFACE)
target_link_libraries(icvk_host INTERFACE icvk_vk icvk_render icvk_ic icvk_methods icvk_bench icvk_study)

# The preview window (`icvk view`): GLFW, a swapchain, Dear ImGui (Debian's libimgui-dev: its
# static library holds the GLFW and Vulkan backends). Imported targets: their headers are SYSTEM.
find_package(glfw3 3.3 REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
icvk_host_layer(icvk_view view/camera_controls.cpp view/view_image.cpp view/view_layout.cpp view/progressive_renderer.cpp
                view/sample_slicer.cpp view/pixel_inspector.cpp view/resizable_renderer.cpp view/view_window.cpp view/presenter.cpp view/view_panel.cpp view/view_app.cpp)
target_include_directories(icvk_view SYSTEM PRIVATE /usr/include/imgui/backends)
target_link_libraries(icvk_view PUBLIC icvk_methods PRIVATE glfw PkgConfig::IMGUI PkgConfig::STB nlohmann_json::nlohmann_json)

add_executable(icvk cli/main.cpp cli/devices_command.cpp cli/bench_command.cpp cli/render_command.cpp
  cli/cli_parsing.cpp cli/reference_command.cpp cli/diff_command.cpp cli/study_command.cpp
  cli/cache_command.cpp cli/cache_reuse.cpp cli/view_command.cpp)
target_link_libraries(icvk PRIVATE icvk_methods icvk_bench icvk_study icvk_view CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(icvk PRIVATE ICVK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
icvk_warnings(icvk)
