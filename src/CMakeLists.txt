# Core: everything that needs no GPU driver. It must never include Vulkan headers
# (tests/check_layers.cmake enforces it), so it builds and tests on any machine.
add_library(icvk_core STATIC
  util/gpu_layout.cpp
  util/env.cpp
  util/paths.cpp
  util/shared_headers.cpp
  util/version.cpp
  util/hash.cpp
  util/progress.cpp
  util/interrupt.cpp
  util/fault.cpp
  util/slice_budget.cpp
  scene/scene.cpp
  scene/scene_loader.cpp scene/json_reader.cpp scene/media_reader.cpp scene/vdb_reader.cpp scene/obj_reader.cpp scene/triangulate.cpp scene/scene_geometry.cpp scene/scene_materials.cpp
  scene/gltf_reader.cpp scene/gltf_accessors.cpp scene/gltf_materials.cpp scene/gltf_images.cpp scene/tangent_frames.cpp
  scene/tiny_gltf_impl.cpp
  io/image_io.cpp io/exr_io.cpp io/png_io.cpp io/atomic_file.cpp
  accel/bvh_build.cpp
  accel/gpu_bvh.cpp
  accel/cpu_trace.cpp
  render/frame_setup.cpp render/scene_tables.cpp render/media_tables.cpp render/texture_tables.cpp render/texture_ranges.cpp render/volume_records.cpp render/render_types.cpp render/render_output.cpp render/cpu_renderer.cpp
  ic/ic_settings.cpp ic/cache_build_steps.cpp ic/cpu_cache.cpp ic/record_overlay.cpp
  ic/cache_file.cpp ic/cache_compat.cpp
  rc/bsdf_projection.cpp rc/hsh_rotation.cpp rc/record_reads.cpp
  metrics/image_metrics.cpp
  study/reference.cpp study/study_methods.cpp study/study_analysis.cpp study/study_report.cpp
  util/asset_paths.cpp)
target_include_directories(icvk_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(icvk_core PUBLIC icvk_shared Threads::Threads
                      PRIVATE nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader OpenEXR::OpenEXR PkgConfig::STB
                              icvk_openvdb)
target_compile_definitions(icvk_core PRIVATE ICVK_VERSION_STRING="${PROJECT_VERSION}"
                           ICVK_SOURCE_SCENE_DIR="${PROJECT_SOURCE_DIR}/assets/scenes"
                           ICVK_BUILD_ASSET_DIR="${CMAKE_BINARY_DIR}/assets")
icvk_warnings(icvk_core)
# tinygltf's implementation is third-party code: built here (so sanitizers and the fuzzer see it)
# but not held to our warning flags.
set_source_files_properties(scene/tiny_gltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")
icvk_float_checks(icvk_core)
