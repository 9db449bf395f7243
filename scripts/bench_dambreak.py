#!/usr/bin/env python3
"""Dam-break mesh study (2D, 15/10/5 mm): bench-results/dambreak_mesh_study.csv and .png.

Usage: python scripts/bench_dambreak.py [--cells 0.015,0.01,0.005] [--np 1] [--out bench-results]
"""
import argparse
import sys

from cfdemrun.dambreak.bench import CELLS, mesh_study


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", default=",".join(str(c) for c in CELLS), help="cell sizes [m], comma-separated")
    ap.add_argument("--np", type=int, default=1, help="MPI ranks per run")
    ap.add_argument("--dims", choices=["2d", "3d"], default="2d")
    ap.add_argument("--end-T", type=float, default=7.0)
    ap.add_argument("--max-courant", type=float, default=None, help="maxCo and maxAlphaCo [default: the scene's]")
    ap.add_argument("--out", default="bench-results")
    args = ap.parse_args(argv)
    cells = [float(c) for c in args.cells.split(",") if c]
    table = mesh_study(args.out, cells, args.dims, args.np, args.end_T, args.max_courant)
    print(table.to_string(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
