#!/usr/bin/python3
"""Mesh and step convergence of the occlusive thrombus (doc/thrombus.md): the mid-plane
rho_r^f, rho_r^c and c^fb at r = 0, 0.3 and 0.5 mm at days 14 and 56 on three meshes (the
thrombus's radial cells doubled each time; one more with the axial cells doubled) and two step
sizes, with the observed convergence. Prints a Markdown table.

  bench/thrombus_convergence.py [WORKDIR]     (binary: $THROMBOSIM_BIN, else build/thrombosim)
  bench/thrombus_convergence.py --bdf2 [WORKDIR] [--set Section/Name=value ...]

--bdf2 (issue 27): the step order of backward Euler and BDF2 on the default mesh, three step
sets each halving the step as a function of time (the initial step, the growth factor minus 1
and the maximum step halved; every step grows, Easy iterations = 100), the observed order
from the ratio of successive differences; the reference, the fine mesh (48 radial cells) with
BDF2 on the finest set; and the runs of the default mesh at few steps (CANDIDATES below, the
examples' settings as they are with --set added to every candidate), each with its largest
difference to the reference.
"""
import csv
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
BIN = os.environ.get("THROMBOSIM_BIN", os.path.join(REPO, "build", "thrombosim"))
PRM = os.path.join(REPO, "examples", "thrombus", "thrombus.prm")
DAY = 86400.0
MESHES = {"coarse": (12, 2, 4, 2), "default": (24, 2, 4, 2), "fine": (48, 2, 4, 2),
          "default, axial x2": (24, 2, 8, 4)}
STEPS = {"dt": ("60", "21600"), "dt/2": ("30", "10800")}
PROBES = "Output/Probes=r0: 0 0; r03: 0.3 0; r05: 0.5 0"
QUANTITIES = [(p, q) for p in ("r0", "r03", "r05") for q in ("rho_f", "rho_c", "fb")]


# --bdf2: the step sets (initial step, growth factor, maximum step); the step as a function of
# the time since the last must-point is min(initial + (growth - 1) t, maximum), halved by each.
LEVELS = [("h", ("120", "2", "43200")), ("h/2", ("60", "1.5", "21600")),
          ("h/4", ("30", "1.25", "10800"))]
INTEGRATORS = {"BE": "backward Euler", "BDF2": "BDF2"}
# --bdf2: few-step runs of the default mesh, BDF2 (the examples' other settings).
CANDIDATES = {
    "1 h, x1.5, 1.5 d (the default)": ["Time/Tolerance=0"],
    "1200 s, x2, 2 d": ["Time/Tolerance=0", "Time/Initial step=1200", "Time/Growth factor=2",
                        "Time/Maximum step=172800"],
    "1 h, x2, 1 d": ["Time/Tolerance=0", "Time/Initial step=3600", "Time/Growth factor=2",
                     "Time/Maximum step=86400"],
    "tol 1e-1": ["Time/Tolerance=1e-1", "Time/Initial step=3600", "Time/Growth factor=2",
                 "Time/Maximum step=345600"],
}


def run(work, mesh, steps, extra=()):
    nr, nw, na, naw = MESHES[mesh]
    out = os.path.join(work, f"{mesh}-{steps.replace('/', '')}".replace(" ", "_"))
    sets = [f"Mesh/Vessel/Thrombus radial cells={nr}", f"Mesh/Vessel/Wall radial cells={nw}",
            f"Mesh/Vessel/Thrombus axial cells={na}", f"Mesh/Vessel/Wall axial cells={naw}"]
    if steps in STEPS:
        # The backward-Euler table of doc/thrombus.md: the settings of the default before
        # issue 27 (the examples' default is now BDF2, steps from 1 h growing by 2 to a day).
        sets += [f"Time/Initial step={STEPS[steps][0]}", f"Time/Maximum step={STEPS[steps][1]}",
                 "Time/Integrator=backward Euler", "Time/Tolerance=0", "Time/Growth factor=1.5"]
    sets += list(extra) + [PROBES, "Output/VTU=false"]
    cmd = [BIN, "run", PRM, "-o", out]
    for s in sets:
        cmd += ["--set", s]
    t0 = time.monotonic()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    seconds = time.monotonic() - t0
    rows = list(csv.DictReader(open(os.path.join(out, "probes.csv"))))
    values = {}
    for day in (14.0, 56.0):
        r = min(rows, key=lambda r: abs(float(r["time"]) - day * DAY))
        for p, q in QUANTITIES:
            values[(day, p, q)] = float(r[f"{p}_{q}"])
    return values, seconds, len(rows) - 1


def difference(v, ref):
    """The largest difference to the reference over the quantities, relative to each one's
    scale (rho0 = 2 for the densities, the wall's 1e-8 for c^fb): (percent, the quantity)."""
    scale = {"rho_f": 2., "rho_c": 2., "fb": 1e-8}
    worst = max(v, key=lambda k: abs(v[k] - ref[k]) / scale[k[2]])
    return 100 * abs(v[worst] - ref[worst]) / scale[worst[2]], worst


