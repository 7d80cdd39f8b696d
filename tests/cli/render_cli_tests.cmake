# `icvk render` end to end (included from tests/CMakeLists.txt): the outputs and options on tiny
# renders, and every kind of bad input, each a test of its own (run them with `ctest -R cli.render`).
#
# Each test runs in a fresh directory of its own, ${CMAKE_CURRENT_BINARY_DIR}/cli-render/<test>,
# through cli/run_render.cmake, which checks the exact exit code (a crash or a hang never passes as
# "failed as expected"), the messages, and that exactly the expected files were left there: a
# rejected input leaves no output and no temporary file.
#
# Labels: `gpu` for a test that renders with Vulkan, `core` for one that must fail (or render on
# the CPU) before any Vulkan use. Core tests run with no Vulkan driver at all
# (VK_DRIVER_FILES=/nonexistent/icd.json), which proves that: had one reached Vulkan, it would fail
# with "no Vulkan driver found" instead of its expected message.
#
# Data: tests/data/good (scenes that render) and tests/data/bad (one defect per file).

set(icvk_render_dir "${CMAKE_CURRENT_BINARY_DIR}/cli-render")
set(icvk_data "${CMAKE_CURRENT_SOURCE_DIR}/data")
set(icvk_bad "${icvk_data}/bad")
set(icvk_good "${icvk_data}/good")
# Every render is tiny, so that each test takes well under a second on lavapipe.
set(icvk_tiny --resolution 16x16 --spp 1)

# icvk_render_test(NAME [LABEL gpu|core] [RC code|error] [ARGS ...] [REGEX re] [STDOUT_REGEX re]
#                  [STDERR_REGEX re] [NOT_REGEX re] [FILES ...] [MKDIRS ...] [CWD dir]
#                  [JSON file JSON_CHECKS ...])
# Runs `icvk render ARGS` and checks it as cli/run_render.cmake describes. RC defaults to 0,
# LABEL to gpu.
function(icvk_render_test name)
  cmake_parse_arguments(PARSE_ARGV 1 T "" "LABEL;RC;REGEX;STDOUT_REGEX;STDERR_REGEX;NOT_REGEX;CWD;JSON"
                        "ARGS;FILES;MKDIRS;JSON_CHECKS")
  if(T_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "icvk_render_test(${name}): unexpected arguments ${T_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT T_LABEL)
    set(T_LABEL gpu)
  endif()
  if("${T_RC}" STREQUAL "")
    set(T_RC 0)
  endif()
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} "-DEXE=$<TARGET_FILE:icvk>" "-DARGS=render;${T_ARGS}"
                   "-DWORKDIR=${icvk_render_dir}/${name}" "-DRC=${T_RC}" "-DCWD=${T_CWD}"
                   "-DREGEX=${T_REGEX}" "-DSTDOUT_REGEX=${T_STDOUT_REGEX}" "-DSTDERR_REGEX=${T_STDERR_REGEX}"
                   "-DNOT_REGEX=${T_NOT_REGEX}" "-DFILES=${T_FILES}" "-DMKDIRS=${T_MKDIRS}"
                   "-DJSON=${T_JSON}" "-DJSON_CHECKS=${T_JSON_CHECKS}"
                   -P ${CMAKE_CURRENT_LIST_DIR}/run_render.cmake)
  set(env ${ICVK_TEST_ENV})
  if(T_LABEL STREQUAL "core")
    list(APPEND env "VK_DRIVER_FILES=/nonexistent/icd.json")
  endif()
  set_tests_properties(${name} PROPERTIES LABELS ${T_LABEL} ENVIRONMENT "${env}")
endfunction()

# A bad input: exits 1 with a message matching REGEX, before any Vulkan use, writing nothing.
function(icvk_render_rejects name regex)
  icvk_render_test(${name} LABEL core RC 1 REGEX "${regex}" ARGS ${ARGN})
endfunction()

# A bad command line: CLI11 rejects it (its own exit code, not 0) with a message matching REGEX.
function(icvk_render_usage_error name regex)
  icvk_render_test(${name} LABEL core RC error REGEX "${regex}" ARGS ${ARGN})
endfunction()

