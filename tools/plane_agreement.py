#!/usr/bin/env python3
"""How closely two builds' fast-path images agree, from test_golden's plane dumps.

    FACET_GOLDEN_DUMP=A build/test_golden           # e.g. x86-64
    FACET_GOLDEN_DUMP=B build-neon/test_golden      # e.g. AArch64 under qemu-aarch64
    tools/plane_agreement.py A ISA_A B ISA_B        # e.g. A avx2 B neon

For every cell (scene, size, divs, mode) dumped in both, with ISA_A in A and ISA_B in B:
the pixels whose RGB differ, the largest difference of one channel in levels, the RMSE in
levels over all channels, and the pixels whose id (coverage) or 1/z differs. Plain
python3, no numpy.
"""
import array
import math
import os
import sys


def planes(directory, key):
    def read(ext, typecode):
        a = array.array(typecode)
        with open(os.path.join(directory, key + ext), "rb") as f:
            a.frombytes(f.read())
        return a
    return read(".rgba", "B"), read(".depth", "f"), read(".ids", "I")


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    dir_a, isa_a, dir_b, isa_b = sys.argv[1:]
    suffix_a, suffix_b = "_" + isa_a + ".rgba", "_" + isa_b + ".rgba"
    cells = sorted(f[: -len(suffix_a)] for f in os.listdir(dir_a) if f.endswith(suffix_a))
    print(f"| cell | {isa_a} vs {isa_b}: pixels differing | max level | RMSE levels | ids differing | 1/z differing |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    worst_max, total_px, total_diff, total_sq, total_ch = 0, 0, 0, 0.0, 0
    for cell in cells:
        key_a, key_b = cell + "_" + isa_a, cell + "_" + isa_b
        if not os.path.exists(os.path.join(dir_b, key_b + ".rgba")):
            continue
        ca, da, ia = planes(dir_a, key_a)
        cb, db, ib = planes(dir_b, key_b)
        if len(ca) != len(cb):
            sys.exit(f"{cell}: planes of different sizes")
        n = len(ia)
        diff_px = 0
        max_level = 0
        sq = 0.0
        for p in range(n):
            d = 0
            for c in range(3):
                e = abs(ca[4 * p + c] - cb[4 * p + c])
                sq += e * e
                d = max(d, e)
            if d:
                diff_px += 1
                max_level = max(max_level, d)
        ids = sum(1 for p in range(n) if ia[p] != ib[p])
        depth = sum(1 for p in range(n) if da[p] != db[p])
        rmse = math.sqrt(sq / (3 * n))
        print(f"| {cell.replace('_', ' ')} | {diff_px} of {n} | {max_level} | {rmse:.4f} | {ids} | {depth} |")
        worst_max = max(worst_max, max_level)
        total_px += n
        total_diff += diff_px
        total_sq += sq
        total_ch += 3 * n
    if total_px == 0:
        sys.exit(f"no cell dumped with {isa_a} in {dir_a} and {isa_b} in {dir_b}")
    print(f"\nall cells: {total_diff} of {total_px} pixels differ ({100.0 * total_diff / total_px:.3f}%), "
          f"at most {worst_max} level(s), RMSE {math.sqrt(total_sq / total_ch):.4f} levels")


if __name__ == "__main__":
    main()
