#!/usr/bin/python3
"""Benchmark of the linear solvers and the threaded assembly (issue 14). Not a test: it
prints figures and ratios.

1. 3D Terzaghi consolidation (examples/terzaghi, Q2/Q1, steps of 10 s) at growing meshes:
   seconds per step with KLU, MUMPS and FGMRES + field-split AMG (Linear solver/Type = klu |
   mumps | amg), FGMRES iterations per Newton iteration, and the peak memory of each process
   (one rank). KLU is left out above 25k unknowns (43 s per step there), MUMPS above 70k.
   --large adds a 1.4M-unknown mesh (AMG only; about 10 GB, many minutes per step).
2. The threaded assembly: the 3D quarter thrombus (fibres with their generations at every
   point, the three-field wall) on its default mesh for its first 4 simulated days, with
   --threads 1 and --threads 2: the assembly's seconds (the run's own "time:" line), the
   whole run's, and the ratios. Pairs run in turn (1 2 1 2 ...) so that a drifting machine
   moves both alike.
3. --scaling: strong and weak scaling of 3D consolidation with the amg solver at 1 and 2 MPI
   ranks x 1 and 2 threads per rank: seconds per step, FGMRES iterations per Newton
   iteration, the peak memory of the largest process, the seconds in assembly and in the
   solves, and the parallel efficiency t(1 rank) / (2 t(2 ranks)). Meshes of 10k and 77k
   unknowns, refinements of one cell shape; --large adds 0.5M and 1M unknowns (not 2 ranks x 2
   threads: about 11 GB and up to 9 minutes a run at 1M).
   Weak: a mesh of twice the cells on 2 ranks.

  bench/bench_solvers.py [--pairs N] [--quick] [--large] [--no-threads] [--no-solvers]
                         [--scaling]                 (binary: $THROMBOSIM_BIN)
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
PHASES = re.compile(r"time: assembly ([0-9.]+) s .*linear solves ([0-9.]+) s")


def run(prm, sets, out, threads=1, ranks=1, phases=False):
    """Process wall seconds, steps, Newton iterations, dofs, linear iterations, peak MB (the
    largest process); with phases also the seconds in assembly and in the linear solves."""
    timer = ["/usr/bin/time", "-f", "maxrss %M"] if os.path.exists("/usr/bin/time") else []
    mpi = ["mpirun", "-np", str(ranks), "--bind-to", "none"] if ranks > 1 else []
    cmd = timer + mpi + [BIN, "run", prm, "-o", out, "--threads", str(threads), "--set",
                         "Output/VTU=false"]
    for s in sets:
        cmd += ["--set", s]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    t0 = time.monotonic()
    p = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env)
    wall = time.monotonic() - t0
    m, z = DONE.search(p.stdout), SIZE.search(p.stdout)
    lin = LINEAR.search(p.stdout)
    rss = re.search(r"maxrss (\d+)", p.stderr)
    r = (wall, int(m.group(1)), int(m.group(2)), int(z.group(2)),
         int(lin.group(1)) if lin else 0, int(rss.group(1)) / 1024 if rss else 0.)
    if phases:
        f = PHASES.search(p.stdout)
        r += (float(f.group(1)), float(f.group(2)))
    return r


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
        sets = [f"Mesh/Box subdivisions={mesh}", "Mesh/Check size=false", "Time/End time=30", "Time/Initial step=10",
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
    sets = ["Time/End time=345600"]
    one, two = [], []
    for _ in range(pairs):
        one.append(run(prm, sets, "/tmp/bench-threads-1", 1, phases=True))
        two.append(run(prm, sets, "/tmp/bench-threads-2", 2, phases=True))
    med = statistics.median
    print(f"== threaded assembly: 3D quarter thrombus, default mesh ({one[0][3]} dofs), "
          "day 0 to 4, pairs in turn")
    for name, k in (("assembly", 6), ("linear solves", 7), ("whole run", 0)):
        a, b = [r[k] for r in one], [r[k] for r in two]
        ratios = [x / y for x, y in zip(a, b)]
        print(f"{name:14s}: 1 thread median {med(a):.1f} s, 2 threads {med(b):.1f} s; "
              f"speed-up pair by pair median {med(ratios):.2f} (min {min(ratios):.2f}, "
              f"max {max(ratios):.2f})")


def scaling(large):
    prm = os.path.join(REPO, "examples", "terzaghi", "terzaghi.prm")
    base = ["Time/End time=30", "Time/Initial step=10", "Time/Maximum step=10",
            "Time/Must points=", "Output/Probes=", "Linear solver/Type=amg"]
    # (n, n, nz) boxes of 1/4 x 1/4 x 1 mm, each refinement of the same cell shape (nz = 32 n / 3:
    # cells 2.67 times as wide as high, so that the iteration counts see the mesh size only),
    # and for the weak rows one of about twice the cells
    meshes = [(3, 32, (4, 36)), (6, 64, (8, 72))] + ([(12, 128, None), (15, 160, None)]
                                                     if large else [])
    print("== scaling, 3D consolidation, amg: s per step (process wall / steps), FGMRES its per "
          "Newton iteration, peak MB of the largest process, assembly and solve seconds")
    print("| mesh | dofs | ranks x threads | s/step | its/Newton | peak MB | assembly s | "
          "solves s | efficiency vs 1 rank x same threads |")
    print("|---|---|---|---|---|---|---|---|---|")
    for n, nz, weak in meshes:
        # the input check's memory estimate (25 kB per unknown) is conservative for amg
        sets = base + [f"Mesh/Box subdivisions={n}, {n}, {nz}", "Mesh/Check size=false"]
        configs = [(1, 1), (1, 2), (2, 1)] if n >= 12 else [(1, 1), (1, 2), (2, 1), (2, 2)]
        one_rank = {}
        for ranks, t in configs:
            r = run(prm, sets, f"/tmp/bench-scaling-{ranks}x{t}", t, ranks, phases=True)
            if ranks == 1:
                one_rank[t] = r[0]
            eff = f"{one_rank[t] / (2 * r[0]):.2f}" if ranks == 2 and t in one_rank else "-"
            print(f"| {n}, {n}, {nz} | {r[3]} | {ranks} x {t} | {r[0] / r[1]:.2f} | "
                  f"{r[4] / r[2]:.1f} | {r[5]:.0f} | {r[6]:.1f} | {r[7]:.1f} | {eff} |",
                  flush=True)
        if weak:
            wn, wz = weak
            sets = base + [f"Mesh/Box subdivisions={wn}, {wn}, {wz}"]
            r = run(prm, sets, "/tmp/bench-scaling-weak", 1, 2, phases=True)
            print(f"| {wn}, {wn}, {wz} (weak) | {r[3]} | 2 x 1 | {r[0] / r[1]:.2f} | "
                  f"{r[4] / r[2]:.1f} | {r[5]:.0f} | {r[6]:.1f} | {r[7]:.1f} | "
                  f"{one_rank[1] / r[0]:.2f} (weak: t(1 rank, N) / t(2 ranks, 2N)) |", flush=True)


def main():
    args = sys.argv[1:]
    pairs = int(args[args.index("--pairs") + 1]) if "--pairs" in args else 3
    quick = "--quick" in args
    if "--no-solvers" not in args:
        solvers(quick, "--large" in args and "--scaling" not in args)
    if "--no-threads" not in args:
        threads(pairs)
    if "--scaling" in args:
        scaling("--large" in args)


if __name__ == "__main__":
    main()
