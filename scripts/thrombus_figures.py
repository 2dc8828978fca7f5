"""The occlusive thrombus's figures and fate indicators from a run's files (MODEL.md sections
7 and 8; the paper's Figs. 5, 6B and 7), drawn with matplotlib (Agg); VTU read with VTK.

  figures(run_dir, fig_dir)  -> list of written files; also writes run_dir/summary.csv

What is read: probes.csv (the mid-plane probes mid_rNNN at r = NNN/100 mm, z = 0, and the
locations loc1..loc4), probe_<name>_collagen.csv (the 45 directions; in the axisymmetric
embedding the direction components are (r, z, theta)), amounts.csv (mixture volume, fibre
masses), log.txt, solution.pvd with its .pvtu files (u, region, sigma_rr, sigma_rz).
"""

import csv
import math
import os
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DAY = 86400.0
PROFILE_DAYS = [0.0, 0.125, 7.0, 14.0, 28.0, 56.0]   # Fig. 5
DISPLACEMENT_DAYS = [0.0, 7.0, 14.0, 28.0, 56.0]      # Fig. 7
SPHERE_DAY = 14.0                                     # Fig. 6B
COLOURS = ["#000000", "#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e"]

# Table 1 values the indicators use (the defaults of the thrombus example).
RHO0 = 2.0            # ug/mm^3, reference density of fibrin and collagen
P0, P1 = 0.0, 0.91    # permeability, mm^4/(N s)
D0_PL, D1_PL = 2.5e-3, 0.5e-4   # plasmin(ogen) diffusivity, mm^2/s


def read_table(path):
    """Rows of a CSV with one header line after optional '#' lines: (header, rows, comments)."""
    comments, rows, header = [], [], None
    with open(path, newline="") as f:
        for row in csv.reader(f):
            if not row:
                continue
            if row[0].startswith("#"):
                comments.append(row)
            elif header is None:
                header = row
            else:
                rows.append([float(x) if x else float("nan") for x in row])  # empty: no value
    return header, np.array(rows), comments


def row_at(times, t, what):
    i = int(np.argmin(np.abs(times - t)))
    if abs(times[i] - t) > 1e-6 * max(1.0, abs(t)):
        raise RuntimeError(f"{what}: no row at t = {t} s (nearest {times[i]} s)")
    return i


def mid_plane_probes(header):
    names = sorted({c[:-len("_ur")] for c in header if c.startswith("mid_r") and c.endswith("_ur")})
    radii = [int(n[len("mid_r"):]) / 100.0 for n in names]
    order = np.argsort(radii)
    return [names[i] for i in order], np.array(radii)[order]


def profiles(run_dir):
    header, rows, _ = read_table(os.path.join(run_dir, "probes.csv"))
    col = {c: i for i, c in enumerate(header)}
    names, radii = mid_plane_probes(header)
    times = rows[:, col["time"]]
    out = {}
    for day in PROFILE_DAYS:
        i = row_at(times, day * DAY, "probes.csv")
        out[day] = {q: np.array([rows[i, col[f"{n}_{q}"]] for n in names])
                    for q in ("pl", "fb", "rho_f", "rho_c", "J", "pl_dzz")}
    return radii, out, header, rows, col


