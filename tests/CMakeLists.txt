find_package(GTest REQUIRED)
include(GoogleTest)

# Environment every test runs in: Mesa's shader cache and icvk's pipeline cache inside the build
# tree (shared by all test processes of a run), lavapipe's worker threads left at their default.
set(ICVK_TEST_ENV
  "MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-shader-cache"
  "ICVK_CACHE_DIR=${CMAKE_BINARY_DIR}/icvk-cache"
  "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}"
  "ICVK_GPU_TIMEOUT_S=120")
# The environment of the tests gtest_discover_tests finds. CMake 3.25 splits a list-valued
# PROPERTIES entry into words, so ENVIRONMENT would get only the first variable (the rest became
# property names). Instead a file included after the discovery sets it on the discovered tests.
function(icvk_gtest_environment target)
  set(file "${CMAKE_CURRENT_BINARY_DIR}/${target}_environment.cmake")
  file(WRITE "${file}" "set_tests_properties(\${${target}_TESTS} PROPERTIES ENVIRONMENT \"${ARGN}\")\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${file}")
endfunction()

# Fuzz harnesses and their replay over the committed inputs (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)

# Core tests: CPU only, no Vulkan.
add_executable(icvk_core_tests
  core/layout_test.cpp
  core/trig_test.cpp
  core/rng_test.cpp
  core/bsdf_test.cpp
  core/texture_test.cpp
  core/sampling_test.cpp
  core/frame_test.cpp
  core/chi2_test.cpp
  core/paths_test.cpp
  core/scene_loader_test.cpp
  core/gltf_reader_test.cpp
  core/image_io_test.cpp
  core/progress_test.cpp
  core/slice_budget_test.cpp
  core/bvh_build_test.cpp
  core/traverse_test.cpp
  core/light_table_test.cpp
  core/ic_gradient_test.cpp
  core/ic_refine_test.cpp
  core/ic_horizon_test.cpp
  core/ic_hessian_test.cpp
  core/ic_hessian_mesh_test.cpp
  core/ic_build_steps_test.cpp
  core/study_test.cpp
  core/cache_file_test.cpp
  core/ic_settings_test.cpp
  core/hsh_test.cpp
  core/bsdf_projection_test.cpp
  core/rc_record_test.cpp
  core/rc_rotate_test.cpp
  core/media_test.cpp
  core/vdb_reader_test.cpp
  core/volume_cache_test.cpp
  support/chi2.cpp)
