#!/usr/bin/python3
"""Mesh and step convergence of the occlusive thrombus (doc/thrombus.md): the mid-plane
rho_r^f, rho_r^c and c^fb at r = 0, 0.3 and 0.5 mm at days 14 and 56 on three meshes (the
thrombus's radial cells doubled each time; one more with the axial cells doubled) and two step
sizes, with the observed convergence. Prints a Markdown table.

  bench/thrombus_convergence.py [WORKDIR]     (binary: $THROMBOSIM_BIN, else build/thrombosim)
"""
import csv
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


def run(work, mesh, steps):
    nr, nw, na, naw = MESHES[mesh]
    out = os.path.join(work, f"{mesh}-{steps.replace('/', '')}")
    sets = [f"Mesh/Vessel/Thrombus radial cells={nr}", f"Mesh/Vessel/Wall radial cells={nw}",
            f"Mesh/Vessel/Thrombus axial cells={na}", f"Mesh/Vessel/Wall axial cells={naw}",
            f"Time/Initial step={STEPS[steps][0]}", f"Time/Maximum step={STEPS[steps][1]}",
            PROBES, "Output/VTU=false"]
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


def main():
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