# --- Scene files that cannot be read -------------------------------------------------------------
icvk_render_rejects(cli.render.missing_scene_file "data/no-such-scene\\.json: no such file"
                    ${icvk_data}/no-such-scene.json ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.missing_obj_file "data/no-such-mesh\\.obj: no such file"
                    ${icvk_data}/no-such-mesh.obj ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.unknown_scene_name "no scene named 'no-such-scene'; looked for:.*no-such-scene\\.json"
                    no-such-scene ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.unsupported_scene_type "mtl_albedo_range\\.mtl: unsupported scene file type '\\.mtl' \\(expected \\.json, \\.obj, \\.gltf or \\.glb\\)"
                    ${icvk_bad}/mtl_albedo_range.mtl ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.scene_is_a_directory "data/good: not a file" ${icvk_good} ${icvk_tiny} -o out.exr)
icvk_render_usage_error(cli.render.scene_required "SCENE is required")

# --- Bad JSON ------------------------------------------------------------------------------------
icvk_render_rejects(cli.render.malformed_json "bad/malformed\\.json: parse error at line 4, column 3"
                    ${icvk_bad}/malformed.json ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.empty_json "bad/empty\\.json: parse error at line 1, column 1"
                    ${icvk_bad}/empty.json ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.duplicate_json_key "bad/duplicate_key\\.json: sky: duplicate key"
                    ${icvk_bad}/duplicate_key.json ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.unknown_key "bad/unknown_key\\.json: materials\\.white\\.albdo: unknown key \\(expected one of: type, albedo, emission\\)"
                    ${icvk_bad}/unknown_key.json ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.wrong_type "bad/wrong_type\\.json: camera\\.fov: must be a number, got a string"
                    ${icvk_bad}/wrong_type.json ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.albedo_out_of_range "bad/albedo_range\\.json: materials\\.white\\.albedo: must be in \\[0, 1\\], got 1\\.5"
                    ${icvk_bad}/albedo_range.json ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.fov_out_of_range "bad/fov_range\\.json: camera\\.fov: must be in \\(0, 180\\), got 200"
                    ${icvk_bad}/fov_range.json ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.json_number_overflow "bad/number_overflow\\.json: .*1e999"
                    ${icvk_bad}/number_overflow.json ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.json_missing_obj "bad/missing_obj\\.json: meshes\\[0\\]\\.file: cannot open 'no-such-mesh\\.obj' \\(resolved to [^)]*bad/no-such-mesh\\.obj\\)"
                    ${icvk_bad}/missing_obj.json ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.json_malformed_obj "bad/malformed_obj_in_scene\\.json: meshes\\[0\\]\\.file: [^ ]*bad/malformed\\.obj: line 3: "
                    ${icvk_bad}/malformed_obj_in_scene.json ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.json_zero_triangles "bad/no_triangles\\.json: no triangles"
                    ${icvk_bad}/no_triangles.json ${icvk_tiny} -o out.exr)
# Given by a bare relative name, so the JSON's directory is empty: "file": "" must still be an
# error about the scene file, not a std::filesystem exception.
icvk_render_test(cli.render.json_empty_mesh_file_name LABEL core RC 1 CWD ${icvk_bad}
                 REGEX "^ *icvk: error: empty_file_name\\.json: meshes\\[0\\]\\.file: empty file name"
                 ARGS empty_file_name.json ${icvk_tiny} -o ${icvk_render_dir}/cli.render.json_empty_mesh_file_name/out.exr)
# 100000 nested arrays in 200 kB: rejected quickly and in bounded memory.
add_test(NAME cli.render.json_deeply_nested
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/deep_json.sh $<TARGET_FILE:icvk> ${icvk_render_dir}/cli.render.json_deeply_nested)
set_tests_properties(cli.render.json_deeply_nested PROPERTIES LABELS core
                     ENVIRONMENT "${ICVK_TEST_ENV};VK_DRIVER_FILES=/nonexistent/icd.json")

# --- Bad OBJ and MTL -----------------------------------------------------------------------------
icvk_render_rejects(cli.render.malformed_obj "bad/malformed\\.obj: line 3: face has 2 corners, needs at least 3"
                    ${icvk_bad}/malformed.obj ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.obj_bad_number "bad/bad_number\\.obj: line 3: 'zero' is not a number"
                    ${icvk_bad}/bad_number.obj ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.obj_missing_mtl "bad/missing_mtl\\.obj: line 1: cannot open material library 'no-such-library\\.mtl'"
                    ${icvk_bad}/missing_mtl.obj ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.obj_unknown_material "bad/unknown_material\\.obj: line 5: usemtl 'lamb': no such material"
                    ${icvk_bad}/unknown_material.obj ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.obj_zero_triangles "bad/no_triangles\\.obj: no triangles"
                    ${icvk_bad}/no_triangles.obj ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.obj_all_degenerate "bad/all_degenerate\\.obj: no triangles \\(all 1 were degenerate\\)"
                    ${icvk_bad}/all_degenerate.obj ${icvk_tiny} -o out.exr)
