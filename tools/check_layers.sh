#!/usr/bin/env bash
# Checks that includes between lib/ folders point one way: down the layer order written in
# docs/design.md section 8. Each folder lists the folders it may include from (besides
# itself and the public headers in include/facet/); anything else fails, naming the file,
# the line and the include. The fast renderer's public header (facet/renderer.hpp) is for
# lib/renderer only: the stages below it take their vocabulary from lower layers.
# Usage: tools/check_layers.sh [REPO]      (run by ctest as test_layers)
set -euo pipefail
repo="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
cd "$repo"

declare -A allowed=(
  # shared vocabulary, lowest first
  [base]=""
  [scene]="base"
  [simd]="base"
  [shading]="base simd"
  [records]="base"
  # the fast path's stages, in pipeline order, then the per-ISA kernel table and the renderer
  [geometry]="base simd shading records"
  [binning]="base records"
  [tile]="base simd shading records binning"
  [resolve]="base records"
  [kernels]="base simd shading records geometry binning tile"
  [renderer]="base simd shading records geometry binning tile resolve kernels"
  # the references and tools beside the fast path: they share only the lowest layers
  [reference]="base scene"
  [raytrace]="base scene reference"
  [compare]="base"
  [io]="base scene"
)

status=0
for dir in lib/*/; do
  layer=$(basename "$dir")
  if [[ -z "${allowed[$layer]+set}" ]]; then
    echo "check_layers: lib/$layer is not in the layer table (tools/check_layers.sh, docs/design.md section 8)"
    status=1
    continue
  fi
  while IFS=: read -r file line text; do
    target=$(sed -E 's/.*#include "([^"]+)".*/\1/' <<<"$text")
    case "$target" in
      facet/renderer.hpp)
        [[ "$layer" == renderer ]] && continue
        echo "$file:$line: includes $target: only lib/renderer may (lower layers use facet/isa.hpp and their own headers)"
        status=1
        continue ;;
      facet/*) continue ;;
    esac
    folder=${target%%/*}
    [[ "$folder" == "$layer" ]] && continue
    if [[ " ${allowed[$layer]} " != *" $folder "* ]]; then
      echo "$file:$line: includes $target: lib/$layer may include only from: ${allowed[$layer]:-(nothing below it)}"
      status=1
    fi
  done < <(grep -rn --include='*.hpp' --include='*.cpp' --include='*.def' -E '^[[:space:]]*#[[:space:]]*include "' "$dir" || true)
done
if [[ $status -eq 0 ]]; then echo "check_layers: every include in lib/ points down the layer order"; fi
exit $status
