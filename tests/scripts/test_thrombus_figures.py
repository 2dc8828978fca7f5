#!/usr/bin/python3
"""Test: `scripts/figures thrombus` runs the occlusive thrombus (coarse mesh, steps of at most a
day) and draws Figs. 5, 6B, 7 and the fate indicators from the run's files. Checks that every
figure is a PNG with content, that summary.csv has every column of doc/thrombus.md with finite
values from day 0 to day 56, and the indicators' closed-form or physical anchors: the volume
change starts at 0, fibrin mass falls and collagen mass rises, the permeance at day 0 equals
p0 + p1 (J^-2 b_zz ~ 1 there) times the section area to 2 %, and the section stiffness is the
modulus times the current section area.

  test_thrombus_figures.py OUT_DIR
"""
import csv
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
failures = []


def expect(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL: " + what)


def main():
    out = sys.argv[1]
    coarse = ["Mesh/Vessel/Thrombus radial cells=3", "Mesh/Vessel/Wall radial cells=1",
              "Mesh/Vessel/Thrombus axial cells=4", "Mesh/Vessel/Wall axial cells=2",
              "Time/Maximum step=86400", "Output/VTU every=1000000"]
    cmd = [os.path.join(REPO, "scripts", "figures"), "thrombus", "--out", out]
    for s in coarse:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    for name in ("fig5_profiles.png", "fig6b_collagen_sphere.png", "fig7_displacement.png",
                 "summary.png"):
        path = os.path.join(out, "figures", name)
        ok = os.path.isfile(path) and os.path.getsize(path) > 20000
        expect(ok, f"{name} missing or nearly empty")
        if ok:
            with open(path, "rb") as f:
                expect(f.read(8) == b"\x89PNG\r\n\x1a\n", f"{name} is not a PNG")
    with open(os.path.join(out, "summary.csv"), newline="") as f:
        # An empty field is a value that does not exist (no collagen yet: no anisotropy).
        rows = [{k: float(v) if v else math.nan for k, v in r.items()} for r in csv.DictReader(f)]
    columns = ["time_days", "thrombus_volume", "volume_change", "fibrin_mass", "collagen_mass",
               "mean_fibrin_fraction_midplane", "min_fibrin_fraction_midplane",
               "collagen_anisotropy_wall", "axial_permeance", "interface_max_shear",
               "interface_max_normal", "axial_modulus_midplane", "axial_stiffness_section"]
    expect(rows and list(rows[0].keys()) == columns, f"summary.csv columns: {list(rows[0].keys())}")
    expect(abs(rows[0]["time_days"]) < 1e-12 and abs(rows[-1]["time_days"] - 56) < 1e-9,
           "summary.csv does not run from day 0 to day 56")
    for r in rows:
        for c in columns:
            if c == "collagen_anisotropy_wall" and r["collagen_mass"] == 0:
                continue  # no collagen yet: no direction to compare
            expect(math.isfinite(r[c]), f"{c} not finite at day {r['time_days']}")
    first, last = rows[0], rows[-1]
    expect(first["volume_change"] == 0, "volume change does not start at 0")
    expect(last["fibrin_mass"] < 0.5 * first["fibrin_mass"], "fibrin mass did not fall")
    expect(last["collagen_mass"] > 1.0 and first["collagen_mass"] == 0, "collagen mass")
    # Day 0: k_zz = p0 + p1 J^-2 b_zz with J, b_zz within a few per cent of 1 (the stages
    # compact the ends only), over the section pi R^2 (the defaults: p0 = 0, p1 = 0.91).
    k0 = (0.0 + 0.91) * math.pi * 0.6 ** 2
    expect(abs(first["axial_permeance"] / k0 - 1) < 0.02,
           f"day-0 permeance {first['axial_permeance']} vs {k0}")
    for r in (first, last):
        expect(r["axial_modulus_midplane"] > 0 and r["interface_max_shear"] >= 0,
               f"modulus or shear at day {r['time_days']}")
        # E A with A between the reference and a 10 % compacted section
        ratio = r["axial_stiffness_section"] / (r["axial_modulus_midplane"] * math.pi * 0.36)
        expect(0.8 < ratio < 1.1, f"section stiffness / (modulus pi R^2) = {ratio}")
    expect(last["axial_modulus_midplane"] > 3 * first["axial_modulus_midplane"],
           "the collagen did not stiffen the section")
    print(f"thrombus figures: {len(rows)} summary rows; volume change {last['volume_change']:.4f}, "
          f"modulus {first['axial_modulus_midplane']:.4g} -> {last['axial_modulus_midplane']:.4g} MPa, "
          f"interface shear {last['interface_max_shear']:.4g}, normal {last['interface_max_normal']:.4g} MPa")
    if failures:
        print(f"{len(failures)} failure(s)")
        sys.exit(1)


if __name__ == "__main__":
    main()