# No light at all is not an error: the image is black (tests/gpu/hard_case_test.cpp checks it is 0).
icvk_render_test(cli.render.obj_no_light_renders ARGS ${icvk_good}/no_light.obj ${icvk_tiny} -o out.exr --stats
                 FILES out.exr STDOUT_REGEX "features +none")
icvk_render_rejects(cli.render.obj_nan_vertex "bad/nan_vertex\\.obj: line 4: 'nan' is not a finite number"
                    ${icvk_bad}/nan_vertex.obj ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.obj_overflow_vertex "bad/overflow_vertex\\.obj: line 4: '1e39' is not a finite number"
                    ${icvk_bad}/overflow_vertex.obj ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.mtl_albedo_out_of_range "bad/mtl_albedo_range\\.mtl: material 'lamp': Kd must be in \\[0, 1\\], got \\(2, 2, 2\\)"
                    ${icvk_bad}/mtl_albedo_range.obj ${icvk_tiny} -o out.exr)
# A colour that is not a number must be an error naming the MTL file, not silently 0.
icvk_render_rejects(cli.render.mtl_nan_albedo "bad/nan_albedo\\.mtl: .*Kd"
                    ${icvk_bad}/nan_albedo.obj ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.mtl_non_numeric_emission "bad/word_emission\\.mtl: .*Ke"
                    ${icvk_bad}/word_emission.obj ${icvk_tiny} -o out.exr)

# --- Bad options ---------------------------------------------------------------------------------
icvk_render_usage_error(cli.render.resolution_zero "--resolution: resolution '0x0' is not WxH with W and H in \\[1, 16384\\]"
                        cornell-box --resolution 0x0 --spp 1 -o out.exr)
icvk_render_usage_error(cli.render.resolution_huge "--resolution: resolution '100000x100000' is not WxH"
                        cornell-box --resolution 100000x100000 --spp 1 -o out.exr)
icvk_render_usage_error(cli.render.resolution_malformed "--resolution: resolution '16x' is not WxH"
                        cornell-box --resolution 16x --spp 1 -o out.exr)
icvk_render_usage_error(cli.render.spp_zero "--spp: Value 0 not in range 1 to 1000000"
                        cornell-box --resolution 16x16 --spp 0 -o out.exr)
icvk_render_usage_error(cli.render.method_unknown "--method: bogus not in .pt,direct."
                        cornell-box ${icvk_tiny} --method bogus -o out.exr)
icvk_render_usage_error(cli.render.exposure_nan "--exposure: exposure 'nan' is not a number in \\[-64, 64\\]"
                        cornell-box ${icvk_tiny} --exposure nan -o out.png)

# --- Outputs that cannot be written: refused before the scene is loaded or anything rendered -----
icvk_render_test(cli.render.unwritable_output LABEL core RC 1
                 REGEX "/nonexistent-dir/x\\.exr: cannot write: No such file or directory" NOT_REGEX "render +[0-9]+/[0-9]+ spp"
                 ARGS cornell-box ${icvk_tiny} -o /nonexistent-dir/x.exr)
# The scene is malformed too, but the output is what gets reported: it is checked first.
icvk_render_test(cli.render.unwritable_output_checked_before_load LABEL core RC 1
                 REGEX "/nonexistent-dir/x\\.exr: cannot write" NOT_REGEX "parse error"
                 ARGS ${icvk_bad}/malformed.json ${icvk_tiny} -o /nonexistent-dir/x.exr)
icvk_render_rejects(cli.render.unwritable_stats_json "/nonexistent-dir/stats\\.json: cannot write: No such file or directory"
                    cornell-box ${icvk_tiny} -o out.exr --stats-json /nonexistent-dir/stats.json)
icvk_render_test(cli.render.output_is_a_directory LABEL core RC 1 MKDIRS out.exr
                 REGEX "out\\.exr: cannot write: Is a directory" ARGS cornell-box ${icvk_tiny} -o out.exr)
