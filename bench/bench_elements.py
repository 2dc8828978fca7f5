#!/usr/bin/python3
"""Benchmark: the element's accuracy per cost, Q1/Q1 against Q2/Q1 (issue 14). Not a test.

1. Terzaghi consolidation (examples/terzaghi: the 3D column, its time steps) on growing meshes
   with each element: the largest error of the pore pressure at the bottom and at mid-height
   over t = 10, 100, 300, 1000 s (in units of the load T) and of the settlement (in units of
   its final value), against the series solution; the process wall seconds and the seconds in
   assembly + linear solves (the run's "time:" line, start-up excluded).
2. The undrained limit: one step of 1e-4 s after the load, when the fluid has not yet moved
   (diffusion length 3e-4 mm, below a cell): the exact pressure is T at every node but the
   drained top. The largest |p - T| / T over the eight nodes below the top, for each element.
   An element pair that is not inf-sup stable shows it here as oscillations.

  bench/bench_elements.py                          (binary: $THROMBOSIM_BIN)
"""
import csv
import math
import os
import re
import subprocess
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
BIN = os.environ.get("THROMBOSIM_BIN", os.path.join(REPO, "build", "thrombosim"))
PRM = os.path.join(REPO, "examples", "terzaghi", "terzaghi.prm")
PHASES = re.compile(r"time: assembly ([0-9.]+) s .*linear solves ([0-9.]+) s")
T, H, C = 1e-3, 1.0, 1e-3  # load (MPa), height (mm), consolidation coefficient H_A k (mm^2/s)


def pressure(z, t, terms=400):
    """Terzaghi's series: the pore pressure at height z (the top z = H drains)."""
    zeta = H - z
    s = 0.
    for m in range(terms):
        n = 2 * m + 1
        s += math.sin(n * math.pi * zeta / (2 * H)) / n * math.exp(-n * n * math.pi ** 2 * C * t /
                                                                   (4 * H * H))
    return 4 * T / math.pi * s


def settlement(t, terms=400):
    """Settlement over its final value T H / H_A."""
    s = 0.
    for m in range(terms):
        n = 2 * m + 1
        s += 8 / (n * n * math.pi ** 2) * math.exp(-n * n * math.pi ** 2 * C * t / (4 * H * H))
    return 1 - s


def run(degree, cells, sets, out):
    cmd = [BIN, "run", PRM, "-o", out, "--threads", "1", "--set", "Output/VTU=false",
           "--set", f"Mesh/Box subdivisions=1, 1, {cells}",
           "--set", f"Finite element/Displacement degree={degree}"]
    for s in sets:
        cmd += ["--set", s]
    t0 = time.monotonic()
    p = subprocess.run(cmd, check=True, capture_output=True, text=True)
    wall = time.monotonic() - t0
    f = PHASES.search(p.stdout)
    with open(os.path.join(out, "probes.csv"), newline="") as fh:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(fh)]
    return wall, float(f.group(1)) + float(f.group(2)), rows


def accuracy():
    print("== Terzaghi, 3D column, the example's steps (dt 0.5 s growing to 10 s): error against "
          "the series, cost")
    print("| element | cells | p error (% of T) | settlement error (% of final) | process s | "
          "assembly + solves s |")
    print("|---|---|---|---|---|---|")
    for degree, meshes in ((1, (16, 32, 64)), (2, (8, 16, 32))):
        for cells in meshes:
            wall, work, rows = run(degree, cells, ["Time/End time=1000"],
                                   f"/tmp/bench-elements-{degree}-{cells}")
            perr = serr = 0.
            for r in rows:
                t = r["time"]
                if not any(abs(t - m) < 1e-9 for m in (10, 100, 300, 1000)):
                    continue
                for name, z in (("bottom", 0.), ("mid", 0.5)):
                    perr = max(perr, abs(r[name + "_p"] - pressure(z, t)) / T)
                serr = max(serr, abs(-r["top_uz"] / (T * H) - settlement(t)))
            print(f"| Q{degree}/Q1 | {cells} | {100 * perr:.3f} | {100 * serr:.3f} | "
                  f"{wall:.2f} | {work:.3f} |", flush=True)


def undrained():
    print("== the undrained limit: one step of 1e-4 s, 16 cells; largest |p - T| / T over the "
          "eight nodes below the drained top")
    cells = 16
    probes = "; ".join(f"n{k}: 0.125 0.125 {1 - k / cells}" for k in range(1, 9))
    for degree in (1, 2):
        _, _, rows = run(degree, cells, ["Time/End time=1e-4", "Time/Initial step=1e-4",
                                         "Time/Minimum step=1e-5", "Time/Must points=",
                                         "Output/Probes=" + probes],
                         f"/tmp/bench-elements-undrained-{degree}")
        last = rows[-1]
        dev = [(last[f"n{k}_p"] - T) / T for k in range(1, 9)]
        print(f"Q{degree}/Q1: largest {max(abs(d) for d in dev):.3f}; (p - T)/T node by node "
              "from the top: " + ", ".join(f"{d:+.3f}" for d in dev))


def main():
    accuracy()
    undrained()


if __name__ == "__main__":
    main()
