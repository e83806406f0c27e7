#!/usr/bin/env bash
# The README's facet-vs-llvmpipe table in one command: for each shading mode x size x divs
# it runs `facet render --frames N --json` and the llvmpipe peer (build/facet_llvmpipe_peer,
# docs/performance.md "The llvmpipe peer") with --frames N --json, one right after the
# other (interleaved, so each ratio is taken at the same moment on the same machine), for
# P passes over all cells, and prints a Markdown table: per cell the median over the
# passes of each renderer's median ms per frame, and llvmpipe / facet.
#
# Usage: tools/llvmpipe_table.sh [--facet PATH] [--peer PATH] [--passes P] [--frames N]
#                                [--threads T] [--modes "..."] [--sizes "WxH ..."]
#                                [--divs "..."] [--scene NAME]
#   --facet, --peer  the binaries (default: build/facet, build/facet_llvmpipe_peer)
#   --passes   passes over every cell (default 3); --frames timed frames a run (default 10)
#   --threads  facet's threads and LP_NUM_THREADS (default 2)
# Defaults: spheres; flat gouraud phong; 600x600 1920x1080 3840x2160; divs 15 150 700
# (27 cells; the divs 700 cells take llvmpipe a few seconds a run, so the whole table takes
# several minutes). Needs bash and python3.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
facet="$repo/build/facet"
peer="$repo/build/facet_llvmpipe_peer"
passes=3
frames=10
threads=2
scene=spheres
modes="flat gouraud phong"
sizes="600x600 1920x1080 3840x2160"
divs_list="15 150 700"

while [[ $# -gt 0 ]]; do
  case "$1" in
    --facet) facet="$2"; shift 2 ;;
    --peer) peer="$2"; shift 2 ;;
    --passes) passes="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --modes) modes="$2"; shift 2 ;;
    --sizes) sizes="$2"; shift 2 ;;
    --divs) divs_list="$2"; shift 2 ;;
    --scene) scene="$2"; shift 2 ;;
    -h|--help) sed -n '2,17p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "llvmpipe_table.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

for bin in "$facet" "$peer"; do
  if [[ ! -x "$bin" ]]; then
    echo "llvmpipe_table.sh: no program at '$bin' (build facet_cli and facet_llvmpipe_peer; the peer needs OSMesa, libosmesa6-dev)" >&2
    exit 2
  fi
done
command -v python3 >/dev/null || { echo "llvmpipe_table.sh: needs python3" >&2; exit 2; }

export facet peer passes frames threads scene modes sizes divs_list
python3 - <<'PY'
import json, math, os, statistics, subprocess, sys

env = os.environ
cells = [(m, s, int(d)) for m in env["modes"].split() for s in env["sizes"].split() for d in env["divs_list"].split()]
common = ["--scene", env["scene"], "--threads", env["threads"], "--frames", env["frames"], "--json"]

def run(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit("llvmpipe_table.sh: %s failed (%d): %s" % (" ".join(cmd), out.returncode, out.stderr.strip()))
    return json.loads(out.stdout)["median_ms"]

def ms(x):  # 3 significant digits, never an exponent
    return "%.*f" % (max(0, 2 - math.floor(math.log10(x))) if x > 0 else 2, x)

medians = {c: ([], []) for c in cells}
total = int(env["passes"]) * len(cells)
done = 0
for p in range(int(env["passes"])):
    for mode, size, divs in cells:
        args = ["--shading", mode, "--size", size, "--divs", str(divs)] + common
        medians[(mode, size, divs)][0].append(run([env["facet"], "render"] + args))
        medians[(mode, size, divs)][1].append(run([env["peer"]] + args))
        done += 1
        print("llvmpipe_table.sh: pass %d, %d/%d cell runs" % (p + 1, done, total), file=sys.stderr, flush=True)

print("| mode | size | divs | facet ms | llvmpipe ms | llvmpipe / facet |")
print("| --- | --- | ---: | ---: | ---: | ---: |")
for mode, size, divs in cells:
    f, l = (statistics.median(v) for v in medians[(mode, size, divs)])
    print("| %s | %s | %d | %s | %s | %.1fx |" % (mode, size, divs, ms(f), ms(l), l / f))
print("\n%s, %s threads, %s passes of %s frames, interleaved; each figure the median of the passes' medians."
      % (env["scene"], env["threads"], env["passes"], env["frames"]))
PY
