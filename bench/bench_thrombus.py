#!/usr/bin/python3
"""Benchmark of the default occlusive-thrombus run (examples/thrombus): wall seconds per stage
and per simulated week, Newton iterations per step, fibre generations and bytes of history per
quadrature point at the end (bounded by the history compression whatever the step count).
Not a test: it prints figures.

  bench/bench_thrombus.py [OUT] [--set Section/Name=value ...]   (binary: $THROMBOSIM_BIN)
"""
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
BIN = os.environ.get("THROMBOSIM_BIN", os.path.join(REPO, "build", "thrombosim"))
PRM = os.path.join(REPO, "examples", "thrombus", "thrombus.prm")
DAY = 86400.0
STEP = re.compile(r"^step +(\d+) +t = (\S+) s +dt = (\S+) s +Newton (\d+) +elapsed (\S+) s")
HIST = re.compile(r"fibre history: (\S+) generations and (\S+) bytes per point, at most (\d+)")


def main():
    args = sys.argv[1:]
    out = args.pop(0) if args and not args[0].startswith("--") else "/tmp/bench-thrombus"
    cmd = [BIN, "run", PRM, "-o", out, "--set", "Output/VTU=false"] + args
    t0 = time.monotonic()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    total = time.monotonic() - t0
    steps, hist = [], None
    with open(os.path.join(out, "log.txt")) as f:
        for line in f:
            m = STEP.match(line)
            if m:
                steps.append((float(m.group(2)), int(m.group(4)), float(m.group(5))))
            h = HIST.search(line)
            if h:
                hist = (float(h.group(1)), float(h.group(2)), int(h.group(3)))
    first = open(os.path.join(out, "log.txt")).readline().strip()
    print("== occlusive thrombus, default run: " + first)
    print(f"total wall time {total:.1f} s (process), {len(steps)} steps, "
          f"{sum(s[1] for s in steps) / max(len(steps), 1):.2f} Newton iterations per step")
    bounds = [("stages (t < 0)", -1e300, 0.0)] + [
        (f"week {w + 1}", w * 7 * DAY, (w + 1) * 7 * DAY) for w in range(8)]
    print("| interval | steps | Newton per step | wall s |")
    print("|---|---|---|---|")
    prev_wall = 0.0
    for name, a, b in bounds:
        sel = [s for s in steps if a < s[0] <= b + 1e-6]
        if not sel:
            continue
        wall = sel[-1][2] - prev_wall
        prev_wall = sel[-1][2]
        print(f"| {name} | {len(sel)} | {sum(s[1] for s in sel) / len(sel):.2f} | {wall:.2f} |")
    if hist:
        print(f"fibre history at the end: {hist[0]:.0f} generations and {hist[1]:.0f} bytes per "
              f"quadrature point, at most {hist[2]} generations in one direction")
    return 0


if __name__ == "__main__":
    sys.exit(main())