def figure5(run_dir, fig_dir):
    radii, prof, _, _, _ = profiles(run_dir)
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.6))
    panels = [("pl", "c$^{pl}$ [nmol/mm$^3$]"), ("fb", "c$^{fb}$ [nmol/mm$^3$]"),
              ("rho_f", r"$\rho_r^f$ [$\mu$g/mm$^3$]"), ("rho_c", r"$\rho_r^c$ [$\mu$g/mm$^3$]")]
    for ax, (q, label) in zip(axes, panels):
        for k, day in enumerate(PROFILE_DAYS):
            ax.plot(radii, prof[day][q], "o-", ms=3, color=COLOURS[k], label=f"{day:g} d")
        ax.set_xlabel("r [mm] (mid-plane)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("Fig. 5: radial profiles at the mid-plane")
    fig.tight_layout()
    path = os.path.join(fig_dir, "fig5_profiles.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def direction_table(run_dir, probe):
    header, rows, comments = read_table(os.path.join(run_dir, f"probe_{probe}_collagen.csv"))
    dirs = np.array([[float(x) for x in c[1:]] for c in comments[:3]]).T  # 45 x 3
    return rows[:, 0], rows[:, 1:], dirs


def figure6b(run_dir, fig_dir):
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.4))
    labels = {"loc1": "axis, mid-plane", "loc2": "r = 0.3, mid-plane",
              "loc3": "near the wall, mid-plane", "loc4": "near the wall and the blood"}
    for ax, probe in zip(axes, ["loc1", "loc2", "loc3", "loc4"]):
        times, rho, dirs = direction_table(run_dir, probe)
        i = row_at(times, SPHERE_DAY * DAY, f"probe_{probe}_collagen.csv")
        # Both points of each antipodal pair; the direction (r, z, theta) shown as the angle
        # from the axis (polar) and the angle in the r-theta plane (azimuth).
        d = np.vstack([dirs, -dirs])
        v = np.concatenate([rho[i], rho[i]])
        polar = np.degrees(np.arccos(np.clip(d[:, 1], -1, 1)))
        azim = np.degrees(np.arctan2(d[:, 2], d[:, 0]))
        sc = ax.scatter(azim, polar, c=v, s=60, cmap="viridis")
        fig.colorbar(sc, ax=ax, label=r"$\rho^{c,\beta}$")
        ax.set_title(f"{probe}: {labels[probe]}", fontsize=9)
        ax.set_xlabel("azimuth from r toward θ [deg]")
        ax.set_ylabel("angle from the axis z [deg]")
    fig.suptitle(f"Fig. 6B: collagen density per direction at {SPHERE_DAY:g} days")
    fig.tight_layout()
    path = os.path.join(fig_dir, "fig6b_collagen_sphere.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def pvd_records(run_dir):
    root = ET.parse(os.path.join(run_dir, "solution.pvd")).getroot()
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


def read_vtu_fields(path, fields):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    reader = vtk.vtkXMLPUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    pts = vtk_to_numpy(grid.GetPoints().GetData())
    pd = grid.GetPointData()
    data = {f: vtk_to_numpy(pd.GetArray(f)) for f in fields}
    cells = []
    for c in range(grid.GetNumberOfCells()):
        ids = grid.GetCell(c).GetPointIds()
        cells.append([ids.GetId(k) for k in range(ids.GetNumberOfIds())])
    return pts, data, cells


def figure7(run_dir, fig_dir):
    records = pvd_records(run_dir)
    times = np.array([t for t, _ in records])
    fig, axes = plt.subplots(1, len(DISPLACEMENT_DAYS), figsize=(3.2 * len(DISPLACEMENT_DAYS), 4.2))
    frames = []
    for day in DISPLACEMENT_DAYS:
        i = row_at(times, day * DAY, "solution.pvd")
        pts, data, cells = read_vtu_fields(os.path.join(run_dir, records[i][1]), ["u"])
        frames.append((pts, np.linalg.norm(data["u"], axis=1), cells))
    vmax = max(f[1].max() for f in frames) or 1.0
    for ax, day, (pts, mag, cells) in zip(axes, DISPLACEMENT_DAYS, frames):
        tris = []
        for c in cells:  # quadrilateral patches, VTK order (counter-clockwise)
            if len(c) == 4:
                tris += [[c[0], c[1], c[2]], [c[0], c[2], c[3]]]
        tcf = ax.tripcolor(pts[:, 0], pts[:, 1], np.array(tris), mag, shading="gouraud",
                           vmin=0.0, vmax=vmax, cmap="magma")
        ax.set_aspect("equal")
        ax.set_title(f"{day:g} d", fontsize=10)
        ax.set_xlabel("r [mm]")
    axes[0].set_ylabel("z [mm]")
    fig.colorbar(tcf, ax=list(axes), label="|u| [mm]", shrink=0.8)
    fig.suptitle("Fig. 7: displacement magnitude over the r-z section")
    path = os.path.join(fig_dir, "fig7_displacement.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def axis_direction(dirs, axis):
    """The index of the microsphere direction closest to coordinate axis @p axis."""
    return int(np.argmax(np.abs(dirs[:, axis])))


def summary(run_dir):
    """The fate indicators per output row (see doc/thrombus.md for their definitions)."""
    header, rows, _ = read_table(os.path.join(run_dir, "probes.csv"))
    col = {c: i for i, c in enumerate(header)}
    names, radii = mid_plane_probes(header)
    ah, arows, _ = read_table(os.path.join(run_dir, "amounts.csv"))
    acol = {c: i for i, c in enumerate(ah)}
    t_c, rho_c_dir, dirs = direction_table(run_dir, "loc3")
    i_r, i_z, i_t = (axis_direction(dirs, a) for a in (0, 1, 2))
    # Area weights of the mid-plane probes (trapezoid rule in r with 2 pi r).
    w = np.zeros(len(radii))
    for k in range(len(radii) - 1):
        h = radii[k + 1] - radii[k]
        w[k] += math.pi * h * (radii[k] + h / 3.0)
        w[k + 1] += math.pi * h * (radii[k + 1] - h / 3.0)
    area = w.sum()
    v0 = None
    out = []
    for i in range(len(rows)):
        t = rows[i, col["time"]]
        if t < 0:
            continue
        j = int(np.argmin(np.abs(arows[:, acol["time"]] - t)))
        volume = arows[j, acol["mixture_volume"]]
        v0 = volume if v0 is None else v0
        rho_f = np.array([rows[i, col[f"{n}_rho_f"]] for n in names])
        dzz = np.array([rows[i, col[f"{n}_pl_dzz"]] for n in names])
        # k_zz = p0 + p1 J^-2 b_zz, and d_zz = d0 + d1 J^-2 b_zz under the same printed law
        kzz = P0 + P1 * (dzz - D0_PL) / D1_PL
        k = int(np.argmin(np.abs(t_c - t)))
        rc = rho_c_dir[k]
        radial = rc[i_r]
        aniso = (0.5 * (rc[i_z] + rc[i_t]) / radial) if radial > 0 else float("nan")
        out.append({
            "time_days": t / DAY,
            "thrombus_volume": volume,
            "volume_change": volume / v0 - 1.0,
            "fibrin_mass": arows[j, acol["fibrin"]],
            "collagen_mass": arows[j, acol["collagen"]],
            "mean_fibrin_fraction_midplane": float((w * rho_f).sum() / area / RHO0),
            "min_fibrin_fraction_midplane": float(rho_f.min() / RHO0),
            "collagen_anisotropy_wall": aniso,
            "axial_permeance": float((w * kzz).sum()),
        })
        # From amounts.csv (C++, io/reports.cc): the interface tractions and the modulus.
        for c in ("interface_max_shear", "interface_max_normal", "axial_modulus_midplane"):
            if c in acol:
                out[-1][c] = arows[j, acol[c]]
        if "axial_modulus_midplane" in acol:
            # The section's axial stiffness E A, A the current mid-plane area pi (R + u_r)^2.
            r_out = radii[-1] + rows[i, col[f"{names[-1]}_ur"]]
            out[-1]["axial_stiffness_section"] = arows[j, acol["axial_modulus_midplane"]] * math.pi * r_out ** 2
    return out


def write_summary(run_dir, rows):
    path = os.path.join(run_dir, "summary.csv")
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        wr.writeheader()
        for r in rows:
            # A value that does not exist (no interface, no section) is an empty field.
            wr.writerow({k: (f"{v:.10g}" if math.isfinite(v) else "") for k, v in r.items()})
    os.replace(tmp, path)
    return path


def figure_summary(rows, fig_dir):
    # A column without any value (no interface in the mesh) has no panel.
    keys = [k for k in rows[0] if k != "time_days" and any(math.isfinite(r[k]) for r in rows)]
    t = [r["time_days"] for r in rows]
    fig, axes = plt.subplots(2, (len(keys) + 1) // 2, figsize=(16, 6))
    for ax, k in zip(axes.flat, keys):
        ax.plot(t, [r[k] for r in rows], "-", color="#1b9e77")
        ax.set_title(k, fontsize=9)
        ax.set_xlabel("t [days]")
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(keys):]:
        ax.axis("off")
    fig.suptitle("The thrombus's fate indicators (summary.csv)")
    fig.tight_layout()
    path = os.path.join(fig_dir, "summary.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def figures(run_dir, fig_dir):
    os.makedirs(fig_dir, exist_ok=True)
    written = [figure5(run_dir, fig_dir), figure6b(run_dir, fig_dir), figure7(run_dir, fig_dir)]
    rows = summary(run_dir)
    written.append(write_summary(run_dir, rows))
    written.append(figure_summary(rows, fig_dir))
    return written
