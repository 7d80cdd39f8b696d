#!/usr/bin/env bash
# Configures, builds and runs every test (ctest labels: core = CPU only, gpu = needs Vulkan).
# GPU tests run on lavapipe unless VK_DRIVER_FILES already names another driver.
#   scripts/test.sh                 all tests
#   scripts/test.sh -L core         only the CPU tests (any extra arguments go to ctest)
#   scripts/test.sh --sanitize      all tests again in an ASan + UBSan build (build-sanitize/): any
#                                   sanitizer report fails its test (docs/reliability.md)
set -euo pipefail
cd "$(dirname "$0")/.."

sanitize=OFF
if [ "${1:-}" = "--sanitize" ]; then
  sanitize=ON
  shift
fi
build_dir=${ICVK_BUILD_DIR:-build}
jobs=${ICVK_JOBS:-$(nproc)}
werror=${ICVK_WERROR:-OFF}  # .ci/run sets ON: warnings in project code fail CI
if [ $sanitize = ON ]; then
  build_dir=${ICVK_BUILD_DIR:-build-sanitize}
  # Leaks are findings too (tests/CMakeLists.txt turns leak checking off for the gpu tests only:
  # the driver's allocations outlive its unloading, with stacks nothing can name).
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  export ICVK_SANITIZED=1  # tests that cap virtual memory (ASan reserves terabytes of it) skip the cap
fi

export VK_DRIVER_FILES=${VK_DRIVER_FILES:-/usr/share/vulkan/icd.d/lvp_icd.$(uname -m).json}
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
export MESA_SHADER_CACHE_DIR=$PWD/$build_dir/mesa-shader-cache

cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DICVK_WERROR=$werror -DICVK_SANITIZE=$sanitize
cmake --build "$build_dir" -j "$jobs"
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" --timeout 600 "$@"
