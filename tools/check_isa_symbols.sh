#!/usr/bin/env bash
# Checks that each ISA's kernel object file defines no weak symbol another object file
# could share: every inline function or template instantiation it emits must sit in its
# own ISA namespace (facet::...::isa_<isa>, simd/isa_namespace.hpp) or be instantiated on
# its own xsimd architecture. Otherwise the linker may keep, say, the AVX-512 build's
# copy of an inline helper for a baseline caller, which then faults on a CPU without
# AVX-512. Release builds inline almost everything, so this matters most in debug and
# sanitizer builds, where it is checked all the same.
# Usage: tools/check_isa_symbols.sh OBJECT...   (kernels_<isa>.cpp.o files; run by ctest)
set -euo pipefail
# NM: the target's nm (ctest passes CMAKE_NM, which a cross build sets); default nm.
nm=${NM:-nm}
command -v "$nm" >/dev/null || { echo "check_isa_symbols: needs nm (binutils)"; exit 2; }
[[ $# -gt 0 ]] || { echo "usage: check_isa_symbols.sh kernels_<isa>.cpp.o..."; exit 2; }
# ctest passes $<TARGET_OBJECTS:facet> as one ;-separated argument.
IFS=';' read -r -a objects <<<"$(IFS=';'; echo "$*")"
status=0
checked=0
for obj in "${objects[@]}"; do
  isa=$(basename "$obj" | sed -nE 's/^kernels_([a-z0-9_]+)\.cpp\.o(bj)?$/\1/p')
  [[ -n "$isa" ]] || continue
  checked=$((checked + 1))
  # The xsimd architectures this row instantiates (their names are part of the mangling).
  case "$isa" in
    scalar) arch='^$' ;;
    sse4_2) arch='xsimd::sse4_2\b' ;;
    avx2) arch='xsimd::fma3<xsimd::avx2>|xsimd::avx2\b' ;;
    avx512) arch='xsimd::avx512(bw|dq|cd|f)\b' ;;
    # xsimd's wrappers of NEON intrinsics: AArch64's baseline, the same code in every object.
    neon) arch='xsimd::neon(64)?\b|^xsimd::kernel::wrap::' ;;
    *) echo "check_isa_symbols: $obj: no xsimd architecture known for row '$isa'"; exit 2 ;;
  esac
  bad=$("$nm" -C --defined-only "$obj" | awk '$2 ~ /^[WVuw]$/ { $1 = ""; $2 = ""; sub(/^  /, ""); print }' |
        grep -v '^DW\.ref\.__gxx_personality_v0$' | grep -vE "::isa_${isa}::" | grep -vE "$arch" || true)
  if [[ -n "$bad" ]]; then
    echo "check_isa_symbols: $obj ($isa) defines weak symbols outside its ISA namespace:"
    sed 's/^/  /' <<<"$bad" | head -20
    status=1
  fi
done
[[ $checked -gt 0 ]] || { echo "check_isa_symbols: no kernels_<isa>.cpp.o among the arguments"; exit 2; }
[[ $status -eq 0 ]] && echo "check_isa_symbols: $checked kernel objects, every weak symbol in its ISA's namespace"
exit $status
