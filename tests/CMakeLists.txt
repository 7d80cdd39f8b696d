find_package(GTest REQUIRED)
include(GoogleTest)

# Environment every test runs in: Mesa's shader cache and icvk's pipeline cache inside the build
# tree (shared by all test processes of a run), lavapipe's worker threads left at their default.
set(ICVK_TEST_ENV
  "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-shader-cache"
  "ICVK_CACHE_DIR=${CMAKE_BINARY_DIR}/icvk-cache"
  "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}")

# Core tests: CPU only, no Vulkan.
add_executable(icvk_core_tests
  core/layout_test.cpp
  core/trig_test.cpp
  core/rng_test.cpp
  core/sampling_test.cpp
  core/frame_test.cpp
  core/chi2_test.cpp
  core/paths_test.cpp
  support/chi2.cpp)
target_include_directories(icvk_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(icvk_core_tests PRIVATE icvk_core GTest::gtest_main)
icvk_warnings(icvk_core_tests)
gtest_discover_tests(icvk_core_tests DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS core ENVIRONMENT "${ICVK_TEST_ENV}")

# GPU tests: one Vulkan device per test process, validation (with synchronization validation) on,
# any validation message fails the test.
add_executable(icvk_gpu_tests
  support/gpu_env.cpp
  support/chi2.cpp
  gpu/device_test.cpp
  gpu/layout_probe_test.cpp
  gpu/rng_dispatch_test.cpp
  gpu/sampling_dispatch_test.cpp
  gpu/frame_dispatch_test.cpp
  gpu/resources_test.cpp
  gpu/submit_test.cpp
  gpu/pipeline_cache_test.cpp)
target_include_directories(icvk_gpu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(icvk_gpu_tests PRIVATE icvk_host icvk_test_shaders GTest::gtest)
icvk_warnings(icvk_gpu_tests)
gtest_discover_tests(icvk_gpu_tests DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS gpu ENVIRONMENT "${ICVK_TEST_ENV}")

# The command-line tool, end to end.
add_test(NAME cli.version COMMAND icvk --version)
set_tests_properties(cli.version PROPERTIES LABELS core PASS_REGULAR_EXPRESSION "icvk ${PROJECT_VERSION}")
add_test(NAME cli.devices_lists_a_device COMMAND icvk devices)
set_tests_properties(cli.devices_lists_a_device PROPERTIES LABELS gpu ENVIRONMENT "${ICVK_TEST_ENV}"
                     PASS_REGULAR_EXPRESSION "subgroup size")
add_test(NAME cli.unknown_device_lists_devices COMMAND icvk --device no-such-gpu devices)
set_tests_properties(cli.unknown_device_lists_devices PROPERTIES LABELS gpu ENVIRONMENT "${ICVK_TEST_ENV}"
                     WILL_FAIL FALSE PASS_REGULAR_EXPRESSION "no Vulkan device matches 'no-such-gpu'.*available")

# The layering rule: core and shared code never include Vulkan or host headers.
add_test(NAME layers.core_has_no_vulkan
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(layers.core_has_no_vulkan PROPERTIES LABELS core)
