#!/usr/bin/python3
"""Benchmark: backward Euler against BDF2 at equal accuracy (issue 27). Not a test.

Three linear cases with closed forms (axisymmetric columns of height 1 mm, c = 1e-3 mm^2/s,
meshes fine enough that the space error is far below 0.1 %):

1. Terzaghi: step load T = 1e-5 MPa (linear theory) on 128 Q2/Q1 cells; error: the largest of
   the pore pressure at the bottom and mid-height (of T) and of the settlement (of its final
   value) at t = 100, 300, 1000 s, against the series; 64 cells (space error 6e-5).
2. Ramp-and-relax (FEBio bp04 set-up at 1e-5 strain): the top displaced over 100 s, held to
   1000 s, 128 cells; error: the reaction stress at t = 50, 100, 200, 300, 500, 1000 s against
   Mow et al. (1980), of its peak.
3. 1D diffusion (FEBio bs01): c = 1 held on z = 0 in a rigid slab, D = 1e-3 mm^2/s, 80 cells;
   error: the concentration at z = 0.25, 0.5, 1 at t = 100, 200, 500 s against the series,
   of the step.

For each case and integrator the fewest constant steps (a multiple of 10, so that the
must-points are steps) whose error is at most 1 % and 0.1 %, found by doubling and bisection
(the error falls monotonically with the step); for BDF2 also the largest Time/Tolerance (1, 2,
5 per decade) that reaches them, with its steps (redone ones included) and wall time. Then the
examples terzaghi and diffusion as they are (backward Euler, steps by Newton's iterations)
against BDF2 with the tolerance that reaches the same error.

  bench/bench_time_integrators.py [equal] [examples] [orders] [--only=NAME ...]
                                                                 (binary: $THROMBOSIM_BIN)

equal and examples by default; orders: the observed orders at 100, 200, 400 steps.
"""
import csv
import math
import os
import re
import resource
import subprocess
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
BIN = os.environ.get("THROMBOSIM_BIN", os.path.join(REPO, "build", "thrombosim"))
C = 1e-3  # consolidation coefficient H_A k = diffusivity D (mm^2/s); the height is 1 mm
DONE = re.compile(r"done: (\d+) steps, .*? (\d+) failed steps")
REDONE = re.compile(r"\((\d+) steps? redone\)")
SCRATCH = "/tmp/bench-time-integrators"


def series_sum(f, tau, eps=1e-17):
    """sum_{n>=1} f(n) exp(-n^2 pi^2 tau)-like terms: up to where exp(-n^2 pi^2 tau) < eps."""
    n_max = int(math.sqrt(-math.log(eps) / (math.pi ** 2 * max(tau, 1e-12)))) + 2
    return sum(f(n) for n in range(1, n_max + 1))


def terzaghi_pressure(z, t):
    """Terzaghi's series, in units of the load: the top z = 1 drains."""
    tau = C * t
    return 4 / math.pi * series_sum(
        lambda m: math.sin((2 * m - 1) * math.pi * (1 - z) / 2) / (2 * m - 1) *
        math.exp(-(2 * m - 1) ** 2 * math.pi ** 2 * tau / 4), tau / 4)


def terzaghi_settlement(t):
    """Settlement over its final value."""
    tau = C * t
    return 1 - series_sum(lambda m: 8 / ((2 * m - 1) * math.pi) ** 2 *
                          math.exp(-(2 * m - 1) ** 2 * math.pi ** 2 * tau / 4), tau / 4)


def mow_reaction(t, eps0, t0=100.):
    """Mow et al. (1980), ramp to strain eps0 over t0 and hold, H_A = 1 MPa: sigma(t) (MPa)."""
    def s(tau):
        return series_sum(lambda n: math.exp(-n * n * math.pi ** 2 * tau) / (n * n), tau)
    tau, tau0, a = C * t, C * t0, 1 / (C * t0)
    if t <= t0:
        return -eps0 * (t / t0 + a * (1 / 3 - 2 / math.pi ** 2 * s(tau)))
    return -eps0 * (1 + a * 2 / math.pi ** 2 * (s(tau - tau0) - s(tau)))


def slab_concentration(z, t):
    """Crank's slab, c = 1 on z = 0 from t = 0+, no flux at z = 1: Terzaghi seen from the
    drained face."""
    return 1 - terzaghi_pressure(1 - z, t)


