#!/usr/bin/python3
"""Test: `scripts/figures thrombus` runs the occlusive thrombus (coarse mesh, steps of at most a
day) and draws Figs. 5, 6B, 7 and the fate indicators from the run's files. Checks that every
figure is a PNG with content, that summary.csv has every column of doc/thrombus.md with finite
values from day 0 to day 56, and the indicators' closed-form or physical anchors: the volume
change starts at 0, fibrin mass falls and collagen mass rises, the permeance at day 0 equals
p0 + p1 (J^-2 b_zz ~ 1 there) times the section area to 2 %, and the section stiffness is the
modulus times the current section area. The figures by content: the PNG files are the figures
the test inspects (redrawn, pixel for pixel); Fig. 7 is drawn on the deformed configuration (its
axes span the deformed extent read from the VTU files here, and the image is blank between the
undeformed and the deformed end of the thrombus), with the wall's outline (dark pixels on the
deformed wall), the magnification said in its title; every axis says its unit.

  test_thrombus_figures.py OUT_DIR
"""
import csv
import io
import math
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "scripts"))
failures = []
DAY = 86400.0
# The units each fate indicator's axis must say (doc/thrombus.md's table).
UNITS = {"thrombus_volume": "[mm³]", "volume_change": "[–]", "fibrin_mass": "[µg]",
         "collagen_mass": "[µg]", "mean_fibrin_fraction_midplane": "[–]",
         "min_fibrin_fraction_midplane": "[–]", "collagen_anisotropy_wall": "[–]",
         "axial_permeance": "[mm⁶/(N s)]", "interface_max_shear": "[MPa]",
         "interface_max_normal": "[MPa]", "axial_modulus_midplane": "[MPa]",
         "axial_stiffness_section": "[N]"}


def expect(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL: " + what)


def same_pixels(fig, path):
    """The figure redrawn is the PNG file, pixel for pixel; returns the PNG's pixels."""
    import matplotlib.image
    import numpy as np
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=fig.dpi)
    buf.seek(0)
    drawn = matplotlib.image.imread(buf)
    saved = matplotlib.image.imread(path)
    expect(drawn.shape == saved.shape and np.array_equal(drawn, saved),
           f"{os.path.basename(path)} is not the figure the test inspects")
    return saved


def vtu_at(out, day):
    """(reference points r z, u r z, region) of the VTU at @p day, read with VTK here."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    root = ET.parse(os.path.join(out, "solution.pvd")).getroot()
    records = [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]
    t, name = min(records, key=lambda r: abs(r[0] - day * DAY))
    expect(abs(t - day * DAY) < 1.0, f"no VTU at day {day}")
    reader = vtk.vtkXMLPUnstructuredGridReader()
    reader.SetFileName(os.path.join(out, name))
    reader.Update()
    g = reader.GetOutput()
    pd = g.GetPointData()
    return (vtk_to_numpy(g.GetPoints().GetData())[:, :2],
            vtk_to_numpy(pd.GetArray("u"))[:, :2], vtk_to_numpy(pd.GetArray("region")))


def pixel(fig, ax, png, x, y):
    """The PNG's RGB at data point (x, y) of @p ax."""
    px, py = ax.transData.transform((x, y))
    return png[int(round(png.shape[0] - py)), int(round(px)), :3]


