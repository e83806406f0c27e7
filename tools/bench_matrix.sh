#!/usr/bin/env bash
# Runs `facet render --frames N --json` over the speed matrix (docs/performance.md), prints a Markdown
# table: median and minimum ms per frame (render call alone), the stage split (stage
# medians), flushes, and how many times faster than Mesa's llvmpipe the median is, for the
# `spheres` cells of docs/performance.md's llvmpipe table (llvmpipe ran with LP_NUM_THREADS=2, so the
# threads=2 rows are the fair comparison; the bar is 3x, the goal 10x).
#
# Usage: tools/bench_matrix.sh [--facet PATH] [--frames N] [--scenes "a b"] [--modes "..."]
#                              [--sizes "WxH ..."] [--divs "..."] [--threads "..."] [--quick]
#   --facet    the CLI binary (default: $FACET, else build/facet under the repository)
#   --frames   timed frames per cell after facet's warm-up frame (default 20)
#   --quick    spheres only, 600x600 and 1920x1080, divs 15 and 150, threads 2
# Defaults: scene spheres, modes flat gouraud phong, sizes 600x600 1920x1080 3840x2160,
# divs 15 150 700, threads 1 2 (54 cells; divs 700 cells build a 2.9M-triangle scene each
# run, so the full matrix takes several minutes). Needs only bash and python3.
# The ISA comparison (SIMD vs scalar) is not here: run `facet render --isa scalar|sse4.2|
# avx2|avx512` on a cell, or bench_frame --benchmark_filter='isa='. Each stage alone:
# bench_stages.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
facet="${FACET:-$repo/build/facet}"
frames=20
scenes="spheres"
modes="flat gouraud phong"
sizes="600x600 1920x1080 3840x2160"
divs_list="15 150 700"
threads_list="1 2"

while [[ $# -gt 0 ]]; do
  case "$1" in
    --facet) facet="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --scenes) scenes="$2"; shift 2 ;;
    --modes) modes="$2"; shift 2 ;;
    --sizes) sizes="$2"; shift 2 ;;
    --divs) divs_list="$2"; shift 2 ;;
    --threads) threads_list="$2"; shift 2 ;;
    --quick) sizes="600x600 1920x1080"; divs_list="15 150"; threads_list="2"; shift ;;
    -h|--help) sed -n '2,19p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench_matrix.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

if [[ ! -x "$facet" ]]; then
  echo "bench_matrix.sh: no facet binary at '$facet' (build the facet_cli target, or pass --facet)" >&2
  exit 2
fi
command -v python3 >/dev/null || { echo "bench_matrix.sh: needs python3" >&2; exit 2; }

export facet frames scenes modes sizes divs_list threads_list
python3 - <<'PY'
import json, os, subprocess, sys

# Mesa llvmpipe (22.3.6, LLVM 15, 256-bit) through OSMesa, scene `spheres`, LP_NUM_THREADS=2:
# median ms per frame, copied from docs/performance.md ("llvmpipe"), keyed by
# (divs, size) -> (flat, gouraud, phong).
LLVMPIPE_MS = {
    (15, "600x600"): (1.2, 1.1, 2.3),
    (15, "1920x1080"): (5.6, 5.7, 9.6),
    (15, "3840x2160"): (17.6, 20.7, 44.5),
    (150, "600x600"): (12.6, 10.7, 12.3),
    (150, "1920x1080"): (20.5, 21.0, 31.0),
    (150, "3840x2160"): (45.1, 41.0, 70.4),
    (700, "600x600"): (137, 110, 96.9),
    (700, "1920x1080"): (151, 140, 153),
    (700, "3840x2160"): (197, 188, 248),
}
MODE_INDEX = {"flat": 0, "gouraud": 1, "phong": 2}

env = os.environ
facet, frames = env["facet"], env["frames"]


def run_cell(scene, divs, size, mode, threads):
    cell = {"scene": scene, "divs": int(divs), "size": size, "shading": mode, "threads": int(threads)}
    print(f"  {scene} divs {divs} {size} {mode} threads {threads}", file=sys.stderr, flush=True)
    args = [facet, "render", "--scene", scene, "--divs", divs, "--size", size, "--shading", mode,
            "--threads", threads, "--frames", frames, "--json"]
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        return {**cell, "error": f"exit {p.returncode}: {p.stderr.strip()}"}
    try:
        return {**cell, **json.loads(p.stdout)}
    except json.JSONDecodeError:
        return {**cell, "error": f"no JSON on stdout: {p.stdout.strip()[:80]!r}"}


rows = [run_cell(scene, divs, size, mode, threads)
        for scene in env["scenes"].split() for divs in env["divs_list"].split()
        for size in env["sizes"].split() for mode in env["modes"].split()
        for threads in env["threads_list"].split()]
print(f"facet render --frames {frames} --json; llvmpipe: docs/performance.md (LP_NUM_THREADS=2)\n")
print("| scene | divs | size | mode | threads | isa | median ms | min ms "
      "| geometry / binning / tile / resolve ms | flushes | llvmpipe ms | x llvmpipe |")
print("| --- | ---: | --- | --- | ---: | --- | ---: | ---: | --- | ---: | ---: | ---: |")
for r in rows:
    size = r["size"]
    head = f'| {r["scene"]} | {r["divs"]} | {size} | {r["shading"]} | {r["threads"]} |'
    if "error" in r:
        message = " ".join(r["error"].split())[:120].replace("|", "/")
        print(f"{head} failed: {message} | | | | | | |")
        continue
    anchor = LLVMPIPE_MS.get((r["divs"], size)) if r["scene"] == "spheres" else None
    llvmpipe = anchor[MODE_INDEX[r["shading"]]] if anchor else None
    ratio = f'{llvmpipe / r["median_ms"]:.1f}x' if llvmpipe and r["median_ms"] > 0 else ""
    stages = " / ".join(f'{r[k]:.2f}' for k in ("geometry_ms", "binning_ms", "tile_ms", "resolve_ms"))
    print(f'{head} {r.get("isa", "")} | {r["median_ms"]:.2f} | {r["min_ms"]:.2f} | {stages} '
          f'| {r.get("flushes", 0)} | {llvmpipe if llvmpipe else ""} | {ratio} |')
PY