COLUMN = """subsection Problem
  set Geometry = axisymmetric
end
subsection Mesh
  set Type = box
  set Box size = 0.25, 1
  set Box subdivisions = 1, {cells}
end
subsection Output
  set VTU = false
  set Probes = bottom: 0 0; mid: 0 0.5; top: 0 1
  set Boundary reports = 3
end
"""
BIPHASIC = """subsection Material
  set Solid volume fraction = 0.2
  subsection Ground substance
    set mu = 0.5
    set lambda = 0
  end
  subsection Permeability
    set p0 = 1e-3
    set p1 = 0
  end
end
"""
TERZAGHI_LOAD = 1e-5
TERZAGHI = BIPHASIC + """subsection Boundary conditions
  set Displacement = 1 r 0; 2 z 0
  set Pressure = 3 {load}
  set Fluid pressure = 3 0
end
""".format(load=TERZAGHI_LOAD)
RAMP_STRAIN = 1e-5
RAMP = BIPHASIC + """subsection Load curves
  set Curves = ramp: 0 0, 100 1
end
subsection Boundary conditions
  set Displacement = 1 r 0; 2 z 0; 3 z {u} ramp
  set Fluid pressure = 3 0
end
""".format(u=-RAMP_STRAIN)
DIFFUSION = """subsection Material
  set Solid volume fraction = 0.2
  subsection Ground substance
    set mu = 1e5
    set lambda = 0
  end
  subsection Permeability
    set p0 = 1e-3
    set p1 = 0
  end
end
subsection Solutes
  set Names = s
  set Temperature = 0
  subsection s
    set d0 = 1e-3
    set d1 = 0
  end
end
subsection Output
  set Probes = q1: 0.1 0.25; q2: 0.1 0.5; q3: 0.1 1
end
subsection Boundary conditions
  set Displacement = 1 r 0; 1 z 0; 2 r 0; 2 z 0; 3 r 0; 3 z 0
  set Fluid pressure = 3 0
  set Concentration = 2 s 1
end
"""


def fixed_steps(end, n, must, integrator):
    dt = end / n
    return f"""subsection Time
  set End time = {end}
  set Initial step = {dt!r}
  set Maximum step = {dt!r}
  set Growth factor = 1
  set Must points = {must}
  set Integrator = {integrator}
end
"""


def tolerance_steps(end, tol, must):
    return f"""subsection Time
  set End time = {end}
  set Initial step = 0.01
  set Maximum step = {end / 10}
  set Growth factor = 2
  set Must points = {must}
  set Integrator = BDF2
  set Tolerance = {tol!r}
end
"""


def read_csv(path):
    with open(path, newline="") as fh:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(fh)]


def at(rows, times):
    """The rows at the given output times."""
    return [(t, r) for r in rows for t in times if abs(r["time"] - t) < 1e-9]


def terzaghi_error(out):
    err = 0.
    for t, r in at(read_csv(os.path.join(out, "probes.csv")), (100., 300., 1000.)):
        for name, z in (("bottom", 0.), ("mid", 0.5)):
            err = max(err, abs(r[name + "_p"] / TERZAGHI_LOAD - terzaghi_pressure(z, t)))
        err = max(err, abs(-r["top_uz"] / TERZAGHI_LOAD - terzaghi_settlement(t)))
    return err


RAMP_TIMES = (50., 100., 200., 300., 500., 1000.)


def ramp_error(out):
    area = math.pi * 0.25 ** 2
    peak = abs(mow_reaction(100., RAMP_STRAIN))
    return max(abs(r["b3_Fz"] / area - mow_reaction(t, RAMP_STRAIN)) / peak
               for t, r in at(read_csv(os.path.join(out, "boundaries.csv")), RAMP_TIMES))


def diffusion_error(out):
    return max(abs(r[q + "_s"] - slab_concentration(z, t))
               for t, r in at(read_csv(os.path.join(out, "probes.csv")), (100., 200., 500.))
               for q, z in (("q1", 0.25), ("q2", 0.5), ("q3", 1.)))


CASES = {
    "Terzaghi": dict(text=COLUMN.format(cells=64) + TERZAGHI, end=1000., must="100, 300",
                     error=terzaghi_error),
    "ramp-relax": dict(text=COLUMN.format(cells=64) + RAMP, end=1000., must="50, 200, 300, 500",
                       error=ramp_error),
    "1D diffusion": dict(text=COLUMN.format(cells=80) + DIFFUSION, end=500., must="50, 100, 200",
                         error=diffusion_error),
}


