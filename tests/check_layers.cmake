# The layering rule (README.md, "Where things are"), checked on the sources' #include lines.
#
# 1. Shared and core code (and the core tests) never include Vulkan, GLFW or anything from host/.
# 2. Each host layer includes headers of its own layer and the layers below it only. A quoted
#    include "dir/file.h" names host/dir/file.h when that file exists (src/ic/, src/study/ and
#    src/render/ are core folders with the same names as host layers, and core is below every host
#    layer). Every folder under host/ needs a row in k_host_layers, so a new layer gets a rule.
cmake_minimum_required(VERSION 3.20)

# host layer: the host layers it may include, besides its own (each linked by its CMake target).
set(k_host_layers vk render ic methods bench study view cli)
set(allowed_vk "")
set(allowed_render vk)
set(allowed_ic render vk)
set(allowed_methods ic render vk)
set(allowed_bench methods ic render vk)
set(allowed_study methods ic render vk)
set(allowed_view methods ic render vk)
set(allowed_cli view study bench methods ic render vk)

set(bad "")

# 1. Core and shared.
file(GLOB_RECURSE files ${ROOT}/src/*.h ${ROOT}/src/*.cpp ${ROOT}/shaders/shared/*.h ${ROOT}/tests/core/*.cpp)
foreach(f IN LISTS files)
  file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](vulkan/|GLFW/|vk/|host/)")
  if(lines)
    list(APPEND bad "${f}: ${lines} (core and shared code may not include host-level headers)")
  endif()
endforeach()
list(LENGTH files core_files)

# 2. Host layers.
file(GLOB host_dirs LIST_DIRECTORIES true RELATIVE ${ROOT}/host ${ROOT}/host/*)
set(host_files 0)
foreach(layer IN LISTS host_dirs)
  if(NOT IS_DIRECTORY ${ROOT}/host/${layer})
    continue()
  endif()
  if(NOT layer IN_LIST k_host_layers)
    list(APPEND bad "host/${layer}: a host folder with no layer rule (add it to tests/check_layers.cmake and README.md)")
    continue()
  endif()
  file(GLOB_RECURSE files ${ROOT}/host/${layer}/*.h ${ROOT}/host/${layer}/*.cpp)
  foreach(f IN LISTS files)
    math(EXPR host_files "${host_files} + 1")
    file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"[^\"/]+/[^\"]+\"")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"/]+)/([^\"]+)\".*$" "\\1" dir "${line}")
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"/]+)/([^\"]+)\".*$" "\\2" rest "${line}")
      if(dir STREQUAL layer OR NOT dir IN_LIST k_host_layers OR NOT EXISTS ${ROOT}/host/${dir}/${rest})
        continue()
      endif()
      if(NOT dir IN_LIST allowed_${layer})
        file(RELATIVE_PATH rel ${ROOT} ${f})
        list(APPEND bad "${rel}: ${line} (host/${layer} may include only: ${allowed_${layer}})")
      endif()
    endforeach()
  endforeach()
endforeach()

if(bad)
  string(REPLACE ";" "\n" bad "${bad}")
  message(FATAL_ERROR "layering violation:\n${bad}")
endif()
message(STATUS "checked ${core_files} core and shared files and ${host_files} host files")
