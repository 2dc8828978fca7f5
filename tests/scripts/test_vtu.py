#!/usr/bin/python3
"""Requirement: every .vtu and .pvtu the program writes opens in VTK's own XML readers (the
readers ParaView uses) with the right number of points and cells and the documented field
names as point data, and its values are right: interior, non-zero values of the displacement,
the pressures, the concentrations, the stresses, J, the fluid flux and the fibre fields agree
with references the VTU writer has no part in. For a 3D case (on one and two MPI ranks), an
axisymmetric case with a solid-only region and solutes, and a thrombus case with fibres.

  tests/scripts/test_vtu.py [WORKDIR]      (binary: $THROMBOSIM_BIN, else build/thrombosim)

The references:
- probes.csv of the same run (read with the csv module): the value at a probe is found by
  locating the point and evaluating the FE field there, a different code path from the VTU's
  values at each cell's vertices; the probes sit on interior mesh vertices where the compared
  values are neither zero nor boundary values (checked: each compared column is non-zero at
  the last time), so the two must agree to the VTU's single precision (6e-8 relative; 1e-6
  allowed, plus 1e-7 of the column's largest value for values near zero early in the run).
- closed forms of Terzaghi's column (laterally confined, lambda = 0, load T on top): the
  total stress sigma_zz = -T in every cell (the discrete equilibrium fixes each cell's mean
  of P_zZ, and sigma_zz = P_zZ for F = diag(1, 1, F_zz)); sigma_xx = sigma_yy = -p (the
  effective lateral stress mu/J (b_xx - 1) is zero for F_xx = 1); each cell's mean J is
  1 + (u_z top - u_z bottom) / h of its vertex values (J = F_zz = 1 + du_z/dZ, u_z quadratic
  in Z: the Gauss mean is exact); its mean p the mean of p_tilde at its 8 vertices (p_tilde
  trilinear); its mean w_z = -k (dp/dZ) / F_zz = -k dp_tilde / (h J) (Darcy's law, k = p0).
- the material-point driver (`thrombosim point`) on the same homogeneous case (the fibre
  example is homogeneous and drained): J, the stresses, rho_f, rho_c, phi_s and the stretches
  in every cell; u_x = 0.25 x (the prescribed stretch) and u_z = (lambda_z - 1) z at every
  vertex; and the mean fibre stretches from the driver's per-direction densities, the 45
  directions and their weights (data/microsphere45.csv): sum_b w_b rho_b sqrt(IV_b) / sum_b
  w_b rho_b with IV_b = N_b C N_b (fibrin's natural state is the reference one; so is the
  initial collagen's, whose stretch sqrt(lambda_p^2 IV / IV_g) with IV_g = lambda_p^2 is
  sqrt(IV_b) too).
"""
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
BIN = os.environ.get("THROMBOSIM_BIN", os.path.join(REPO, "build", "thrombosim"))

# The VTU's values are single precision: 6e-8 relative rounding; 1e-6 allowed.
FLOAT = 1e-6

failures = []


def expect(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL: " + message)
    return condition


def run(case, out, sets, np=1, command="run"):
    cmd = [BIN, command, os.path.join(REPO, case), "-o", out]
    for s in sets:
        cmd += ["--set", s]
    if np > 1:
        cmd = ["mpirun", "-np", str(np)] + cmd
    env = dict(os.environ)
    env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=300, env=env)
    if r.returncode != 0:
        print(r.stdout)
    expect(r.returncode == 0, "%s: exit status %d" % (case, r.returncode))


def read_table(path):
    """Rows of a CSV file as dicts of floats, and its '# name,v1,v2,...' comment lines."""
    with open(path, newline="") as f:
        lines = f.read().split("\n")
    comments = {}
    for l in lines:
        if l.startswith("# "):
            fields = next(csv.reader([l[2:]]))
            comments[fields[0]] = [float(v) for v in fields[1:]]
    rows = list(csv.DictReader(l for l in lines if l and not l.startswith("#")))
    return [{k: float(v) for k, v in row.items()} for row in rows], comments