icvk_render_rejects(cli.render.unknown_output_extension "x\\.bmp: unknown output format '\\.bmp' \\(expected \\.exr or \\.png\\)"
                    cornell-box ${icvk_tiny} -o x.bmp)
icvk_render_rejects(cli.render.no_output_extension "x: unknown output format '' \\(expected \\.exr or \\.png\\)"
                    cornell-box ${icvk_tiny} -o x)

# --- Renders that work ---------------------------------------------------------------------------
icvk_render_test(cli.render.cornell_box_exr ARGS cornell-box ${icvk_tiny} -o out.exr FILES out.exr)
icvk_render_test(cli.render.cornell_box_png ARGS cornell-box ${icvk_tiny} -o out.png FILES out.png)
icvk_render_test(cli.render.default_output_name ARGS cornell-box ${icvk_tiny} FILES cornell-box.exr)
icvk_render_test(cli.render.stats ARGS cornell-box ${icvk_tiny} -o out.exr --stats FILES out.exr
                 STDOUT_REGEX "scene +cornell-box .*triangles +36 .*features +emissive-triangles.*resolution +16x16 .*spp +1 of 1 .*Mrays/s")
icvk_render_test(cli.render.stats_json ARGS cornell-box ${icvk_tiny} -o out.exr --stats-json stats.json
                 FILES out.exr stats.json NOT_REGEX "GPU time" JSON stats.json
                 JSON_CHECKS scene=cornell-box triangles=36 features:ARRAY settings.method=pt settings.width=16
                             settings.height=16 settings.spp=1 samples_done=1 interrupted=OFF passes:ARRAY
                             rays:NUMBER mrays_per_s:NUMBER gpu_ms:NUMBER wall_ms:NUMBER)
# A bare OBJ, its light a Ke material, framed by the automatic camera; output named after it.
icvk_render_test(cli.render.bare_obj_auto_camera ARGS ${icvk_good}/lamp.obj ${icvk_tiny} --stats FILES lamp.exr
                 STDOUT_REGEX "scene +lamp .*triangles +4 .*features +emissive-triangles")
# No options at all: the scene's own camera and settings (16x16, 1 spp, max depth 2).
icvk_render_test(cli.render.scene_settings ARGS ${icvk_good}/panel.json --stats-json stats.json
                 FILES panel.exr stats.json JSON stats.json
                 JSON_CHECKS scene=panel settings.width=16 settings.height=16 settings.spp=1 settings.max_depth=2)
icvk_render_test(cli.render.degenerate_triangle_dropped ARGS ${icvk_good}/degenerate.obj ${icvk_tiny} --stats
                 FILES degenerate.exr STDERR_REGEX "good/degenerate\\.obj: dropped 1 degenerate" STDOUT_REGEX "triangles +2 ")
icvk_render_test(cli.render.quiet ARGS ${icvk_good}/degenerate.obj ${icvk_tiny} -q FILES degenerate.exr
                 NOT_REGEX "dropped|spp")
icvk_render_test(cli.render.method_direct ARGS cornell-box ${icvk_tiny} --method direct -o out.exr --stats-json stats.json
                 FILES out.exr stats.json JSON stats.json JSON_CHECKS settings.method=direct samples_done=1)
icvk_render_test(cli.render.backend_cpu LABEL core ARGS cornell-box --resolution 8x8 --spp 1 --backend cpu -o out.exr --stats
                 FILES out.exr STDOUT_REGEX "device +cpu .*resolution +8x8 .*spp +1 of 1")
# A bare scene name finds the named scene even where the current directory holds a directory of
# that name (as assets/scenes does: cornell-box/ holds the box's OBJ).
icvk_render_test(cli.render.scene_name_beside_directory MKDIRS cornell-box ARGS cornell-box ${icvk_tiny}
                 FILES cornell-box.exr)

# --- Ctrl-C --------------------------------------------------------------------------------------
add_test(NAME cli.render.interrupt_writes_partial_image
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/interrupt_render.sh $<TARGET_FILE:icvk>
                 ${icvk_render_dir}/cli.render.interrupt_writes_partial_image)
set_tests_properties(cli.render.interrupt_writes_partial_image PROPERTIES LABELS gpu ENVIRONMENT "${ICVK_TEST_ENV}")

# Images past one dispatch row of workgroups (65535 x 64 pixels) render: the grid goes 2D.
icvk_render_test(cli.render.more_pixels_than_one_dispatch_row ARGS sky-plane --resolution 2100x2000 --spp 1 --method direct
                 -o out.png --stats-json stats.json FILES out.png stats.json JSON stats.json JSON_CHECKS samples_done=1)
