#!/usr/bin/env python3
"""Phong's pass 2 at the fastest and coarse levels against the standard one, in place and alone.

Runs build/bench_stages ROUNDS times (under `chrt -f 10` when allowed) over `spheres` Phong
at 600x600 and 1920x1080, divs 15 and 150, one thread: the raster stage (pass 1), the tile
stage (both passes per tile, as the renderer runs them) and the shade stage (pass 2 alone,
its scratches read from memory) at each level. Pass 2 in place is tile - raster, taken
within a round; every ratio is taken within a round, then the median (and range) over the
rounds is printed as a Markdown table (docs/performance.md, "The coarse level").

    tools/pass2_ratio.py [--build DIR] [--rounds N]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build", help="build folder holding bench_stages (default: build)")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds (default: 3)")
    args = ap.parse_args()
    bench = os.path.join(args.build, "bench_stages")
    if not os.access(bench, os.X_OK):
        sys.exit(f"pass2_ratio: {bench} not found (build the bench_stages target)")
    filt = (r"stage/(raster|tile|shade)/spheres/phong/(600x600|1920x1080)/divs=(15|150)/threads=1"
            r"(/quality=(fastest|coarse))?$")
    cmd = [bench, "--benchmark_filter=" + filt, "--benchmark_min_time=0.3", "--benchmark_format=json"]
    if subprocess.run(["chrt", "-f", "10", "true"], capture_output=True).returncode == 0:
        cmd = ["chrt", "-f", "10"] + cmd
    times = {}
    for r in range(args.rounds):
        print(f"round {r + 1}/{args.rounds}", file=sys.stderr)
        run = subprocess.run(cmd, capture_output=True, text=True)
        if run.returncode != 0:
            sys.exit(f"pass2_ratio: bench_stages failed:\n{run.stderr}")
        for b in json.loads(run.stdout)["benchmarks"]:
            times.setdefault(b["name"], []).append(b["cpu_time"])
    med = statistics.median

    def span(v):
        return f"{med(v):.2f} ({min(v):.2f}-{max(v):.2f})"

    print("| cell | pass 1 ms | pass 2 in place, standard ms | coarse ms | coarse / standard, in place |"
          " fastest / standard, in place | coarse / standard, pass 2 alone |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    cells = sorted({re.sub(r"^stage/\w+/", "", n).split("/threads")[0] for n in times})
    for cell in cells:
        def at(stage, q):
            return times[f"stage/{stage}/{cell}/threads=1" + ("" if q == "standard" else f"/quality={q}")]
        ras = at("raster", "standard")
        own = {q: [t - p for t, p in zip(at("tile", q), ras)] for q in ("standard", "fastest", "coarse")}
        coarse = [s / c for s, c in zip(own["standard"], own["coarse"])]
        fastest = [s / f for s, f in zip(own["standard"], own["fastest"])]
        alone = [s / c for s, c in zip(at("shade", "standard"), at("shade", "coarse"))]
        name = cell.replace("spheres/phong/", "").replace("/divs=", " divs ")
        print(f"| {name} | {med(ras):.3f} | {med(own['standard']):.3f} | {med(own['coarse']):.3f} | {span(coarse)} |"
              f" {span(fastest)} | {span(alone)} |")


if __name__ == "__main__":
    main()
