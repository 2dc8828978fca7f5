#!/usr/bin/python3
"""Requirement: every .vtu and .pvtu the program writes opens in VTK's own XML readers (the
readers ParaView uses) with the right number of points and cells, the documented field names
as point data, and values that agree with probes.csv at the probe points; for a 3D case, an
axisymmetric case with a solid-only region and solutes, a thrombus case with fibres, and the
3D case on two MPI ranks.

  tests/scripts/test_vtu.py [WORKDIR]      (binary: $THROMBOSIM_BIN, else build/thrombosim)

The reference values are the program's probes.csv, which is written by a different code path
(point location and evaluation at the probe) than the VTU patches (values at cell vertices):
at a probe placed on a mesh vertex the two must agree to the float precision of the VTU
(single precision: 1e-6 relative, plus 1e-12 absolute for values near zero).
"""
import csv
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

failures = []


def expect(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL: " + message)


def run(case, out, sets, np=1):
    cmd = [BIN, "run", os.path.join(REPO, case), "-o", out]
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


def read_probes(out):
    with open(os.path.join(out, "probes.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    return [{k: float(v) for k, v in row.items()} for row in rows]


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


def check_case(name, out, dim, fields, probe, components, ranks=1):
    """probe: name of a probe placed on a mesh vertex; components: (vtu field, component,
    probes.csv column) triples compared there."""
    cells = n_cells_of_log(out)
    probes = read_probes(out)
    records = pvd_records(out)
    expect(len(records) >= 2, "%s: solution.pvd lists %d files" % (name, len(records)))
    corners = 2 ** dim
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
        for f in fields:
            expect(f in names, "%s %s: no point data '%s' (has %s)" % (name, rel, f, names))
        if any(f not in names for f in fields):
            continue
        # The probe's row at this time.
        row = min(probes, key=lambda r: abs(r["time"] - t))
        expect(abs(row["time"] - t) <= 1e-9 * max(1., abs(t)),
               "%s: no probes.csv row at t = %g" % (name, t))
        pts = vtk_to_numpy(grid.GetPoints().GetData())
        x = [probe[1][d] for d in range(3)]
        hits = [i for i in range(len(pts))
                if sum((pts[i][d] - x[d]) ** 2 for d in range(3)) < 1e-14]
        expect(len(hits) > 0, "%s %s: no mesh vertex at the probe %s" % (name, rel, x))
        for field, comp, column in components:
            arr = vtk_to_numpy(pd.GetArray(field))
            ref = row[probe[0] + "_" + column]
            for i in hits:
                v = arr[i][comp] if arr.ndim > 1 else arr[i]
                expect(abs(v - ref) <= 1e-6 * abs(ref) + 1e-12,
                       "%s %s: %s[%d] = %.9g at the probe, probes.csv %s = %.9g"
                       % (name, rel, field, comp, v, column, ref))
    print("%s: %d files, %d cells each, checked" % (name, len(records), cells))


def main():
    work = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="test_vtu.")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)

    # 3D: Terzaghi's column, three steps, a probe on the top corner vertex.
    corner = ("corner", (0.25, 0.25, 1.0))
    sets3 = ["Time/End time=1.5", "Time/Initial step=0.5", "Time/Maximum step=0.5",
             "Time/Must points=", "Output/VTU every=1",
             "Output/Probes=corner: 0.25 0.25 1; mid: 0.25 0 0.5"]
    fields3 = ["u", "p_tilde", "J", "p", "sigma_xx", "sigma_zz", "w_z", "region", "rank"]
    comps3 = [("u", 0, "ux"), ("u", 1, "uy"), ("u", 2, "uz"), ("p_tilde", 0, "p")]
    out = os.path.join(work, "terzaghi")
    run("examples/terzaghi/terzaghi.prm", out, sets3)
    check_case("3d", out, 3, fields3, corner, comps3)

    # The same on two ranks: two pieces, the same cells, the same values.
    out2 = os.path.join(work, "terzaghi-np2")
    run("examples/terzaghi/terzaghi.prm", out2, sets3, np=2)
    check_case("3d np=2", out2, 3, fields3, corner, comps3, ranks=2)

    # Axisymmetric with a solid-only tube and two solutes, a probe on a vertex in the core.
    out = os.path.join(work, "vessel")
    run("examples/vessel_core/vessel.prm", out,
        ["Time/End time=1", "Time/Must points=", "Output/Probes=core: 0.3 0.5; wall: 0.7 0.5"])
    check_case("axisymmetric", out, 2,
               ["u", "p_tilde", "pl", "fb", "J", "sigma_rr", "sigma_tt", "j_pl_z", "d_pl_zz",
                "region"],
               ("core", (0.3, 0.5, 0.0)),
               [("u", 0, "ur"), ("u", 1, "uz"), ("p_tilde", 0, "p"), ("pl", 0, "pl"),
                ("fb", 0, "fb")])
    check_case("axisymmetric wall", out, 2, ["u"], ("wall", (0.7, 0.5, 0.0)),
               [("u", 0, "ur"), ("u", 1, "uz")])

    # The thrombus material with fibres, two steps.
    out = os.path.join(work, "fibres")
    run("examples/sensitivity/A_fibrin.prm", out,
        ["Time/End time=2e4", "Time/Initial step=1e4", "Time/Maximum step=1e4",
         "Time/Must points=", "Output/Probes=corner: 1 1 1"])
    check_case("fibres", out, 3,
               ["u", "p_tilde", "rho_f", "rho_c", "phi_s", "fibrin_stretch", "collagen_stretch"],
               ("corner", (1.0, 1.0, 1.0)), [("u", 0, "ux"), ("u", 2, "uz")])

    print("test_vtu: " + ("%d failures" % len(failures) if failures else "every file read"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
