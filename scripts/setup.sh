#!/usr/bin/env bash
# Installs everything icvk needs to build, test and run, from Debian 12 (bookworm) packages.
# Idempotent: packages already present are left alone, and apt-get is skipped when nothing is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
  glslc glslang-tools spirv-tools
  libglm-dev libglfw3-dev libimgui-dev libopenexr-dev xvfb xauth libxtst6
  libgtest-dev libgmock-dev
  libcli11-dev nlohmann-json3-dev libtinyobjloader-dev libtinygltf-dev libstb-dev
  libopenvdb-dev  # heterogeneous media: density grids (src/scene/vdb_reader.cpp)
  python3 python3-matplotlib
  clang-14 libfuzzer-14-dev libclang-rt-14-dev  # scripts/fuzz.sh: libFuzzer, ASan, UBSan
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$' || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo=()
if [ "$(id -u)" -ne 0 ]; then
  if ! command -v sudo >/dev/null; then
    echo "setup: installing packages needs root; run this script as root, or install sudo" >&2
    exit 1
  fi
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
