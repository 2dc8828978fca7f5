#!/usr/bin/python3
"""The 3D quarter occlusive thrombus against the axisymmetric one on the same coarse mesh
(doc/thrombus.md, issue 11 item 5): both examples with 12 + 2 radial and 4 + 2 axial cells and
steps of at most 6 h, 56 days; prints, per field and day, the largest difference of the
mid-plane probes (13 radii) relative to the field's scale, and the run times. About 40 min on
two cores (the 3D run: 500 cells, 16,428 unknowns, 2.7 GB); finished runs are reused with
--reuse.

  bench/thrombus_3d_agreement.py [WORKDIR] [--reuse]   (binary: $THROMBOSIM_BIN, else build/)
"""
import csv
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
BIN = os.environ.get("THROMBOSIM_BIN", os.path.join(REPO, "build", "thrombosim"))
DAY = 86400.0
MESH = ["Mesh/Vessel/Thrombus radial cells=12", "Mesh/Vessel/Wall radial cells=2",
        "Mesh/Vessel/Thrombus axial cells=4", "Mesh/Vessel/Wall axial cells=2",
        "Time/Maximum step=21600", "Output/VTU=false"]
SCALE = {"pl": 2.5e-3, "rho_f": 2.0, "rho_c": 2.0, "fb": 1e-8}


def run(prm, out, reuse):
    if reuse and os.path.exists(os.path.join(out, "probes.csv")):
        return float("nan")
    cmd = [BIN, "run", os.path.join(REPO, "examples", "thrombus", prm), "-o", out]
    for s in MESH:
        cmd += ["--set", s]
    t0 = time.monotonic()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.monotonic() - t0


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    reuse = "--reuse" in sys.argv
    work = args[0] if args else "/tmp/thrombus-3d-agreement"
    os.makedirs(work, exist_ok=True)
    t2 = run("thrombus.prm", os.path.join(work, "axisymmetric"), reuse)
    t3 = run("thrombus_3d.prm", os.path.join(work, "3d"), reuse)
    print(f"axisymmetric {t2:.1f} s, 3D quarter {t3:.1f} s")
    a = list(csv.DictReader(open(os.path.join(work, "axisymmetric", "probes.csv"))))
    b = list(csv.DictReader(open(os.path.join(work, "3d", "probes.csv"))))
    radii = [k for k in range(0, 61, 5)]
    print("| field | " + " | ".join(f"day {d}" for d in (7, 14, 28, 56)) + " |")
    print("|---|---|---|---|---|")
    worst_all = 0.0
    for q in SCALE:
        cells = []
        for day in (7, 14, 28, 56):
            ra = min(a, key=lambda r: abs(float(r["time"]) - day * DAY))
            rb = min(b, key=lambda r: abs(float(r["time"]) - day * DAY))
            worst, where = 0.0, 0
            for k in radii:
                key = f"mid_r{k:03d}_{q}"
                d = abs(float(ra[key]) - float(rb[key])) / SCALE[q]
                if d > worst:
                    worst, where = d, k
            worst_all = max(worst_all, worst)
            cells.append(f"{100 * worst:.2g} % (r = {where / 100:.2f})")
        print(f"| {q} | " + " | ".join(cells) + " |")
    print(f"largest: {100 * worst_all:.2f} % of the field's scale")
    return 0


if __name__ == "__main__":
    sys.exit(main())
