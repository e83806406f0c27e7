#!/usr/bin/env bash
# Checks that static libraries built with FACET_TASKING=std_threads or none need nothing the
# option left out: no oneTBB symbol (tbb::, its r1 entry points), and for none no way to
# start a thread (std::thread's start, pthread_create, std::async's machinery). A symbol the
# libraries leave undefined is one the final link must bring, so if none is there no code
# path of facet can start a thread.
# Usage: tools/check_tasking_symbols.sh std_threads|none LIBRARY.a...   (run by ctest)
set -euo pipefail
nm=${NM:-nm}
command -v "$nm" >/dev/null || { echo "check_tasking_symbols: needs nm (binutils)"; exit 2; }
[[ $# -ge 2 ]] || { echo "usage: check_tasking_symbols.sh std_threads|none LIBRARY.a..."; exit 2; }
mode=$1
shift
case "$mode" in
  std_threads) forbidden='tbb::' ;;
  none) forbidden='tbb::|std::thread::_M_start_thread|^pthread_create|std::__future_base|^std::thread::join' ;;
  *) echo "check_tasking_symbols: mode '$mode' is not std_threads or none"; exit 2 ;;
esac
status=0
for lib in "$@"; do
  [[ -f "$lib" ]] || { echo "check_tasking_symbols: $lib: no such file"; exit 2; }
  found=$("$nm" -C --undefined-only "$lib" | awk '$1 == "U" || $1 == "w" { $1 = ""; sub(/^ /, ""); print }' |
          grep -E "$forbidden" | sort -u || true)
  if [[ -n "$found" ]]; then
    echo "check_tasking_symbols: $lib, built with FACET_TASKING=$mode, needs:"
    sed 's/^/  /' <<<"$found" | head -20
    status=1
  else
    echo "check_tasking_symbols: $lib: nothing of ${forbidden//|/, }"
  fi
done
exit $status
