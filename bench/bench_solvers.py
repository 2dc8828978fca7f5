#!/usr/bin/python3
"""Benchmark of the linear solvers and the threaded assembly (issue 14). Not a test: it
prints figures and ratios.

1. 3D Terzaghi consolidation (examples/terzaghi, Q2/Q1, steps of 10 s) at growing meshes:
   seconds per step with KLU, MUMPS and FGMRES + field-split AMG (Linear solver/Type = klu |
   mumps | amg), FGMRES iterations per Newton iteration, and the peak memory of each process
   (one rank). KLU is left out above 25k unknowns (43 s per step there), MUMPS above 70k.
   --large adds a 1.4M-unknown mesh (AMG only; about 10 GB, many minutes per step).
2. The threaded assembly: the 3D quarter thrombus on its coarsest mesh (fibres with their
   generations at every point, the three-field wall) for its first 16 simulated days, with
   --threads 1 and --threads 2: wall seconds and the ratio. Pairs run in turn (1 2 1 2 ...)
   so that a drifting machine moves both alike.

  bench/bench_solvers.py [--pairs N] [--quick] [--large] [--no-threads]
                                                     (binary: $THROMBOSIM_BIN)
"""
import os
import re
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
BIN = os.environ.get("THROMBOSIM_BIN", os.path.join(REPO, "build", "thrombosim"))
DONE = re.compile(r"done: (\d+) steps, (\d+) Newton iterations")
SIZE = re.compile(r"(\d+) cells, (\d+) dofs")


LINEAR = re.compile(r"(\d+) linear iterations")


def run(prm, sets, out, threads=1):
    """Process wall seconds, steps, Newton iterations, dofs, linear iterations, peak MB."""
    timer = ["/usr/bin/time", "-f", "maxrss %M"] if os.path.exists("/usr/bin/time") else []
    cmd = timer + [BIN, "run", prm, "-o", out, "--threads", str(threads), "--set",
                   "Output/VTU=false"]
    for s in sets:
        cmd += ["--set", s]
    t0 = time.monotonic()
    p = subprocess.run(cmd, check=True, capture_output=True, text=True)
    wall = time.monotonic() - t0
    m, z = DONE.search(p.stdout), SIZE.search(p.stdout)
    lin = LINEAR.search(p.stdout)
    rss = re.search(r"maxrss (\d+)", p.stderr)
    return (wall, int(m.group(1)), int(m.group(2)), int(z.group(2)),
            int(lin.group(1)) if lin else 0, int(rss.group(1)) / 1024 if rss else 0.)


def solvers(quick, large):
    prm = os.path.join(REPO, "examples", "terzaghi", "terzaghi.prm")
    meshes = ["1, 1, 8", "2, 2, 16", "3, 3, 32"]
    if not quick:
        meshes += ["4, 4, 48", "6, 6, 64", "8, 8, 96"]
    if large:
        meshes += ["16, 16, 192"]
    print("== 3D consolidation, one rank, one thread: seconds per step (process wall / steps),")
    print("   FGMRES iterations per Newton iteration, peak MB")
    print("| mesh | dofs | KLU s/step | MUMPS s/step | AMG s/step | AMG its/Newton | "
          "MUMPS MB | AMG MB | MUMPS / AMG |")
    print("|---|---|---|---|---|---|---|---|---|")
    for mesh in meshes:
        sets = [f"Mesh/Box subdivisions={mesh}", "Time/End time=30", "Time/Initial step=10",
                "Time/Maximum step=10", "Time/Must points=", "Output/Probes="]
        cells = 1
        for n in mesh.split(","):
            cells *= int(n)
        k = run(prm, sets + ["Linear solver/Type=klu"], "/tmp/bench-solvers-klu") \
            if cells <= 800 else None
        m = run(prm, sets + ["Linear solver/Type=mumps"], "/tmp/bench-solvers-mumps") \
            if cells <= 2500 else None
        a = run(prm, sets + ["Linear solver/Type=amg"], "/tmp/bench-solvers-amg")
        f = lambda r: f"{r[0] / r[1]:.3f}" if r else "-"
        print(f"| {mesh} | {a[3]} | {f(k)} | {f(m)} | {f(a)} | {a[4] / a[2]:.1f} | "
              f"{m[5]:.0f} | {a[5]:.0f} | " if m else
              f"| {mesh} | {a[3]} | {f(k)} | - | {f(a)} | {a[4] / a[2]:.1f} | - | "
              f"{a[5]:.0f} | ", end="")
        print(f"{m[0] / a[0]:.2f} |" if m else "- |", flush=True)


def threads(pairs):
    prm = os.path.join(REPO, "examples", "thrombus", "thrombus_3d.prm")
    sets = ["Mesh/Vessel/Thrombus radial cells=2", "Mesh/Vessel/Wall radial cells=1",
            "Mesh/Vessel/Thrombus axial cells=4", "Mesh/Vessel/Wall axial cells=2",
            "Time/End time=1382400"]
    one, two = [], []
    for _ in range(pairs):
        one.append(run(prm, sets, "/tmp/bench-threads-1", 1)[0])
        two.append(run(prm, sets, "/tmp/bench-threads-2", 2)[0])
    ratios = [a / b for a, b in zip(one, two)]
    print("== threaded assembly: 3D quarter thrombus, coarsest mesh, day 0 to 16 (process wall)")
    print(f"1 thread : median {statistics.median(one):.1f} s  ({', '.join(f'{x:.1f}' for x in one)})")
    print(f"2 threads: median {statistics.median(two):.1f} s  ({', '.join(f'{x:.1f}' for x in two)})")
    print(f"speed-up 1 -> 2 threads, pair by pair: median {statistics.median(ratios):.2f} "
          f"(min {min(ratios):.2f}, max {max(ratios):.2f})")


def main():
    args = sys.argv[1:]
    pairs = int(args[args.index("--pairs") + 1]) if "--pairs" in args else 3
    quick = "--quick" in args
    solvers(quick, "--large" in args)
    if "--no-threads" not in args:
        threads(pairs)


if __name__ == "__main__":
    main()
