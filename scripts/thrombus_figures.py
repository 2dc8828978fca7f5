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
from matplotlib.collections import LineCollection  # noqa: E402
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
        fig.colorbar(sc, ax=ax, label=r"$\rho^{c,\beta}$ [$\mu$g/mm$^3$]")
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


WALL_REGION = 1   # the vessel mesh's material id of the wall (doc/thrombus.md, Set-up)
DPI = 110


def magnification(max_u, length):
    """The displacement's drawing factor: the largest of 1, 2, 5 x 10^k that draws @p max_u as at
    most 15 % of @p length, and 1 (true scale) when that is already visible."""
    if max_u <= 0 or 0.15 * length / max_u <= 1:
        return 1.0
    target = 0.15 * length / max_u
    decade = 10.0 ** math.floor(math.log10(target))
    return next(m * decade for m in (5, 2, 1) if m * decade <= target)


def outline(points, cells):
    """The edges of the union of @p cells (quadrilaterals, VTK order) that belong to one cell
    only, as point-index pairs; the VTU repeats a point in every cell, so edges are matched by
    their reference coordinates."""
    key = np.round(points[:, :2], 9)
    count = {}
    for c in cells:
        for a, b in zip(c, c[1:] + c[:1]):
            k = tuple(sorted((tuple(key[a]), tuple(key[b]))))
            count.setdefault(k, [0, (a, b)])[0] += 1
    return [ab for n, ab in count.values() if n == 1]


def displacement_frames(run_dir):
    """Per day of Fig. 7: reference points (r, z), u (r, z), the thrombus's and the wall's
    quadrilaterals."""
    records = pvd_records(run_dir)
    times = np.array([t for t, _ in records])
    frames = []
    for day in DISPLACEMENT_DAYS:
        i = row_at(times, day * DAY, "solution.pvd")
        pts, data, cells = read_vtu_fields(os.path.join(run_dir, records[i][1]), ["u", "region"])
        quads = [c for c in cells if len(c) == 4]
        wall = [c for c in quads if round(float(data["region"][c[0]])) == WALL_REGION]
        thrombus = [c for c in quads if round(float(data["region"][c[0]])) != WALL_REGION]
        frames.append({"X": pts[:, :2], "u": data["u"][:, :2], "thrombus": thrombus,
                       "wall": wall})
    return frames


def draw_figure7(run_dir):
    """Fig. 7 as the paper draws it: |u| over the deformed thrombus (x = X + m u, the factor m
    of magnification() shared by the panels and said in the title), the deformed wall's outline
    and the undeformed thrombus's outline; returns (figure, m)."""
    frames = displacement_frames(run_dir)
    ids = [sorted({i for c in f["thrombus"] for i in c}) for f in frames]
    mags = [np.linalg.norm(f["u"][i], axis=1) for f, i in zip(frames, ids)]
    length = max(np.ptp(f["X"][i, 1]) for f, i in zip(frames, ids))
    m = magnification(max(float(g.max()) for g in mags), length)
    vmax = max(float(g.max()) for g in mags) or 1.0
    extent = np.array([f["X"] + m * f["u"] for f in frames] + [f["X"] for f in frames])
    lo, hi = extent.reshape(-1, 2).min(axis=0), extent.reshape(-1, 2).max(axis=0)
    pad = 0.03 * (hi - lo)
    fig, axes = plt.subplots(1, len(DISPLACEMENT_DAYS), figsize=(2.6 * len(DISPLACEMENT_DAYS), 5.4),
                             dpi=DPI, sharey=True)
    fig.subplots_adjust(bottom=0.17, top=0.87)
    for ax, day, f in zip(axes, DISPLACEMENT_DAYS, frames):
        x = f["X"] + m * f["u"]
        tris = []
        for c in f["thrombus"]:
            tris += [[c[0], c[1], c[2]], [c[0], c[2], c[3]]]
        tcf = ax.tripcolor(x[:, 0], x[:, 1], np.array(tris), np.linalg.norm(f["u"], axis=1),
                           shading="gouraud", vmin=0.0, vmax=vmax, cmap="magma")
        ax.add_collection(LineCollection([f["X"][list(e)] for e in outline(f["X"], f["thrombus"])],
                                         colors="0.55", linewidths=0.8, linestyles="--",
                                         label="thrombus, undeformed"))
        ax.add_collection(LineCollection([x[list(e)] for e in outline(f["X"], f["wall"])],
                                         colors="black", linewidths=1.0, label="wall, deformed"))
        ax.set_xlim(lo[0] - pad[0], hi[0] + pad[0])
        ax.set_ylim(lo[1] - pad[1], hi[1] + pad[1])
        ax.set_aspect("equal")
        ax.set_title(f"{day:g} d", fontsize=10)
        ax.set_xlabel("r [mm]")
    axes[0].set_ylabel("z [mm]")
    fig.legend(handles=axes[0].collections[1:], loc="lower center", ncol=2, fontsize=8,
               frameon=False)
    fig.colorbar(tcf, ax=list(axes), label="|u| [mm] (true scale)", shrink=0.8)
    drawn = "true scale" if m == 1 else f"displacement drawn ×{m:g}"
    fig.suptitle(f"Fig. 7: |u| on the deformed thrombus ({drawn}), the deformed wall's outline")
    return fig, m


