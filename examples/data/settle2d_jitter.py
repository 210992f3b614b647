#!/usr/bin/env python3
"""Writes settle2d_jitter_N.txt beside itself: the initial discs ('x y r' per line) of the
settle2d_jitter scene that examples/settle2d_jitter_1000.toml reads and the benchmarks compare
with other codes (bench/README.md).

A box of width W = 40 over the floor y = 0; N discs with radii uniform in [0.4, 0.6] (Python's
random.Random(20240601), the same numbers on every platform), on a square lattice of spacing 1.3
from (0.65, 0.65), 30 a row, each x shifted by uniform(-0.04, 0.04) (random.Random(20240602)) so
that the columns buckle into a pile (in the exact lattice each disc sits on the one below). The
shift is below (1.3 - 2 x 0.6) / 2: no two discs overlap.

usage: settle2d_jitter.py [N ...]   (default 1000)
"""
import os
import random
import sys

WIDTH = 40.0
SPACING = 1.3
FIRST = 0.65
RADIUS_MIN, RADIUS_MAX = 0.4, 0.6
SEED = 20240601
JITTER = 0.04


def discs(n):
    radii = random.Random(SEED)
    shifts = random.Random(SEED + 1)
    columns = int(WIDTH / SPACING)
    out = []
    for i in range(n):
        r = radii.uniform(RADIUS_MIN, RADIUS_MAX)
        x = FIRST + SPACING * (i % columns) + shifts.uniform(-JITTER, JITTER)
        y = FIRST + SPACING * (i // columns)
        out.append((x, y, r))
    return out


def main(args):
    here = os.path.dirname(os.path.abspath(__file__))
    for n in [int(a) for a in args] or [1000]:
        path = os.path.join(here, "settle2d_jitter_%d.txt" % n)
        with open(path, "w") as f:
            for x, y, r in discs(n):
                f.write("%.10f %.10f %.10f\n" % (x, y, r))
        print("wrote", path)


if __name__ == "__main__":
    main(sys.argv[1:])
