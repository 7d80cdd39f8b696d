# The fuzz harnesses (docs/reliability.md), one per input parser. Each is built two ways:
#  - ICVK_FUZZ=ON (scripts/fuzz.sh, clang): linked with libFuzzer, ASan and UBSan, as icvk_fuzz_<name>;
#  - always: linked with replay_main.cpp as icvk_replay_<name>, which the test fuzz.replay.<name>
#    runs over the committed seed corpus and every regression input (a crash the fuzzer found).
set(icvk_fuzz_harnesses scene_json obj cache_file reference_header gltf)

add_library(icvk_fuzz_support STATIC fuzz_support.cpp)
target_include_directories(icvk_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(icvk_fuzz_support PUBLIC icvk_core)
icvk_warnings(icvk_fuzz_support)

foreach(name IN LISTS icvk_fuzz_harnesses)
  add_executable(icvk_replay_${name} ${name}_fuzz.cpp replay_main.cpp)
  target_link_libraries(icvk_replay_${name} PRIVATE icvk_fuzz_support)
  icvk_warnings(icvk_replay_${name})
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  add_test(NAME fuzz.replay.${name} COMMAND icvk_replay_${name} ${inputs})
  set_tests_properties(fuzz.replay.${name} PROPERTIES LABELS core TIMEOUT 300)

  if(ICVK_FUZZ)
    add_executable(icvk_fuzz_${name} ${name}_fuzz.cpp)
    target_link_libraries(icvk_fuzz_${name} PRIVATE icvk_fuzz_support)
    target_link_options(icvk_fuzz_${name} PRIVATE -fsanitize=fuzzer)
    icvk_warnings(icvk_fuzz_${name})
  endif()
endforeach()
