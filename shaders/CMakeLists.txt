# Shared headers: compiled by glslc into the kernels and by g++ into core and host.
add_library(icvk_shared INTERFACE)
target_include_directories(icvk_shared INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(icvk_shared INTERFACE glm::glm)

if(NOT ICVK_BUILD_HOST)
  return()
endif()
include(${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake)

# Kernels of the renderer (one entry point per file under passes/). Later issues add them here.
set(ICVK_PASS_SHADERS
  passes/trace_rays.comp
  passes/primary.comp
  passes/direct.comp
  passes/pathtrace.comp
  passes/pathtrace_media.comp
  passes/cache_sample.comp
  passes/cache_splat.comp
  passes/cache_resolve.comp
  passes/cache_select.comp
  passes/cache_scan.comp
  passes/cache_bin.comp
  passes/cache_shape.comp
  passes/rc_select.comp
  passes/rc_sample.comp
  passes/rc_splat.comp
  passes/rc_resolve.comp
  passes/vc_gather.comp
  passes/vc_march.comp)

# Kernels used only by tests: embedded into the test binaries, never into icvk.
set(ICVK_TEST_SHADERS
  tests/rng_probe.comp
  tests/sampling_probe.comp
  tests/hsh_probe.comp
  tests/rc_rotate_probe.comp
  tests/frame_probe.comp
  tests/layout_probe.comp
  tests/resource_probe.comp
  tests/spin.comp
  tests/grid_probe.comp)

icvk_embed_shaders(icvk_test_shaders NAMESPACE icvk::test_shaders ROOT ${CMAKE_CURRENT_SOURCE_DIR}
                   INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR} SOURCES ${ICVK_TEST_SHADERS})
target_include_directories(icvk_test_shaders PUBLIC ${PROJECT_SOURCE_DIR}/src)

icvk_embed_shaders(icvk_pass_shaders NAMESPACE icvk::pass_shaders ROOT ${CMAKE_CURRENT_SOURCE_DIR}
                   INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR} SOURCES ${ICVK_PASS_SHADERS})
target_include_directories(icvk_pass_shaders PUBLIC ${PROJECT_SOURCE_DIR}/src)