def name(k):
    return f"{k[1]} {k[2]} d{int(k[0])}"


def bdf2_study(work, extra):
    """The --bdf2 study (see the file's comment); prints Markdown tables."""
    results = {}
    for integ, choice in INTEGRATORS.items():
        for level, (dt0, growth, dtmax) in LEVELS:
            sets = [f"Time/Integrator={choice}", "Time/Tolerance=0", "Time/Easy iterations=100",
                    f"Time/Initial step={dt0}", f"Time/Growth factor={growth}",
                    f"Time/Maximum step={dtmax}"]
            key = ("default", f"{integ} {level}")
            results[key] = run(work, "default", key[1].replace("/", ""), sets)
            print(f"{key[1]:10s} {results[key][1]:7.1f} s {results[key][2]} steps", flush=True)
    dt0, growth, dtmax = LEVELS[-1][1]
    fine = ["Time/Integrator=BDF2", "Time/Tolerance=0", "Time/Easy iterations=100",
            f"Time/Initial step={dt0}", f"Time/Growth factor={growth}",
            f"Time/Maximum step={dtmax}"]
    results[("fine", "BDF2 h/4")] = run(work, "fine", "BDF2 h4", fine)
    ref = results[("fine", "BDF2 h/4")][0]
    for cand, sets in CANDIDATES.items():
        key = ("default", cand)
        results[key] = run(work, "default", cand.replace("/", ""),
                           ["Time/Integrator=BDF2"] + sets + list(extra))
        print(f"{cand:10s} {results[key][1]:7.1f} s {results[key][2]} steps", flush=True)
    keys = sorted(ref)
    print()
    print("| mesh | steps | wall s | steps | " + " | ".join(name(k) for k in keys) +
          " | largest difference to the reference |")
    print("|---" * (5 + len(keys)) + "|")
    for (mesh, steps), (v, s, n) in results.items():
        d, worst = difference(v, ref)
        print(f"| {mesh} | {steps} | {s:.1f} | {n} | " +
              " | ".join(f"{v[k]:.5g}" for k in keys) + f" | {d:.2f} % ({name(worst)}) |")
    print()
    print("observed order (log2 of the ratio of successive differences), day-14 collagen:")
    for integ in INTEGRATORS:
        v = [results[("default", f"{integ} {level}")][0] for level, _ in LEVELS]
        for p in ("r0", "r03", "r05"):
            k = (14.0, p, "rho_c")
            d1, d2 = v[0][k] - v[1][k], v[1][k] - v[2][k]
            order = math.log2(abs(d1 / d2)) if d2 != 0 and d1 != 0 else float("nan")
            print(f"  {integ:4s} {p:3s}: {v[0][k]:.5f} {v[1][k]:.5f} {v[2][k]:.5f}, "
                  f"differences {d1:.2e} {d2:.2e}, order {order:.2f}")
    return 0


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--bdf2":
        args = sys.argv[2:]
        work = args.pop(0) if args and not args[0].startswith("--") else "/tmp/thrombus-bdf2"
        os.makedirs(work, exist_ok=True)
        extra = [a for i, a in enumerate(args) if i > 0 and args[i - 1] == "--set"]
        return bdf2_study(work, extra)
    work = sys.argv[1] if len(sys.argv) > 1 else "/tmp/thrombus-convergence"
    os.makedirs(work, exist_ok=True)
    results = {}
    for mesh in MESHES:
        for steps in (STEPS if "axial" not in mesh else ["dt"]):
            results[(mesh, steps)] = run(work, mesh, steps)
            print(f"{mesh:8s} {steps:5s} {results[(mesh, steps)][1]:7.1f} s "
                  f"{results[(mesh, steps)][2]} steps", flush=True)
    ref = results[("fine", "dt/2")][0]
    print()
    print("| mesh | steps | wall s | steps | " + " | ".join(
        f"{p} {q} d{int(day)}" for day in (14.0, 56.0) for p, q in QUANTITIES) + " |")
    print("|---" * (4 + 2 * len(QUANTITIES)) + "|")
    for (mesh, steps), (v, s, n) in results.items():
        print(f"| {mesh} | {steps} | {s:.1f} | {n} | " + " | ".join(
            f"{v[(day, p, q)]:.5g}" for day in (14.0, 56.0) for p, q in QUANTITIES) + " |")
    print()
    print("largest relative difference to fine, dt/2 (quantities above 1 % of their scale):")
    scale = {q: max(abs(v[(d, p, qq)]) for (v, _, _) in results.values() for (d, p, qq) in v
                    if qq == q) for _, q in QUANTITIES}
    for (mesh, steps), (v, s, n) in results.items():
        worst = max(v, key=lambda k: abs(v[k] - ref[k]) / scale[k[2]])
        print(f"  {mesh:18s} {steps:5s}: {100 * abs(v[worst] - ref[worst]) / scale[worst[2]]:.2f} %"
              f" of the quantity's scale (the largest: {worst[1]} {worst[2]} day {int(worst[0])})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