# Past what a storage buffer may span on lavapipe (128 MiB): a clear error before anything runs.
icvk_render_test(cli.render.resolution_beyond_device_buffers RC 1
                 REGEX "resolution 4096x4096 needs 256 MiB per image buffer, more than the 128 MiB"
                 ARGS furnace --resolution 4096x4096 --spp 1 -o out.exr)
# The same seed twice gives the same file, byte for byte (the image and its header).
add_test(NAME cli.render.same_seed_same_file
         COMMAND bash -c "set -e; d='${icvk_render_dir}/cli.render.same_seed_same_file'; rm -rf \"$d\"; mkdir -p \"$d\"; cd \"$d\"
                          for f in a b; do '$<TARGET_FILE:icvk>' -q render cornell-box --resolution 24x24 --spp 3 --seed 5 -o $f.exr; done
                          cmp a.exr b.exr")
set_tests_properties(cli.render.same_seed_same_file PROPERTIES LABELS gpu ENVIRONMENT "${ICVK_TEST_ENV}" TIMEOUT 300)

# --- The irradiance cache (--method ic) ---------------------------------------------------------
set(icvk_ic cornell-box --method ic --resolution 24x24 --spp 1 --ic-rays 64)
icvk_render_test(cli.render.ic_stats ARGS ${icvk_ic} -o out.exr --stats FILES out.exr
                 STDOUT_REGEX "method +ic.*ic records .*cache +ward metric, a = 0.4, 5x13 strata, gradients.*cache level.*records +[1-9][0-9]* .*rays/record.*fallback +[0-9]+ of [0-9]+ surface pixels")
icvk_render_test(cli.render.ic_stats_json ARGS ${icvk_ic} --ic-metric tl --no-gradients -o out.exr --stats-json s.json
                 FILES out.exr s.json JSON s.json
                 JSON_CHECKS settings.method=ic ic.metric=tl ic.gradients=OFF ic.records:NUMBER ic.levels:ARRAY
                             ic.gather_rays:NUMBER ic.fallback_pixels:NUMBER ic.host_passes:ARRAY)
icvk_render_test(cli.render.ic_every_switch ARGS ${icvk_ic} --no-neighbor-clamp --no-behind-test --no-normal-limit
                 --no-gradient-limit --no-gradient-cap --no-world-clamp --no-screen-clamp --ic-min-px 2 --ic-max-px 8
                 --bounces 2 --ic-accuracy 0.5 -o out.exr FILES out.exr)
icvk_render_test(cli.render.ic_cache_direct ARGS ${icvk_ic} --ic-cache-direct -o out.png FILES out.png)
icvk_render_test(cli.render.ic_neighbor_clamp ARGS ${icvk_ic} --neighbor-clamp --stats -o out.exr FILES out.exr
                 STDOUT_REGEX "records +[1-9][0-9]* \\([0-9]+ neighbour-clamped\\)")
icvk_render_rejects(cli.render.ic_accuracy_zero "--ic-accuracy 0.000000 is not in \\(0, 1\\]" ${icvk_ic} --ic-accuracy 0 -o out.exr)
icvk_render_rejects(cli.render.ic_accuracy_nan "--ic-accuracy nan is not in \\(0, 1\\]" ${icvk_ic} --ic-accuracy nan -o out.exr)
icvk_render_rejects(cli.render.rc_min_view_cos_one "--rc-min-view-cos 1.000000 is not in \\[0, 1\\)" ${icvk_ic} --rc-min-view-cos 1 -o out.exr)
icvk_render_rejects(cli.render.ic_rays_too_many "--ic-rays 5000 is not in \\[6, 1600\\]" cornell-box --method ic ${icvk_tiny} --ic-rays 5000 -o out.exr)
icvk_render_rejects(cli.render.ic_min_above_max "--ic-min-px 10.000000 is larger than --ic-max-px 5.000000"
                    ${icvk_ic} --ic-min-px 10 --ic-max-px 5 -o out.exr)
icvk_render_rejects(cli.render.ic_cpu_backend "--method ic runs on the GPU only" ${icvk_ic} --backend cpu -o out.exr)
icvk_render_usage_error(cli.render.ic_metric_unknown "--ic-metric: bogus not in .ward,tl." ${icvk_ic} --ic-metric bogus)
icvk_render_usage_error(cli.render.ic_bounces_zero "--bounces: Value 0 not in range 1 to 64" ${icvk_ic} --bounces 0)
# Hessian error control (issue #6): a budget render states what it searched; misused options are errors.
icvk_render_test(cli.render.ic_hessian_budget_json ARGS ${icvk_ic} --ic-metric hessian --ic-records 150 --stats -o out.png
                 --png-layer records --stats-json s.json FILES out.png s.json JSON s.json
                 STDOUT_REGEX "budget +150 records asked"
                 JSON_CHECKS ic.metric=hessian ic.hessian=occlusion ic.budget=150 ic.budget_tries:NUMBER ic.error:NUMBER)
# Radiance records (the glossy box) under a Hessian record budget: the search traces each try afresh.
icvk_render_test(cli.render.rc_hessian_budget_json ARGS cornell-glossy --method ic --resolution 24x24 --spp 1 --ic-rays 64
                 --rc-order 2 --ic-metric hessian --ic-records 150 --stats -o out.exr --stats-json s.json FILES out.exr s.json
                 JSON s.json STDOUT_REGEX "budget +150 records asked"
                 JSON_CHECKS ic.budget=150 ic.rc_order=2 ic.budget_tries:NUMBER ic.rc_pixels:NUMBER)
icvk_render_rejects(cli.render.ic_hessian_options_need_the_metric "--hessian, --ic-error and --ic-max-aspect need --ic-metric hessian"
                    ${icvk_ic} --ic-error 1e-3 -o out.exr)
icvk_render_rejects(cli.render.ic_triangles_need_the_occlusion_mesh "--ic-gradient triangles needs the occlusion Hessian"
                    ${icvk_ic} --ic-metric hessian --hessian geometric --ic-gradient triangles -o out.exr)
icvk_render_rejects(cli.render.ic_second_order_needs_gradients "--second-order extrapolates with the gradients"
                    ${icvk_ic} --ic-metric hessian --second-order --no-gradients -o out.exr)
icvk_render_test(cli.render.ic_budget_beyond_the_image RC 1 REGEX "--ic-records 1000 is more than this render can make \\(576"
                 ARGS ${icvk_ic} --ic-records 1000 -o out.exr)
icvk_render_rejects(cli.render.png_layer_needs_png "--png-layer records needs a .png output" ${icvk_ic} --png-layer records -o out.exr)
add_test(NAME cli.render.ic_interrupt_writes_partial_cache
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/interrupt_ic_render.sh $<TARGET_FILE:icvk>
                 ${icvk_render_dir}/cli.render.ic_interrupt_writes_partial_cache)
set_tests_properties(cli.render.ic_interrupt_writes_partial_cache PROPERTIES LABELS gpu ENVIRONMENT "${ICVK_TEST_ENV}")

# Participating media (docs/media.md): the volume layer, and the methods that do not render media yet.
icvk_render_test(cli.render.media_volume_png ARGS fog-room ${icvk_tiny} -o fog.png --png-layer volume --stats
                 STDOUT_REGEX "features +emissive-triangles \\(2\\), media \\(1\\).*passes/pathtrace_media" FILES fog.png)
icvk_render_test(cli.render.media_grid_stats ARGS cloud ${icvk_tiny} -o cloud.exr --stats
                 STDOUT_REGEX "media \\(1, 1 with a density grid\\)" FILES cloud.exr)
icvk_render_test(cli.render.volume_layer_needs_media RC 1 ARGS cornell-box ${icvk_tiny} -o box.png --png-layer volume
                 REGEX "--png-layer volume: this render has no such layer")
icvk_render_test(cli.render.media_refused_by_direct RC 1 ARGS fog-room ${icvk_tiny} --method direct -o fog.exr
                 REGEX "fog-room.json: the scene has participating media, which --method direct does not render yet \\(--method pt, --method ic do\\)")
# --method ic on a scene with media: volumetric radiance records, and what they cost in the stats.
icvk_render_test(cli.render.media_ic_volume_records ARGS fog-room ${icvk_tiny} --method ic --ic-rays 32 -o fog.exr --stats
                 STDOUT_REGEX "volumetric radiance records, a = 0.4, 32 samples per record.*records +[1-9][0-9]* volume records: [0-9.]+ KiB.*passes/vc_gather.*passes/vc_march"
                 FILES fog.exr)