def pvd_records(out):
    root = ET.parse(os.path.join(out, "solution.pvd")).getroot()
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


def n_cells_of_log(out):
    with open(os.path.join(out, "log.txt")) as f:
        first = f.readline()
    # "thrombosim: 3d, 16 cells, ..."
    return int(first.split(",")[1].split()[0])


def read_grid(path, parallel):
    reader = vtk.vtkXMLPUnstructuredGridReader() if parallel else vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    errors = vtk.vtkStringOutputWindow()
    vtk.vtkOutputWindow.SetInstance(errors)
    reader.Update()
    text = errors.GetOutput()
    expect("ERROR" not in text and "rror" not in text,
           "%s: VTK reported: %s" % (os.path.basename(path), text.strip()[:300]))
    return reader.GetOutput()


class Record:
    """One time of solution.pvd, read through VTK: its points, point data and cells."""

    def __init__(self, t, rel, grid):
        self.t, self.rel = t, rel
        self.points = vtk_to_numpy(grid.GetPoints().GetData()).astype(float)
        pd = grid.GetPointData()
        self.data = {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)).astype(float)
                     for i in range(pd.GetNumberOfArrays())}
        self.cells = [[grid.GetCell(c).GetPointId(k)
                       for k in range(grid.GetCell(c).GetNumberOfPoints())]
                      for c in range(grid.GetNumberOfCells())]

    def value(self, field, comp, i):
        a = self.data[field]
        return a[i][comp] if a.ndim > 1 else a[i]

    def at(self, x):
        """The points (one per cell holding the vertex) at @p x."""
        return [i for i in range(len(self.points))
                if sum((self.points[i][d] - x[d]) ** 2 for d in range(3)) < 1e-14]


def check_files(name, out, dim, fields, ranks=1):
    """The file-level requirements; returns the Records of every time."""
    cells = n_cells_of_log(out)
    records = pvd_records(out)
    expect(len(records) >= 2, "%s: solution.pvd lists %d files" % (name, len(records)))
    corners = 2 ** dim
    result = []
    for t, rel in records:
        pvtu = os.path.join(out, rel)
        grid = read_grid(pvtu, True)
        expect(grid.GetNumberOfCells() == cells,
               "%s %s: %d cells, the mesh has %d" % (name, rel, grid.GetNumberOfCells(), cells))
        expect(grid.GetNumberOfPoints() == corners * cells,
               "%s %s: %d points, expected %d" % (name, rel, grid.GetNumberOfPoints(),
                                                 corners * cells))
        # every piece on its own, with the serial reader
        pieces = [p.get("Source") for p in ET.parse(pvtu).getroot().iter("Piece")]
        expect(len(pieces) == ranks, "%s %s: %d pieces for %d ranks" % (name, rel, len(pieces),
                                                                        ranks))
        total = 0
        for piece in pieces:
            g = read_grid(os.path.join(out, piece), False)
            total += g.GetNumberOfCells()
            expect(g.GetNumberOfCells() > 0 or ranks > 1, "%s %s: empty piece" % (name, piece))
        expect(total == cells, "%s %s: pieces hold %d cells of %d" % (name, rel, total, cells))
        pd = grid.GetPointData()
        names = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]
        missing = [f for f in fields if f not in names]
        expect(not missing, "%s %s: no point data %s (has %s)" % (name, rel, missing, names))
        if not missing:
            result.append(Record(t, rel, grid))
    return result