def check_figure7(out):
    """Fig. 7 on the deformed configuration, with the wall's outline, in units."""
    import matplotlib.pyplot as plt
    import numpy as np
    import thrombus_figures as tf
    fig, m = tf.draw_figure7(out)
    png = same_pixels(fig, os.path.join(out, "figures", "fig7_displacement.png"))
    title = fig._suptitle.get_text()
    said = re.search(r"×(\d+(\.\d+)?)", title)
    expect((said and float(said.group(1)) == m) or (m == 1 and "true scale" in title),
           f"Fig. 7's title does not say the magnification {m}: {title!r}")
    days = tf.DISPLACEMENT_DAYS
    panels = [a for a in fig.axes if a.get_title().endswith(" d")]
    expect(len(panels) == len(days), f"Fig. 7 has {len(panels)} day panels")
    frames = [vtu_at(out, d) for d in days]
    pts = np.vstack([X + m * u for X, u, _ in frames] + [X for X, _, _ in frames])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = hi - lo
    for ax, day in zip(panels, days):
        for k, lim in enumerate((ax.get_xlim(), ax.get_ylim())):
            expect(lim[0] <= lo[k] and lim[1] >= hi[k] and lim[0] > lo[k] - 0.1 * span[k]
                   and lim[1] < hi[k] + 0.1 * span[k],
                   f"Fig. 7, day {day}: axis {'rz'[k]} {lim} does not span the deformed extent "
                   f"{lo[k]:.4f} .. {hi[k]:.4f}")
        expect("[mm]" in ax.get_xlabel(), f"Fig. 7 r label {ax.get_xlabel()!r} has no unit")
    expect("[mm]" in panels[0].get_ylabel(), f"Fig. 7 z label {panels[0].get_ylabel()!r}")
    bar = [a for a in fig.axes if a not in panels]
    expect(bar and "[mm]" in bar[0].get_ylabel(), "Fig. 7's colour bar has no unit")
    # Day 56: the thrombus's end on the axis (reference z = 2) is drawn at 2 + m u_z; between
    # the two the image is blank (an undeformed drawing fills it), below it coloured.
    X, u, region = frames[-1]
    top = [i for i in range(len(X)) if region[i] == 0 and abs(X[i, 0]) < 1e-6
           and abs(X[i, 1] - 2.0) < 1e-6]
    ax = panels[-1]
    z_top = 2.0 + m * u[top[0], 1]
    gap = (ax.transData.transform((0, 2.0)) - ax.transData.transform((0, z_top)))[1]
    expect(gap >= 8, f"Fig. 7, day 56: the end moved {gap:.1f} px only (u_z {u[top[0], 1]:.3g})")
    r = 0.15 * 0.6
    blank = pixel(fig, ax, png, r, 0.5 * (2.0 + z_top))
    filled = pixel(fig, ax, png, r, 0.5 * z_top)
    expect(blank.min() > 0.95, f"Fig. 7, day 56: colour {blank} above the deformed end")
    expect(filled.max() - filled.min() > 0.05 or filled.max() < 0.9,
           f"Fig. 7, day 56: no colour {filled} inside the deformed thrombus")
    # The deformed wall's outer surface at z = 3 (beyond the thrombus) is a dark line.
    outer = [i for i in range(len(X)) if region[i] == 1 and abs(X[i, 0] - 0.7) < 1e-6]
    i = min(outer, key=lambda j: abs(X[j, 1] - 3.0))
    px, py = ax.transData.transform(X[i] + m * u[i])
    row, col = int(round(png.shape[0] - py)), int(round(px))
    dark = png[row - 2:row + 3, col - 2:col + 3, :3].max(axis=2).min()
    expect(dark < 0.5, f"Fig. 7, day 56: no wall outline at the deformed wall (darkest {dark})")
    plt.close(fig)
    print(f"Fig. 7: displacement drawn x{m:g}; the end at day 56 drawn {gap:.0f} px below the "
          f"undeformed one; axes {lo.round(3)} .. {hi.round(3)} mm")


def check_summary_figure(out, rows):
    """summary.png: each panel the column it names, against t in days, its axis in units."""
    import matplotlib.pyplot as plt
    import numpy as np
    import thrombus_figures as tf
    fig = tf.draw_summary(tf.summary(out))
    same_pixels(fig, os.path.join(out, "figures", "summary.png"))
    panels = [a for a in fig.axes if a.get_title()]
    expect(sorted(a.get_title() for a in panels) == sorted(UNITS),
           f"summary.png panels {[a.get_title() for a in panels]}")
    for ax in panels:
        k = ax.get_title()
        expect(UNITS.get(k, "?") in ax.get_ylabel(),
               f"summary.png {k}: axis label {ax.get_ylabel()!r} lacks {UNITS.get(k)}")
        expect(ax.get_xlabel() == "t [days]", f"summary.png {k}: x label {ax.get_xlabel()!r}")
        y = ax.get_lines()[0].get_ydata()
        ref = [r[k] for r in rows]
        expect(len(y) == len(ref) and np.allclose(y, ref, rtol=1e-8, equal_nan=True),
               f"summary.png {k}: the curve is not summary.csv's column")
    plt.close(fig)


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
    check_figure7(out)
    check_summary_figure(out, rows)
    print(f"thrombus figures: {len(rows)} summary rows; volume change {last['volume_change']:.4f}, "
          f"modulus {first['axial_modulus_midplane']:.4g} -> {last['axial_modulus_midplane']:.4g} MPa, "
          f"interface shear {last['interface_max_shear']:.4g}, normal {last['interface_max_normal']:.4g} MPa")
    if failures:
        print(f"{len(failures)} failure(s)")
        sys.exit(1)


if __name__ == "__main__":
    main()
