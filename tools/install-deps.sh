#!/usr/bin/env bash
# Installs facet's build and test dependencies from Debian 12's archive.
# Idempotent; needs root (or sudo). Safe to run on a fresh machine.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libxsimd-dev xtl-dev libtbb-dev libglm-dev
  doctest-dev libbenchmark-dev
  nlohmann-json3-dev libtinyobjloader-dev libstb-dev libcli11-dev
  gnuplot-nox libosmesa6-dev
  libsdl2-dev xvfb xauth  # the interactive viewer (tools/viewer) and its test under a virtual X server
  clang-14 libclang-rt-14-dev  # the libFuzzer targets (tools/fuzz.sh); the build itself is GCC
  g++-aarch64-linux-gnu qemu-user  # the NEON build and its tests (cmake/aarch64-linux-gnu.cmake)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${missing[*]}"