def compare_probes(name, out, records, probe, components, only_region=None):
    """At every time after t = 0, the VTU at the vertex of @p probe (name, x) against the
    probes.csv row of that time; components: (vtu field, component, probes.csv column).
    only_region: compare the fields other than u only on the cells of that region (a vertex on
    a region interface also belongs to solid-only cells, where p and c are absent)."""
    probes, _ = read_table(os.path.join(out, "probes.csv"))
    compared = 0
    for r in records[1:]:
        row = min(probes, key=lambda p: abs(p["time"] - r.t))
        if not expect(abs(row["time"] - r.t) <= 1e-9 * max(1., abs(r.t)),
                      "%s: no probes.csv row at t = %g" % (name, r.t)):
            continue
        hits = r.at(probe[1])
        expect(len(hits) > 0, "%s %s: no mesh vertex at the probe %s" % (name, r.rel, probe[1]))
        for field, comp, column in components:
            ref = row[probe[0] + "_" + column]
            scale = max(abs(p[probe[0] + "_" + column]) for p in probes)
            for i in hits:
                if only_region is not None and field != "u" and \
                        r.value("region", 0, i) != only_region:
                    continue
                v = r.value(field, comp, i)
                compared += 1
                expect(abs(v - ref) <= FLOAT * abs(ref) + 1e-7 * scale,
                       "%s %s: %s[%d] = %.9g at the probe, probes.csv %s = %.9g"
                       % (name, r.rel, field, comp, v, column, ref))
    # The values compared are real ones: not zero at the end of the run.
    for field, comp, column in components:
        last = probes[-1][probe[0] + "_" + column]
        expect(last != 0., "%s: probes.csv %s_%s is zero at the end: not a value to compare"
               % (name, probe[0], column))
    return compared


def check_terzaghi(name, records, load, permeability):
    """The closed forms of the laterally confined column in every cell at every time t > 0."""
    checked = 0
    for r in records[1:]:
        w_scale = max(abs(r.data["w_z"]))
        for ids in r.cells:
            z = [r.points[i][2] for i in ids]
            top = [i for i in ids if r.points[i][2] == max(z)]
            bottom = [i for i in ids if r.points[i][2] == min(z)]
            h = max(z) - min(z)
            uz = lambda group: sum(r.value("u", 2, i) for i in group) / len(group)
            pt = lambda group: sum(r.value("p_tilde", 0, i) for i in group) / len(group)
            c = ids[0]  # the cell means are constant over the cell's points
            J = 1. + (uz(top) - uz(bottom)) / h
            w = -permeability * (pt(top) - pt(bottom)) / (h * J)
            p = r.value("p", 0, c)
            where = "%s %s, cell at z = %.4g" % (name, r.rel, min(z))
            expect(abs(r.value("sigma_zz", 0, c) + load) <= FLOAT * load,
                   "%s: sigma_zz = %.9g, the load is -%g" % (where, r.value("sigma_zz", 0, c),
                                                          load))
            for s in ["sigma_xx", "sigma_yy"]:
                expect(abs(r.value(s, 0, c) + p) <= FLOAT * load,
                       "%s: %s = %.9g, -p = %.9g" % (where, s, r.value(s, 0, c), -p))
            # J: two float roundings of a value near 1 (6e-8 each), the rest is exact
            expect(abs(r.value("J", 0, c) - J) <= 2e-7,
                   "%s: J = %.9g, 1 + du_z/dZ = %.9g" % (where, r.value("J", 0, c), J))
            expect(abs(p - pt(ids)) <= FLOAT * load,
                   "%s: p = %.9g, the mean of p_tilde at the vertices %.9g" % (where, p, pt(ids)))
            # w_z: the vertex p_tilde's rounding over h (6e-8 of 1e-3 / 0.0625) is 3e-7 of the
            # largest flux; 1/F_zz varies within a cell by less than 1e-6
            expect(abs(r.value("w_z", 0, c) - w) <= 1e-5 * w_scale,
                   "%s: w_z = %.9g, -k dp/dz = %.9g" % (where, r.value("w_z", 0, c), w))
            checked += 1
        expect(w_scale > 0., "%s %s: no fluid flux" % (name, r.rel))
    return checked