def figure7(run_dir, fig_dir):
    fig, _ = draw_figure7(run_dir)
    path = os.path.join(fig_dir, "fig7_displacement.png")
    fig.savefig(path, dpi=DPI)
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


# The fate indicators' axis labels with their units (doc/thrombus.md defines each column).
INDICATOR_LABELS = {
    "thrombus_volume": "∫ J dV [mm³]",
    "volume_change": "V / V(day 0) − 1 [–]",
    "fibrin_mass": "∫ ρ$_r^f$ dV [µg]",
    "collagen_mass": "∫ ρ$_r^c$ dV [µg]",
    "mean_fibrin_fraction_midplane": "ρ$_r^f$ / ρ$_0^f$, mean [–]",
    "min_fibrin_fraction_midplane": "ρ$_r^f$ / ρ$_0^f$, least [–]",
    "collagen_anisotropy_wall": "(ρ$^{c,z}$ + ρ$^{c,θ}$) / 2ρ$^{c,r}$ [–]",
    "axial_permeance": "∫ k$_{zz}$ dA [mm⁶/(N s)]",
    "interface_max_shear": "shear traction [MPa]",
    "interface_max_normal": "normal traction [MPa]",
    "axial_modulus_midplane": "c$_{zzzz}$ [MPa]",
    "axial_stiffness_section": "E A [N]",
}


def draw_summary(rows):
    """The fate indicators against time, one panel per summary.csv column, each axis with its
    unit; returns the figure."""
    # A column without any value (no interface in the mesh) has no panel.
    keys = [k for k in rows[0] if k != "time_days" and any(math.isfinite(r[k]) for r in rows)]
    missing = [k for k in keys if k not in INDICATOR_LABELS]
    if missing:
        raise RuntimeError(f"summary.csv columns without a label and unit: {missing}")
    t = [r["time_days"] for r in rows]
    fig, axes = plt.subplots(2, (len(keys) + 1) // 2, figsize=(17, 6.4), dpi=DPI)
    for ax, k in zip(axes.flat, keys):
        ax.plot(t, [r[k] for r in rows], "-", color="#1b9e77")
        ax.set_title(k, fontsize=9)
        ax.set_xlabel("t [days]")
        ax.set_ylabel(INDICATOR_LABELS[k], fontsize=8)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(keys):]:
        ax.axis("off")
    fig.suptitle("The thrombus's fate indicators (summary.csv)")
    fig.tight_layout()
    return fig


def figure_summary(rows, fig_dir):
    fig = draw_summary(rows)
    path = os.path.join(fig_dir, "summary.png")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def figures(run_dir, fig_dir):
    os.makedirs(fig_dir, exist_ok=True)
    written = [figure5(run_dir, fig_dir), figure6b(run_dir, fig_dir), figure7(run_dir, fig_dir)]
    rows = summary(run_dir)
    written.append(write_summary(run_dir, rows))
    written.append(figure_summary(rows, fig_dir))
    return written
