# Build-time tools. make_bench_scene writes the large traversal-benchmark scene into the build
# tree (it is generated, not committed: ~20 MB of OBJ text).
add_executable(icvk_make_bench_scene make_bench_scene.cpp)
target_link_libraries(icvk_make_bench_scene PRIVATE glm::glm)
icvk_warnings(icvk_make_bench_scene)
icvk_float_checks(icvk_make_bench_scene)

set(ICVK_BENCH_SCENE_DIR ${CMAKE_BINARY_DIR}/assets)
add_custom_command(
  OUTPUT ${ICVK_BENCH_SCENE_DIR}/bench-large.obj ${ICVK_BENCH_SCENE_DIR}/bench-large.mtl
         ${ICVK_BENCH_SCENE_DIR}/bench-large.json
  COMMAND icvk_make_bench_scene ${ICVK_BENCH_SCENE_DIR}
  DEPENDS icvk_make_bench_scene
  COMMENT "Generating the benchmark scene assets/bench-large.{obj,mtl,json}"
  VERBATIM)
add_custom_target(icvk_bench_scene ALL
  DEPENDS ${ICVK_BENCH_SCENE_DIR}/bench-large.obj ${ICVK_BENCH_SCENE_DIR}/bench-large.mtl
          ${ICVK_BENCH_SCENE_DIR}/bench-large.json)

# make_cloud writes the heterogeneous-medium asset cloud.{vdb,json} (docs/media.md).
add_executable(icvk_make_cloud make_cloud.cpp)
target_link_libraries(icvk_make_cloud PRIVATE icvk_openvdb)
icvk_warnings(icvk_make_cloud)
# A generator, not code under test: unsanitized, since instrumenting OpenVDB's templates cost the
# sanitizer build 69 s of compiler time for a program that only writes an asset.
if(ICVK_SANITIZE AND NOT ICVK_FUZZ)
  target_compile_options(icvk_make_cloud PRIVATE -fno-sanitize=all)
  target_link_options(icvk_make_cloud PRIVATE -fno-sanitize=all)
endif()
add_custom_command(
  OUTPUT ${ICVK_BENCH_SCENE_DIR}/cloud.vdb ${ICVK_BENCH_SCENE_DIR}/cloud.json
  COMMAND icvk_make_cloud ${ICVK_BENCH_SCENE_DIR}
  DEPENDS icvk_make_cloud
  COMMENT "Generating the cloud asset assets/cloud.{vdb,json}"
  VERBATIM)
add_custom_target(icvk_cloud_asset ALL DEPENDS ${ICVK_BENCH_SCENE_DIR}/cloud.vdb ${ICVK_BENCH_SCENE_DIR}/cloud.json)
