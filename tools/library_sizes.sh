#!/usr/bin/env bash
# The core library's size and exported symbols, per build: a Markdown table for README.md.
# Usage: tools/library_sizes.sh [--readme README.md] LABEL=BUILD_DIR...
#   e.g. tools/library_sizes.sh --readme README.md "default=build" "minimal=build-minimal"
# Columns: the archive's bytes on disk (ls; it carries symbol tables and section headers),
# the code and data it puts in a program at most (size: text, data, bss summed over its
# objects; a program links only the objects it needs), its objects, and its exported
# symbols: global symbols it defines (nm -g --defined-only; weak ones, which every object
# that uses an inline function emits, are left out), and of those the public API, the
# ones in namespace facet outside facet::pipeline and facet::simd (c++filt).
# With --readme, replaces the lines between the markers "<!-- library sizes -->" and
# "<!-- end library sizes -->" in that file with the table.
set -euo pipefail
readme=""
if [[ "${1:-}" == "--readme" ]]; then
  readme=$2
  shift 2
fi
[[ $# -gt 0 ]] || { echo "usage: library_sizes.sh [--readme README.md] LABEL=BUILD_DIR..."; exit 2; }
for tool in nm size c++filt; do
  command -v "$tool" >/dev/null || { echo "library_sizes: needs $tool (binutils)"; exit 2; }
done

table="| build | libfacet.a on disk | text + data + bss | objects | exported symbols | of which public API |
| --- | ---: | ---: | ---: | ---: | ---: |"
for arg in "$@"; do
  label=${arg%%=*}
  dir=${arg#*=}
  lib=$dir/libfacet.a
  [[ -f "$lib" ]] || { echo "library_sizes: $lib: no such file (build the facet target first)"; exit 2; }
  disk=$(stat -c %s "$lib")
  loaded=$(size -t "$lib" | awk 'END { print $4 }')  # the TOTALS row: dec = text + data + bss
  objects=$(ar t "$lib" | wc -l)
  symbols=$(nm -g --defined-only "$lib" | awk 'NF == 3 && $2 ~ /^[TDBRG]$/ { print $3 }' | sort -u)
  exported=$(grep -c . <<<"$symbols" || true)
  public=$(c++filt <<<"$symbols" | grep -E '^(const )?facet::' | grep -vcE '^(const )?facet::(pipeline|simd)::' || true)
  options=$(grep -E '^FACET_(ISAS|TASKING|NO_EXCEPTIONS):' "$dir/CMakeCache.txt" | sed -E 's/:[A-Z]+=/=/' | tr '\n' ' ' |
            sed 's/ $//')
  kib() { echo "$(( ($1 + 512) / 1024 )) KiB"; }
  table+=$'\n'"| $label ($options) | $(kib "$disk") | $(kib "$loaded") | $objects | $exported | $public |"
done
echo "$table"

if [[ -n "$readme" ]]; then
  grep -q '^<!-- library sizes -->$' "$readme" && grep -q '^<!-- end library sizes -->$' "$readme" ||
    { echo "library_sizes: $readme has no '<!-- library sizes -->' ... '<!-- end library sizes -->' markers"; exit 2; }
  tmp=$(mktemp)
  awk -v table="$table" '
    /^<!-- library sizes -->$/ { print; print table; skip = 1; next }
    /^<!-- end library sizes -->$/ { skip = 0 }
    !skip { print }' "$readme" >"$tmp"
  mv "$tmp" "$readme"
  echo "library_sizes: $readme updated"
fi
