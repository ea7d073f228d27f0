#!/usr/bin/env bash
# Runs radiosity-bake over every .gltf and .glb under a directory (files written by other tools)
# and reports, per file, "baked" or the one-line refusal. Exits non-zero when any bake dies of a
# signal or prints more than one error line: bad input must give one clear line, never a crash.
#
# Usage: scripts/check_wild_gltf.sh DIR [BAKE_EXECUTABLE]
#   BAKE_EXECUTABLE defaults to build/release/bin/radiosity-bake. Each bake is kept short
#   (--max-shots 20, --max-edge from the scene's size) since only the loading is in question.
set -u
dir=${1:?usage: check_wild_gltf.sh DIR [BAKE_EXECUTABLE]}
bake=${2:-build/release/bin/radiosity-bake}
[ -x "$bake" ] || { echo "check_wild_gltf.sh: no executable at $bake; build it or pass its path" >&2; exit 2; }
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

failures=0
count=0
while IFS= read -r -d '' file; do
  count=$((count + 1))
  timeout 300 "$bake" "$file" --quiet --max-shots 20 --hemicube 32 \
    --out-elements "$scratch/elements.csv" 2>"$scratch/stderr" >/dev/null
  status=$?
  errors=$(grep -c 'error:' "$scratch/stderr")
  if [ "$status" -eq 0 ]; then
    echo "baked    $file"
  elif [ "$status" -gt 128 ] || [ "$status" -eq 124 ]; then
    echo "CRASHED  $file (exit $status): $(tail -n 1 "$scratch/stderr")"
    failures=$((failures + 1))
  else
    echo "refused  $file: $(sed 's/^radiosity-bake: error: //' "$scratch/stderr" | head -n 1)"
  fi
  if [ "$errors" -gt 1 ]; then
    echo "  ^ printed $errors error lines, not one"
    failures=$((failures + 1))
  fi
done < <(find "$dir" -type f \( -iname '*.gltf' -o -iname '*.glb' \) -print0 | sort -z)

echo "$count file(s), $failures problem(s)"
[ "$failures" -eq 0 ]
