#!/usr/bin/python3
"""Benchmark: the cost of a step's output over a long run (issue 14). A cheap case (the
diffusion slab of examples/diffusion on 1 x 4 cells, three probes and a boundary report) runs
10^4 steps of 1 s; the log's elapsed times give the seconds per 1000 steps near the start
(steps 1000-2000) and near the end (9000-10000). With the tables grown by a row per step the
two are equal; rewritten whole, the end's steps cost more and more. Not a test.

  bench/bench_output.py [STEPS]           (binary: $THROMBOSIM_BIN; a second binary to
                                           compare: $THROMBOSIM_BIN_B)
"""
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
PRM = os.path.join(REPO, "examples", "diffusion", "slab.prm")
STEP = re.compile(r"^step +(\d+) +t = \S+ s +dt = \S+ s +Newton \d+ +elapsed (\S+) s")


def run(binary, steps, out):
    sets = ["Mesh/Box subdivisions=1, 4", f"Time/End time={steps}", "Time/Initial step=1",
            "Time/Maximum step=1", "Time/Growth factor=1", "Time/Must points=",
            "Output/VTU=false"]
    cmd = [binary, "run", PRM, "-o", out]
    for s in sets:
        cmd += ["--set", s]
    env = dict(os.environ, DEAL_II_NUM_THREADS="1")
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=env)
    elapsed = {}
    with open(os.path.join(out, "log.txt")) as f:
        for line in f:
            m = STEP.match(line)
            if m:
                elapsed[int(m.group(1))] = float(m.group(2))
    n = max(elapsed)
    a, b = n // 10, n // 5
    start = (elapsed[b] - elapsed[a]) / (b - a) * 1000
    end = (elapsed[n] - elapsed[n - (b - a)]) / (b - a) * 1000
    return n, start, end, os.path.getsize(os.path.join(out, "probes.csv"))


def main():
    steps = int(sys.argv[1]) if len(sys.argv) > 1 else 10000
    binaries = [("A", os.environ.get("THROMBOSIM_BIN", os.path.join(REPO, "build", "thrombosim")))]
    if os.environ.get("THROMBOSIM_BIN_B"):
        binaries.append(("B", os.environ["THROMBOSIM_BIN_B"]))
    print(f"== output cost over a {steps}-step run (diffusion slab, 1 x 4 cells, 1 thread)")
    print("| binary | steps | s per 1000 steps, start | s per 1000 steps, end | end / start | probes.csv bytes |")
    print("|---|---|---|---|---|---|")
    for name, binary in binaries:
        n, start, end, size = run(binary, steps, f"/tmp/bench-output-{name}")
        print(f"| {name} | {n} | {start:.2f} | {end:.2f} | {end / start:.2f} | {size} |")


if __name__ == "__main__":
    main()
