cmake_minimum_required(VERSION 3.25)
project(icvk VERSION 0.1.0 DESCRIPTION "Irradiance caching and its derivative-based extensions on Vulkan compute" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(ICVK_WERROR "Treat warnings in project code as errors" OFF)
option(ICVK_BUILD_TESTS "Build the tests" ON)
# OFF builds and tests only the shared math and the core, with no Vulkan, glslc or GPU driver.
option(ICVK_BUILD_HOST "Build the Vulkan host layer, the kernels and the icvk executable" ON)
# Reliability builds (docs/reliability.md): scripts/test.sh --sanitize and scripts/fuzz.sh set these.
option(ICVK_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The harnesses need only the core: scripts/fuzz.sh configures clang with ICVK_BUILD_HOST=OFF
# (clang 14 cannot compile the host's std::source_location against Debian 12's libstdc++).
option(ICVK_FUZZ "Build the libFuzzer harnesses in tests/fuzz (needs clang; implies ICVK_SANITIZE)" OFF)
if(ICVK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ICVK_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  set(ICVK_SANITIZE ON)
  # Coverage feedback from every object compiled here; the harnesses link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(ICVK_SANITIZE)
  # Every target, third-party code compiled here included, so a container overflow or a misaligned
  # load is caught wherever it happens. UBSan findings abort (no recovery): a finding fails the test.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

find_package(glm REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# OpenVDB (Debian's libopenvdb-dev) reads heterogeneous media's density grids
# (src/scene/vdb_reader.cpp); its inline code calls into TBB and Imath directly.
find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h REQUIRED)
find_library(OPENVDB_LIBRARY openvdb REQUIRED)
find_package(TBB REQUIRED)
find_package(Imath REQUIRED)
add_library(icvk_openvdb INTERFACE)
target_include_directories(icvk_openvdb SYSTEM INTERFACE ${OPENVDB_INCLUDE_DIR})
target_link_libraries(icvk_openvdb INTERFACE ${OPENVDB_LIBRARY} TBB::tbb Imath::Imath)
if(ICVK_BUILD_HOST)
  find_package(Vulkan REQUIRED)
  find_package(CLI11 REQUIRED)
  find_program(GLSLC glslc REQUIRED)
  find_program(SPIRV_VAL spirv-val REQUIRED)
endif()

include(cmake/Warnings.cmake)

add_subdirectory(shaders)
add_subdirectory(src)
add_subdirectory(tools)
if(ICVK_BUILD_HOST)
  add_subdirectory(host)
endif()

if(ICVK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
