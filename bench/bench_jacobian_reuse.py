#!/usr/bin/python3
"""Benchmark of Newton's Jacobian reuse (Newton/Jacobian reuse, issue 27). Not a test: it
prints figures and ratios.

For each case, the exact Jacobian (never) against the Jacobian kept within a step and across
steps: the process wall seconds (median of the pairs), the steps, and per step the Newton
iterations, the direct solver's factorisations and the Jacobian assemblies (the run's own
"done:" line), the failed steps, and the wall time of each reuse over the exact Jacobian,
pair by pair (the runs go in turn, never within across never within across ..., so that a
drifting machine moves all alike; the ratio is the median of the pairs' ratios).

Cases (one thread, no VTU):
  column     the 3D consolidation column of the FEBio comparison (doc/performance.md):
             examples/terzaghi on 10 x 10 x 40 Q1/Q1 cells (19,844 unknowns, MUMPS), 3 steps
             of 10 s
  thrombus3d examples/thrombus/thrombus_3d.prm, the stages and days 0 to 7
  thrombus   examples/thrombus/thrombus.prm (axisymmetric), the stages and the 56 days

  bench/bench_jacobian_reuse.py [--pairs N] [--cases column,thrombus3d,thrombus]
                                [--contraction X]       (binary: $THROMBOSIM_BIN)
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
BIN = os.environ.get("THROMBOSIM_BIN", os.path.join(REPO, "build", "thrombosim"))
DONE = re.compile(r"done: (\d+) steps, (\d+) Newton iterations, (\d+) failed steps, ")
FACTORISATIONS = re.compile(r"(\d+) factorisations")
JACOBIANS = re.compile(r"(\d+) Jacobian assemblies")

CASES = {
    "column": ("examples/terzaghi/terzaghi.prm",
               ["Mesh/Box subdivisions=10, 10, 40", "Finite element/Displacement degree=1",
                "Time/End time=30", "Time/Initial step=10"]),
    "thrombus3d": ("examples/thrombus/thrombus_3d.prm", ["Time/End time=604800"]),
    "thrombus": ("examples/thrombus/thrombus.prm", []),
}
SCOPES = ["never", "within step", "across steps"]


def run(case, scope, contraction):
    """Wall seconds, steps, Newton iterations, failed steps, factorisations, assemblies."""
    prm, sets = CASES[case]
    sets = sets + ["Output/VTU=false", "Newton/Jacobian reuse=" + scope]
    if contraction is not None:
        sets.append("Newton/Jacobian reuse contraction=" + str(contraction))
    with tempfile.TemporaryDirectory() as out:
        cmd = [BIN, "run", os.path.join(REPO, prm), "-o", os.path.join(out, "o"),
               "--threads", "1"]
        for s in sets:
            cmd += ["--set", s]
        t0 = time.monotonic()
        p = subprocess.run(cmd, check=True, capture_output=True, text=True)
        wall = time.monotonic() - t0
    m = DONE.search(p.stdout)
    f, j = FACTORISATIONS.search(p.stdout), JACOBIANS.search(p.stdout)
    return (wall, int(m.group(1)), int(m.group(2)), int(m.group(3)),
            int(f.group(1)) if f else 0, int(j.group(1)) if j else 0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pairs", type=int, default=3)
    ap.add_argument("--cases", default="column,thrombus3d,thrombus")
    ap.add_argument("--contraction", type=float, default=None)
    a = ap.parse_args()
    print("| case | Jacobian reuse | wall s (median) | steps | Newton its/step | "
          "factorisations/step | Jacobian assemblies/step | failed steps | wall / never |")
    print("|---|---|---|---|---|---|---|---|---|")
    for case in a.cases.split(","):
        runs = {s: [] for s in SCOPES}
        for _ in range(a.pairs):
            for s in SCOPES:
                runs[s].append(run(case, s, a.contraction))
        for s in SCOPES:
            wall = statistics.median(r[0] for r in runs[s])
            _, steps, newton, failed, fact, jac = runs[s][-1]
            ratio = statistics.median(r[0] / b[0] for r, b in zip(runs[s], runs["never"]))
            print(f"| {case} | {s} | {wall:.1f} | {steps} | {newton / steps:.2f} | "
                  f"{fact / steps:.2f} | {jac / steps:.2f} | {failed} | {ratio:.2f} |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