def check_material_point(name, out, point_dir, record):
    """The homogeneous fibre case at its last time against the material-point driver."""
    point, _ = read_table(os.path.join(point_dir, "point.csv"))
    row = min(point, key=lambda p: abs(p["time"] - record.t))
    expect(abs(row["time"] - record.t) <= 1e-9 * max(1., record.t),
           "%s: no point.csv row at t = %g" % (name, record.t))
    lam = [row["lambda_x"], row["lambda_y"], row["lambda_z"]]
    # The mean stretch of a family: its per-direction densities, directions and weights.
    weights = {}
    with open(os.path.join(REPO, "data", "microsphere45.csv"), newline="") as f:
        for w in csv.DictReader(f):
            weights[tuple(round(float(w[k]), 9) for k in "xyz")] = float(w["w"])

    def mean_stretch(family):
        rows, dirs = read_table(os.path.join(point_dir, "point_%s.csv" % family))
        d = min(rows, key=lambda p: abs(p["time"] - record.t))
        num = den = 0.
        for b in range(len(dirs["nx"])):
            n = [dirs["n" + a][b] for a in "xyz"]
            key = min(weights, key=lambda k: sum((k[i] - n[i]) ** 2 for i in range(3)))
            expect(sum((key[i] - n[i]) ** 2 for i in range(3)) < 1e-16,
                   "%s: direction %s not in data/microsphere45.csv" % (name, n))
            IV = sum((lam[i] * n[i]) ** 2 for i in range(3))
            rho = d["d%02d" % (b + 1)]
            num += weights[key] * rho * math.sqrt(IV)
            den += weights[key] * rho
        return num / den

    # (rho_c is the initial 0.5 throughout: no fibroblasts deposit collagen here; sigma_zz is
    # zero, the free face's traction, and not compared.)
    refs = {"J": row["J"], "sigma_xx": row["sigma_xx"], "sigma_yy": row["sigma_yy"],
            "rho_f": row["rho_f"], "rho_c": row["rho_c"], "phi_s": row["phi_s"],
            "fibrin_stretch": mean_stretch("fibrin"),
            "collagen_stretch": mean_stretch("collagen")}
    print("%s: t = %g, the point driver's %s" % (
        name, record.t, ", ".join("%s %.9g" % kv for kv in refs.items())))
    # The FE run is drained at this time to 1e-8 of the driver (J, rho_f): below the VTU's
    # precision.
    for field, ref in refs.items():
        expect(ref != 0., "%s: %s is zero in the reference" % (name, field))
        worst = max(abs(record.value(field, 0, i) - ref) for i in range(len(record.points)))
        expect(worst <= FLOAT * abs(ref), "%s %s: %s differs from the point driver's %.9g by "
               "%.3g" % (name, record.rel, field, ref, worst))
    # The displacement: the prescribed stretch in x, none in y, the driver's lambda_z in z.
    worst = 0.
    for i, x in enumerate(record.points):
        for comp, ref in [(0, (lam[0] - 1.) * x[0]), (1, 0.), (2, (lam[2] - 1.) * x[2])]:
            worst = max(worst, abs(record.value("u", comp, i) - ref))
    expect(worst <= FLOAT * abs(lam[2] - 1.),
           "%s %s: u differs from the homogeneous (lambda - 1) x by %.3g" % (name, record.rel,
                                                                           worst))
    return len(refs) + 1


