#!/usr/bin/env bash
# Installs the Debian 12 packages this project builds and tests with, and only those missing.
# Idempotent: a second run installs nothing and does not touch the network.
#   --bench   also gnuplot, which scripts/plot_bench.py draws the benchmark plots with
#   --fuzz    also clang and its runtimes (libFuzzer, ASan, UBSan), for the `fuzz` preset
set -euo pipefail

packages=(
  cmake g++ make pkg-config python3
  libglfw3-dev libglm-dev libosmesa6-dev libegl-dev libimgui-dev libtinygltf-dev
  nlohmann-json3-dev libstb-dev python3-glad libgtest-dev libbenchmark-dev
  libgl1-mesa-dri libegl-mesa0 libglx-mesa0 xvfb xauth
)
for argument in "$@"; do
  case "$argument" in
    --bench) packages+=(gnuplot-nox) ;;
    --fuzz) packages+=(clang libclang-rt-dev) ;;
    *) echo "install-deps: unknown option $argument (--bench or --fuzz)" >&2; exit 2 ;;
  esac
done

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  sudo_cmd=(sudo)
fi
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq "${missing[@]}"
