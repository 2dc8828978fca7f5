#!/usr/bin/python3
"""Benchmark of the sensitivity study (issue 5): every scenario once, one process at a time.

For each case: wall seconds, steps, Newton iterations per step, and (finite-element runs) the
fibre history per quadrature point at the end, read from the run's log.txt; for the
material-point driver the stored collagen generations. Prints a table and the ratios of the
finite-element runs to the material point. Not a test: numbers, no assertions.

    bench/bench_sensitivity.py [--out DIR]
"""

import argparse
import os
import re
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("THROMBOSIM_BIN", os.path.join(REPO, "build", "thrombosim"))
EX = os.path.join(REPO, "examples", "sensitivity")

CASES = [  # (label, mode, file)
    ("A fibrin, point", "point", "A_fibrin.prm"),
    ("A collagen, point", "point", "A_collagen.prm"),
    ("C pressure, point", "point", "C_pressure.prm"),
    ("A fibrin, FE 2x2x2", "run", "A_fibrin.prm"),
    ("A collagen, FE 2x2x2", "run", "A_collagen.prm"),
    ("C pressure, FE 2x2x2", "run", "C_pressure.prm"),
    ("B fibrin, FE 1x1x16", "run", "B_fibrin.prm"),
    ("B collagen, FE 1x1x16", "run", "B_collagen.prm"),
]


def last_row(path):
    rows = [l for l in open(path) if l.strip() and not l.startswith("#")]
    head = rows[0].strip().split(",")
    return dict(zip(head, (float(v) for v in rows[-1].strip().split(","))))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="/tmp/thrombosim-bench-sensitivity")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    print(f"{'case':24s} {'s':>8s} {'steps':>6s} {'Newton/step':>11s} {'gen/point':>10s}"
          f" {'bytes/point':>11s} {'max gen/dir':>11s}")
    seconds = {}
    for label, mode, f in CASES:
        out = os.path.join(args.out, re.sub(r"[^A-Za-z0-9]+", "_", label))
        cmd = [BIN, mode, os.path.join(EX, f), "-o", out, "--set", "Output/VTU=false"]
        t0 = time.time()
        r = subprocess.run(cmd, capture_output=True, text=True)
        dt = time.time() - t0
        seconds[label] = dt
        if r.returncode != 0:
            print(f"{label:24s} failed: {r.stderr.strip().splitlines()[-1:]}")
            continue
        if mode == "run":
            log = open(os.path.join(out, "log.txt")).read()
            m = re.findall(r"done: (\d+) steps, (\d+) Newton iterations", log)
            steps, its = (int(m[-1][0]), int(m[-1][1])) if m else (0, 0)
            h = re.findall(r"fibre history: ([0-9.e+-]+) generations and ([0-9.e+-]+) bytes per "
                           r"point, at most (\d+) generations", log)
            gen, byt, mx = (float(h[-1][0]), float(h[-1][1]), int(h[-1][2])) if h else (0, 0, 0)
            print(f"{label:24s} {dt:8.2f} {steps:6d} {its / max(steps, 1):11.2f} {gen:10.1f}"
                  f" {byt:11.0f} {mx:11d}")
        else:
            row = last_row(os.path.join(out, "point.csv"))
            steps = sum(1 for l in open(os.path.join(out, "point.csv"))) - 2
            print(f"{label:24s} {dt:8.2f} {steps:6d} {'-':>11s} {row['generations']:10.0f}"
                  f" {row['bytes']:11.0f} {'-':>11s}")
    for s in ("A fibrin", "A collagen", "C pressure"):
        p, fe = seconds.get(s + ", point"), seconds.get(s + ", FE 2x2x2")
        if p and fe:
            print(f"ratio FE / point, {s}: {fe / p:.1f}")
    print(f"whole study (one process at a time): {sum(seconds.values()):.1f} s")


if __name__ == "__main__":
    sys.exit(main())