def run(text, out, sets=()):
    """Runs the binary on @p text (written to out/case.prm): the steps attempted (failed and
    redone ones included), wall seconds, the child's CPU seconds."""
    os.makedirs(out, exist_ok=True)
    prm = os.path.join(out, "case.prm")
    with open(prm, "w") as fh:
        fh.write(text)
    cmd = [BIN, "run", prm, "-o", out, "--threads", "1", "--force"]
    for s in sets:
        cmd += ["--set", s]
    cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    p = subprocess.run(cmd, check=True, capture_output=True, text=True)
    wall = time.monotonic() - t0
    cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = cpu1.ru_utime + cpu1.ru_stime - cpu0.ru_utime - cpu0.ru_stime
    d = DONE.search(p.stdout)
    r = REDONE.search(p.stdout[d.start():])
    return Cost(int(d.group(1)) + int(d.group(2)) + (int(r.group(1)) if r else 0), wall, cpu)


class Cost:
    def __init__(self, steps, wall, cpu):
        self.steps, self.wall, self.cpu = steps, wall, cpu


RUNS = {}


def fixed(case, n, integrator):
    """(error, Cost) of @p n constant steps, each run once."""
    if (case, n, integrator) not in RUNS:
        RUNS[case, n, integrator] = fixed_run(case, n, integrator)
    return RUNS[case, n, integrator]


def fixed_run(case, n, integrator):
    c = CASES[case]
    out = os.path.join(SCRATCH, f"{case}-{integrator}-{n}".replace(" ", "_"))
    cost = run(c["text"] + fixed_steps(c["end"], n, c["must"], integrator), out)
    return c["error"](out), cost


def controlled(case, tol):
    c = CASES[case]
    out = os.path.join(SCRATCH, f"{case}-tol-{tol:g}".replace(" ", "_"))
    cost = run(c["text"] + tolerance_steps(c["end"], tol, c["must"]), out)
    return c["error"](out), cost


class FixedSteps:
    """The errors of constant steps of one case and integrator, each run once."""

    def __init__(self, case, integrator):
        self.case, self.integrator, self.results = case, integrator, {}

    def __call__(self, k):
        """(error, Cost) of 10 k steps."""
        if k not in self.results:
            self.results[k] = fixed(self.case, 10 * k, self.integrator)
        return self.results[k]

    def fewest(self, target):
        """The fewest steps, a multiple of 10, with error <= target (the error falls
        monotonically with the step): each new run inside the bracket of the runs so far, where
        the power law through the two runs nearest the target puts it."""
        while True:
            ks = sorted(self.results)
            ok = [k for k in ks if self.results[k][0] <= target]
            hi = min(ok) if ok else None
            lo = max([k for k in ks if self.results[k][0] > target and (hi is None or k < hi)],
                     default=None)
            if hi is not None and (hi == 1 or lo == hi - 1):
                return hi, self.results[hi]
            a, b = sorted(sorted(ks, key=lambda k: abs(math.log(self.results[k][0] / target)))
                          [:2])
            ea, eb = self.results[a][0], self.results[b][0]
            p = min(max(math.log(ea / eb) / math.log(b / a), 0.5), 3.) if ea > eb else 1.
            guess = math.ceil(b * (eb / target) ** (1 / p))
            guess = max(guess, lo + 1 if lo is not None else 1)
            if hi is not None:
                guess = min(guess, hi - 1)
            self(guess)


ONLY = []  # --only=NAME: that case or example only (several allowed)
TOLERANCES = [m * 10.0 ** -e for e in range(1, 7) for m in (5, 2, 1)]


def largest_tolerance(error_of, target, failed):
    """The largest tolerance (5, 2, 1 per decade) whose run has error <= target; the ones whose
    run stopped (the program's exit status not 0) are added to @p failed; after three such in a
    row it gives up."""
    for tol in TOLERANCES:
        if failed[-3:] == [t for t in TOLERANCES if t > tol][-3:] and len(failed) >= 3:
            return None
        try:
            e, cost = error_of(tol)
        except subprocess.CalledProcessError:
            failed.append(tol)
            continue
        if e <= target:
            return tol, e, cost
    return None


def failed_note(failed):
    return f" (runs stopped at {', '.join(f'{t:g}' for t in failed)})" if failed else ""


def cells(cost):
    return f"{cost.steps} | {cost.wall:.1f} | {cost.cpu:.1f}"


