#!/usr/bin/env bash
# Configures, builds and runs every test (ctest labels: core = CPU only, gpu = needs Vulkan).
# GPU tests run on lavapipe unless VK_DRIVER_FILES already names another driver.
#   scripts/test.sh                 all tests
#   scripts/test.sh -L core         only the CPU tests (any extra arguments go to ctest)
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=${ICVK_BUILD_DIR:-build}
jobs=${ICVK_JOBS:-$(nproc)}
werror=${ICVK_WERROR:-OFF}  # .ci/run sets ON: warnings in project code fail CI

export VK_DRIVER_FILES=${VK_DRIVER_FILES:-/usr/share/vulkan/icd.d/lvp_icd.$(uname -m).json}
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
export MESA_SHADER_CACHE_DIR=$PWD/$build_dir/mesa-shader-cache

cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DICVK_WERROR=$werror
cmake --build "$build_dir" -j "$jobs"
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" --timeout 600 "$@"