def main():
    work = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="test_vtu.")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)

    # 3D: Terzaghi's column, 2 x 2 x 16 cells (a line of interior vertices at x = y = 0.125),
    # to t = 100 s (a tenth of the consolidation time: u_z and p vary with z), probes on
    # interior vertices at mid-height and a quarter height.
    sets3 = ["Mesh/Box subdivisions=2, 2, 16", "Time/End time=100", "Time/Initial step=2",
             "Time/Maximum step=25", "Time/Must points=", "Output/VTU every=5",
             "Output/Probes=mid: 0.125 0.125 0.5; low: 0.125 0.125 0.25"]
    fields3 = ["u", "p_tilde", "J", "p", "sigma_xx", "sigma_yy", "sigma_zz", "w_z", "region",
               "rank"]
    comps3 = [("u", 2, "uz"), ("p_tilde", 0, "p")]
    for name, np in [("3d", 1), ("3d np=2", 2)]:
        out = os.path.join(work, "terzaghi-np%d" % np)
        run("examples/terzaghi/terzaghi.prm", out, sets3, np=np)
        records = check_files(name, out, 3, fields3, ranks=np)
        n = sum(compare_probes(name, out, records, (p, (0.125, 0.125, z)), comps3)
                for p, z in [("mid", 0.5), ("low", 0.25)])
        cells = check_terzaghi(name, records, 1e-3, 1e-3)
        print("%s: %d files, %d values against probes.csv, %d cells against the closed forms"
              % (name, len(records), n, cells))

    # Axisymmetric, a solid-only tube (r > 0.6) around a core with two solutes, to t = 8 s
    # (fibroblasts enter at the tube from t = 5 s): probes on interior vertices in the core, near
    # the tube and on the interface.
    out = os.path.join(work, "vessel")
    run("examples/vessel_core/vessel.prm", out,
        ["Time/End time=8", "Output/Probes=core: 0.3 0.75; near_wall: 0.5 0.5; "
         "interface: 0.6 0.5"])
    records = check_files("axisymmetric", out, 2,
                          ["u", "p_tilde", "pl", "fb", "J", "sigma_rr", "sigma_tt", "j_pl_z",
                           "d_pl_zz", "region"])
    u_p_pl = [("u", 0, "ur"), ("u", 1, "uz"), ("p_tilde", 0, "p"), ("pl", 0, "pl")]
    n = compare_probes("axisymmetric", out, records, ("core", (0.3, 0.75, 0.)), u_p_pl)
    n += compare_probes("axisymmetric", out, records, ("near_wall", (0.5, 0.5, 0.)),
                        u_p_pl + [("fb", 0, "fb")])
    n += compare_probes("axisymmetric", out, records, ("interface", (0.6, 0.5, 0.)), u_p_pl,
                        only_region=0)
    print("axisymmetric: %d files, %d values against probes.csv" % (len(records), n))

    # The thrombus material with fibres: the homogeneous, drained fibre example to t = 2e5 s
    # (fibrin lysed by 10 %, direction by direction), with an initial collagen so that both
    # families have a stretch; the same file through the material-point driver.
    fibre_sets = ["Time/End time=2e5", "Time/Initial step=1e5", "Time/Maximum step=1e5",
                  "Time/Must points=", "Thrombus/Collagen/Initial density=0.5"]
    out = os.path.join(work, "fibres")
    run("examples/sensitivity/A_fibrin.prm", out,
        fibre_sets + ["Output/Probes=centre: 0.5 0.5 0.5"])
    point_dir = os.path.join(work, "fibres-point")
    run("examples/sensitivity/A_fibrin.prm", point_dir, fibre_sets, command="point")
    records = check_files("fibres", out, 3,
                          ["u", "p_tilde", "J", "sigma_xx", "sigma_yy", "rho_f", "rho_c", "phi_s",
                           "fibrin_stretch", "collagen_stretch"])
    n = compare_probes("fibres", out, records, ("centre", (0.5, 0.5, 0.5)),
                       [("u", 0, "ux"), ("u", 2, "uz")])
    fields = check_material_point("fibres", out, point_dir, records[-1]) if records else 0
    print("fibres: %d files, %d values against probes.csv, %d fields against the point driver"
          % (len(records), n, fields))

    print("test_vtu: " + ("%d failures" % len(failures) if failures else "every file read"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