def equal_accuracy():
    print("== equal accuracy: constant steps, the fewest (a multiple of 10) that reach the error; "
          "BDF2 with Time/Tolerance, the largest tolerance (5, 2, 1 per decade) that reaches it "
          "(its steps include failed and redone ones); s: wall and CPU seconds of the run")
    print("| case | error | BE steps | BE wall s | BE CPU s | BDF2 steps | BDF2 wall s | "
          "BDF2 CPU s | BE/BDF2 steps | BE/BDF2 CPU | tolerance | its steps | its wall s | "
          "its CPU s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for case in [c for c in CASES if not ONLY or c in ONLY]:
        be, bdf = FixedSteps(case, "backward Euler"), FixedSteps(case, "BDF2")
        for f in (be, bdf):
            f(10), f(20)
        for target in (1e-2, 1e-3):
            kb, (eb, cb) = be.fewest(target)
            kd, (ed, cd) = bdf.fewest(target)
            failed = []
            tol = largest_tolerance(lambda t: controlled(case, t), target, failed)
            tc = (f"{tol[0]:g} ({100 * tol[1]:.3f} %){failed_note(failed)} | {cells(tol[2])}"
                  if tol else f"none{failed_note(failed)} | - | - | -")
            print(f"| {case} | {100 * target:g} % (BE {100 * eb:.3f}, BDF2 {100 * ed:.3f}) | "
                  f"{cells(cb)} | {cells(cd)} | {cb.steps / cd.steps:.1f} | "
                  f"{cb.cpu / cd.cpu:.1f} | {tc} |", flush=True)


def orders():
    print("== observed order from step halving (constant steps)")
    print("| case | integrator | steps | error | order |")
    print("|---|---|---|---|---|")
    for case in CASES:
        for integrator in ("backward Euler", "BDF2"):
            prev = None
            for n in (100, 200, 400):
                e = fixed(case, n, integrator)[0]
                order = f"{math.log2(prev / e):.2f}" if prev else ""
                print(f"| {case} | {integrator} | {n} | {e:.3e} | {order} |", flush=True)
                prev = e


EXAMPLES = {
    "terzaghi": ("examples/terzaghi/terzaghi.prm", 2000., lambda out: example_terzaghi_error(out)),
    "diffusion": ("examples/diffusion/slab.prm", 500., diffusion_error),
}


def example_terzaghi_error(out):
    """The example's load is 1e-3 MPa."""
    err, load = 0., 1e-3
    for t, r in at(read_csv(os.path.join(out, "probes.csv")), (100., 300., 1000.)):
        for name, z in (("bottom", 0.), ("mid", 0.5)):
            err = max(err, abs(r[name + "_p"] / load - terzaghi_pressure(z, t)))
        err = max(err, abs(-r["top_uz"] / load - terzaghi_settlement(t)))
    return err


def examples():
    print("== the examples as they are (backward Euler, steps by Newton's iterations) against "
          "BDF2 with the largest tolerance that reaches the same error (Maximum step: the "
          "example's, and End time / 10)")
    print("| example | run | error | steps | wall s | CPU s |")
    print("|---|---|---|---|---|---|")
    for name, (prm, end, error) in [e for e in EXAMPLES.items() if not ONLY or e[0] in ONLY]:
        with open(os.path.join(REPO, prm)) as fh:
            text = fh.read()
        base = ["Output/VTU=false"]
        out = os.path.join(SCRATCH, "example-" + name)
        cost = run(text, out, base)
        e0 = error(out)
        print(f"| {name} | as it is | {100 * e0:.3f} % | {cells(cost)} |", flush=True)
        for max_step in (None, end / 10):
            sets = base + ["Time/Integrator=BDF2"] + (
                [f"Time/Maximum step={max_step:g}"] if max_step else [])

            def error_of(tol):
                o = os.path.join(SCRATCH, f"example-{name}-{tol:g}-{max_step}")
                c = run(text, o, sets + [f"Time/Tolerance={tol!r}"])
                return error(o), c
            failed = []
            tol = largest_tolerance(error_of, e0, failed)
            label = "BDF2, " + (f"Maximum step {max_step:g}" if max_step else "its Maximum step")
            if tol:
                print(f"| {name} | {label}, Tolerance {tol[0]:g}{failed_note(failed)} | "
                      f"{100 * tol[1]:.3f} % | {cells(tol[2])} |", flush=True)
            else:
                print(f"| {name} | {label}: not reached{failed_note(failed)} | | | | |",
                      flush=True)


def main():
    import sys
    global ONLY
    args = sys.argv[1:]
    ONLY = [a[len("--only="):] for a in args if a.startswith("--only=")]
    parts = [a for a in args if not a.startswith("--only=")] or ["equal", "examples"]
    print(f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {os.uname().nodename}, "
          f"{os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}")
    if "orders" in parts:
        orders()
    if "equal" in parts:
        equal_accuracy()
    if "examples" in parts:
        examples()


if __name__ == "__main__":
    main()