target_include_directories(icvk_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The VDB reader's test writes its grids with OpenVDB: optimizing its instrumented templates took
# the sanitizer build 114 s of compiler time, 46 s without optimization (the test runs in 0.1 s).
if(ICVK_SANITIZE AND NOT ICVK_FUZZ)
  set_source_files_properties(core/vdb_reader_test.cpp PROPERTIES COMPILE_OPTIONS -O0)
endif()
target_link_libraries(icvk_core_tests PRIVATE icvk_core GTest::gtest_main nlohmann_json::nlohmann_json icvk_openvdb)
target_compile_definitions(icvk_core_tests PRIVATE ICVK_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ICVK_BENCH_SCENE="${CMAKE_BINARY_DIR}/assets/bench-large.json")
add_dependencies(icvk_core_tests icvk_bench_scene)
icvk_warnings(icvk_core_tests)
gtest_discover_tests(icvk_core_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS core TIMEOUT 300)
icvk_gtest_environment(icvk_core_tests ${ICVK_TEST_ENV})

# The layering rule: core and shared code never include Vulkan or host headers, and each host layer
# includes only its own headers and those of the layers below it (README.md, "Where things are").
add_test(NAME layers.dependency_direction
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(layers.dependency_direction PROPERTIES LABELS core)

if(NOT ICVK_BUILD_HOST)
  return()
endif()

# GPU tests: one Vulkan device per test process, validation (with synchronization validation) on,
# any validation message fails the test.
add_executable(icvk_gpu_tests
  support/gpu_env.cpp
  support/chi2.cpp
  gpu/device_test.cpp
  gpu/layout_probe_test.cpp
  gpu/rng_dispatch_test.cpp
  gpu/sampling_dispatch_test.cpp
  gpu/hsh_dispatch_test.cpp
  gpu/frame_dispatch_test.cpp
  gpu/resources_test.cpp
  gpu/submit_test.cpp
  gpu/sync_validation_test.cpp
  gpu/pipeline_cache_test.cpp
  gpu/traverse_dispatch_test.cpp
  gpu/render_test.cpp
  gpu/ic_test.cpp
  gpu/rc_cache_test.cpp
  gpu/reference_test.cpp
  gpu/hard_case_test.cpp
  gpu/method_table_test.cpp
  gpu/media_render_test.cpp)
target_include_directories(icvk_gpu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(icvk_gpu_tests PRIVATE icvk_host icvk_test_shaders GTest::gtest nlohmann_json::nlohmann_json)
target_compile_definitions(icvk_gpu_tests PRIVATE ICVK_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ICVK_BENCH_SCENE="${CMAKE_BINARY_DIR}/assets/bench-large.json")
add_dependencies(icvk_gpu_tests icvk_bench_scene icvk_cloud_asset)
icvk_warnings(icvk_gpu_tests)
set(icvk_gpu_test_env ${ICVK_TEST_ENV})
if(ICVK_SANITIZE)  # no leak checking where the driver is loaded: see the end of this file
  list(APPEND icvk_gpu_test_env "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:detect_stack_use_after_return=0")
endif()
gtest_discover_tests(icvk_gpu_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS gpu TIMEOUT 300)
icvk_gtest_environment(icvk_gpu_tests ${icvk_gpu_test_env})

# The command-line tool, end to end.
add_test(NAME cli.version COMMAND icvk --version)
set_tests_properties(cli.version PROPERTIES LABELS core PASS_REGULAR_EXPRESSION "icvk ${PROJECT_VERSION}")
add_test(NAME cli.devices_lists_a_device COMMAND icvk devices)
set_tests_properties(cli.devices_lists_a_device PROPERTIES LABELS gpu ENVIRONMENT "${ICVK_TEST_ENV}"
                     PASS_REGULAR_EXPRESSION "subgroup size")
add_test(NAME cli.help COMMAND icvk --help)
set_tests_properties(cli.help PROPERTIES LABELS core PASS_REGULAR_EXPRESSION "devices.*List Vulkan devices")
add_test(NAME cli.device_by_index COMMAND icvk --device 0 devices)
set_tests_properties(cli.device_by_index PROPERTIES LABELS gpu ENVIRONMENT "${ICVK_TEST_ENV}" PASS_REGULAR_EXPRESSION "\\* 0: ")

# Error paths must exit non-zero with a message: each runs through tests/expect_failure.cmake.
function(icvk_cli_failure_test name regex)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:icvk> "-DARGS=${ARGN}" "-DREGEX=${regex}"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
  set_tests_properties(${name} PROPERTIES LABELS gpu ENVIRONMENT "${ICVK_TEST_ENV}")
endfunction()
icvk_cli_failure_test(cli.unknown_device_lists_devices "no Vulkan device matches 'no-such-gpu'.*available devices:.*0: " --device no-such-gpu devices)
icvk_cli_failure_test(cli.unknown_subcommand_fails "not expected" bogus)
add_test(NAME cli.device_from_environment
         COMMAND ${CMAKE_COMMAND} -E env ICVK_DEVICE=no-such-gpu
                 ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:icvk> -DARGS=devices "-DREGEX=no Vulkan device matches 'no-such-gpu'"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
set_tests_properties(cli.device_from_environment PROPERTIES LABELS gpu ENVIRONMENT "${ICVK_TEST_ENV}")
add_test(NAME cli.no_driver_says_how_to_install_lavapipe
         COMMAND ${CMAKE_COMMAND} -E env VK_DRIVER_FILES=/nonexistent/icd.json
                 ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:icvk> -DARGS=devices "-DREGEX=no Vulkan driver found.*mesa-vulkan-drivers"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
set_tests_properties(cli.no_driver_says_how_to_install_lavapipe PROPERTIES LABELS core)

# `icvk render` end to end: outputs, options and every kind of bad input.
include(cli/render_cli_tests.cmake)

# Every test has a time limit, also under a plain `ctest` (the GPU tests' own timeout is 120 s).
get_property(icvk_all_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${icvk_all_tests} PROPERTIES TIMEOUT 300)

# Benchmarks: print figures, assert nothing, not run by ctest.
add_executable(icvk_dispatch_bench bench/dispatch_bench.cpp)
target_link_libraries(icvk_dispatch_bench PRIVATE icvk_host icvk_test_shaders)
icvk_warnings(icvk_dispatch_bench)

# Writes tests/data/cornell-box-reference.json (run by hand; see the file's description).
add_executable(icvk_make_cornell_reference tools/make_cornell_reference.cpp)
target_include_directories(icvk_make_cornell_reference PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(icvk_make_cornell_reference PRIVATE icvk_host nlohmann_json::nlohmann_json)
icvk_warnings(icvk_make_cornell_reference)

# `icvk reference`, `icvk diff` and `icvk study` end to end, and their bad input.
add_test(NAME cli.study_end_to_end
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/study_end_to_end.sh $<TARGET_FILE:icvk> ${CMAKE_CURRENT_BINARY_DIR}/cli-study/end-to-end)
add_test(NAME cli.study_bad_input
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/study_bad_input.sh $<TARGET_FILE:icvk> ${CMAKE_CURRENT_BINARY_DIR}/cli-study/bad-input)
set_tests_properties(cli.study_end_to_end cli.study_bad_input PROPERTIES LABELS gpu TIMEOUT 300 ENVIRONMENT "${ICVK_TEST_ENV}")

# Injected faults (docs/reliability.md): a GPU timeout, device memory that runs out, a full disk
# during every kind of write, and SIGINT at every phase of a render; each check its own test.
foreach(check gpu_timeout device_memory full_disk interrupt)
  add_test(NAME cli.fault.${check}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/fault_injection.sh $<TARGET_FILE:icvk>
                   ${CMAKE_CURRENT_BINARY_DIR}/cli-fault/${check} ${check})
  set_tests_properties(cli.fault.${check} PROPERTIES LABELS gpu TIMEOUT 300 ENVIRONMENT "${ICVK_TEST_ENV}")
endforeach()

# docs/reliability.md's table of bad inputs and their messages, kept true.
add_test(NAME cli.reliability_table
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/reliability_table.py $<TARGET_FILE:icvk> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cli-reliability)
set_tests_properties(cli.reliability_table PROPERTIES LABELS core TIMEOUT 300 ENVIRONMENT "${ICVK_TEST_ENV_ESCAPED}")

# `icvk view` under Xvfb (xvfb-run -a): screenshots against `icvk render`, a camera change with the
# cache, the panel, and the no-display message.
add_test(NAME cli.view_xvfb
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/view_xvfb.sh $<TARGET_FILE:icvk> ${CMAKE_CURRENT_BINARY_DIR}/cli-view
                 ${PROJECT_SOURCE_DIR}/assets/scenes)
set_tests_properties(cli.view_xvfb PROPERTIES LABELS gpu TIMEOUT 600 ENVIRONMENT "${ICVK_TEST_ENV}")
# The longest tests start first (ctest runs higher COST first; a fresh clone has no timings of its
# own): started last, cli.view_xvfb ran alone at the end for most of its 83 s (150 s sanitized)
# while the other core idled.
set_tests_properties(cli.view_xvfb PROPERTIES COST 150)
set_tests_properties(cli.study_end_to_end PROPERTIES COST 45)
# The preview's CPU parts: camera arithmetic and controls, camera paths, the display encoding.
add_executable(icvk_view_tests view/view_test.cpp)
target_link_libraries(icvk_view_tests PRIVATE icvk_view GTest::gtest_main)
target_compile_definitions(icvk_view_tests PRIVATE ICVK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
icvk_warnings(icvk_view_tests)
gtest_discover_tests(icvk_view_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS core TIMEOUT 300)

# Irradiance-cache files (--cache-out, --cache-in, `icvk cache`) end to end, and damaged files.
add_test(NAME cli.cache_file
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cache_file_cli.sh $<TARGET_FILE:icvk> ${CMAKE_CURRENT_BINARY_DIR}/cli-cache-file)
set_tests_properties(cli.cache_file PROPERTIES LABELS gpu TIMEOUT 300 COST 30 ENVIRONMENT "${ICVK_TEST_ENV}")

# Under ASan (scripts/test.sh --sanitize), a process that loads the Vulkan driver ends with
# lavapipe's and LLVM's allocations unreleased, their stacks in the driver the loader has already
# unloaded, so no suppression can name them: leak checking is off for the gpu tests, and stays on
# for the core ones (docs/reliability.md). Memory errors and undefined behaviour are caught in both.
if(ICVK_SANITIZE)
  get_property(icvk_every_test DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS icvk_every_test)
    get_test_property(${t} LABELS labels)
    if("gpu" IN_LIST labels)
      set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:detect_stack_use_after_return=0")
    endif()
  endforeach()
endif()
