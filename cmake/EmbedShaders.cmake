# icvk_embed_shaders(<target> NAMESPACE <c++ namespace> ROOT <dir> SOURCES <file.comp>...)
#
# Compiles each GLSL compute shader with glslc (Vulkan 1.2 target, depfile so that edits to
# included headers rebuild it), validates the SPIR-V with spirv-val, turns it into a C array
# with the small `icvk_embed_spv` tool, and links the arrays into a static library <target>
# exposing `const icvk::EmbeddedShader* <namespace>::find(std::string_view name)` and
# `<namespace>::all()`. Shader names are paths relative to ROOT without the extension,
# e.g. "tests/rng_probe". Nothing is read from disk at run time.

if(NOT TARGET icvk_embed_spv)
  add_executable(icvk_embed_spv ${CMAKE_CURRENT_LIST_DIR}/embed_spv.cpp)
endif()

function(icvk_embed_shaders target)
  cmake_parse_arguments(ARG "" "NAMESPACE;ROOT" "SOURCES;INCLUDE_DIRS" ${ARGN})
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/${target}_spv)
  file(MAKE_DIRECTORY ${out_dir})
  set(includes "")
  set(entries "")
  set(arrays "")
  set(include_flags "")
  foreach(dir IN LISTS ARG_INCLUDE_DIRS)
    list(APPEND include_flags -I${dir})
  endforeach()

  set(index 0)
  foreach(src IN LISTS ARG_SOURCES)
    get_filename_component(abs ${src} ABSOLUTE)
    file(RELATIVE_PATH rel ${ARG_ROOT} ${abs})
    string(REGEX REPLACE "\\.[^.]*$" "" name ${rel})
    string(MAKE_C_IDENTIFIER ${name} ident)
    set(spv ${out_dir}/${ident}.spv)
    set(inc ${out_dir}/${ident}.inc)
    add_custom_command(
      OUTPUT ${inc}
      COMMAND ${GLSLC} --target-env=vulkan1.2 -std=460 -O -Werror ${include_flags}
              -MD -MF ${spv}.d -MT ${inc} -o ${spv} ${abs}
      COMMAND ${SPIRV_VAL} --target-env vulkan1.2 ${spv}
      COMMAND icvk_embed_spv ${spv} ${inc}
      DEPENDS ${abs} icvk_embed_spv
      DEPFILE ${spv}.d
      COMMENT "GLSL ${rel}"
      VERBATIM)
    list(APPEND generated ${inc})
    string(APPEND arrays "static const uint32_t k_${ident}[] = {\n#include \"${inc}\"\n};\n")
    string(APPEND entries "    {\"${name}\", k_${ident}, sizeof(k_${ident}) / sizeof(uint32_t)},\n")
    math(EXPR index "${index} + 1")
  endforeach()

  set(NAMESPACE ${ARG_NAMESPACE})
  set(ARRAYS "${arrays}")
  set(ENTRIES "${entries}")
  set(COUNT ${index})
  set(cpp ${CMAKE_CURRENT_BINARY_DIR}/${target}_embedded.cpp)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/embedded_shaders.cpp.in ${cpp} @ONLY)
  add_library(${target} STATIC ${cpp} ${generated})
  target_link_libraries(${target} PUBLIC icvk_shared)
endfunction()
