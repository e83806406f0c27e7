#!/usr/bin/env bash
# Checks that includes between lib/ folders point one way: down the layer order written in
# docs/design.md section 8. Each folder lists the folders it may include from (besides
# itself and the public headers in include/facet/); anything else fails, naming the file,
# the line and the include. The fast renderer's public header (facet/renderer.hpp) is for
# lib/renderer only: the stages below it take their vocabulary from lower layers.
# Each folder also belongs to one library (core facet, facet_reference, facet_io; CMake
# builds them from the same lists) and may include the public headers of its library and
# of the libraries below it only, so that the core never needs facet_reference or facet_io.
# Usage: tools/check_layers.sh [REPO]      (run by ctest as test_layers)
set -euo pipefail
repo="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
cd "$repo"

declare -A allowed=(
  # shared vocabulary, lowest first
  [base]=""
  [scene]="base"
  [builtin]="base scene"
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
  # the C API over the public C++ headers (it includes no lib/ folder)
  [capi]=""
  # the references and tools beside the fast path: they share only the lowest layers
  [reference]="base scene"
  [raytrace]="base scene reference"
  [compare]="base"
  [io]="base scene builtin"
)

# The library each folder is built into, lowest first; and the public headers that are not
# the core's (every other include/facet/ header is core).
libraries=(core reference io)
declare -A folder_library=(
  [base]=core [scene]=core [simd]=core [shading]=core [records]=core [geometry]=core
  [binning]=core [tile]=core [resolve]=core [kernels]=core [renderer]=core [capi]=core
  [builtin]=reference [reference]=reference [raytrace]=reference [compare]=reference
  [io]=io
)
declare -A header_library=(
  [builtin_scenes.hpp]=reference [reference.hpp]=reference [raytrace.hpp]=reference
  [compare.hpp]=reference [io.hpp]=io
)
rank() {  # position of library $1 in the order above
  local i
  for i in "${!libraries[@]}"; do [[ "${libraries[$i]}" == "$1" ]] && echo "$i" && return; done
  echo 99
}

status=0
for dir in lib/*/; do
  layer=$(basename "$dir")
  if [[ -z "${allowed[$layer]+set}" ]]; then
    echo "check_layers: lib/$layer is not in the layer table (tools/check_layers.sh, docs/design.md section 8)"
    status=1
    continue
  fi
  if [[ -z "${folder_library[$layer]+set}" ]]; then
    echo "check_layers: lib/$layer is not assigned to a library (folder_library in tools/check_layers.sh, CMakeLists.txt)"
    status=1
    continue
  fi
  while IFS=: read -r file line text; do
    target=$(sed -E 's/.*#include "([^"]+)".*/\1/' <<<"$text")
    case "$target" in
      facet/renderer.hpp)
        [[ "$layer" == renderer || "$layer" == capi ]] && continue
        echo "$file:$line: includes $target: only lib/renderer and lib/capi may (lower layers use facet/isa.hpp and their own headers)"
        status=1
        continue ;;
      facet/*)
        header=${target#facet/}
        library=${header_library[$header]:-core}
        if (( $(rank "$library") > $(rank "${folder_library[$layer]:-none}") )); then
          echo "$file:$line: includes $target, a header of facet_$library: lib/$layer is built into the ${folder_library[$layer]:-unassigned} library, which must not depend on it"
          status=1
        fi
        continue ;;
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
