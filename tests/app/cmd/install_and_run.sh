#!/usr/bin/env bash
# Installs the build into a fresh prefix and runs both programs from there, from a folder that is
# neither the source nor the build tree: the bake on the installed Cornell box, and the viewer on
# its default scene, which it must find under the prefix. Then checks that neither stripped
# binary holds the source tree's path.
# Usage: install_and_run.sh BUILD_DIR SOURCE_DIR XVFB_RUN
set -euo pipefail
build=$1 source=$2 xvfb=$3
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" --strip >/dev/null
for file in bin/radiosity-bake bin/radiosity-viewer share/radiosity/assets/cornell_box.gltf; do
  [ -e "$prefix/$file" ] || { echo "not installed: $file" >&2; exit 1; }
done
cd "$prefix"
bin/radiosity-bake share/radiosity/assets/cornell_box.gltf --width 64 --quiet --out-png bake.png
"$xvfb" -a -s '-screen 0 800x600x24' bin/radiosity-viewer --width 320 --height 240 --frames 5 \
  --screenshot viewer.png
for picture in bake.png viewer.png; do
  [ "$(head -c 8 "$picture" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] ||
    { echo "$picture is not a PNG" >&2; exit 1; }
done
if grep -q -F "$source" bin/radiosity-bake bin/radiosity-viewer; then
  echo "a binary holds the source path $source" >&2
  exit 1
fi
echo "installed and ran from $prefix"
