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

find_package(glm REQUIRED)
find_package(Threads REQUIRED)
if(ICVK_BUILD_HOST)
  find_package(Vulkan REQUIRED)
  find_package(CLI11 REQUIRED)
  find_program(GLSLC glslc REQUIRED)
  find_program(SPIRV_VAL spirv-val REQUIRED)
endif()

include(cmake/Warnings.cmake)

add_subdirectory(shaders)
add_subdirectory(src)
if(ICVK_BUILD_HOST)
  add_subdirectory(host)
endif()

if(ICVK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
