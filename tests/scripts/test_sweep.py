#!/usr/bin/python3
"""Requirement: scripts/sweep runs every case of a grid in its own folder, reports a failing
case in summary.csv (status, exit code, error message) without stopping the others, and exits
with status 1 when a case failed.

  tests/scripts/test_sweep.py [WORKDIR]     (binary: $THROMBOSIM_BIN, else build/thrombosim)

A 3-case point-mode grid over examples/point/strip_biaxial.prm, cut to 0.1 tau^f:
Gamma = 0 and 2 run, Gamma = -1 is outside the parameter's range [0, 10] and must fail.
The gamma = 0 case is checked against the closed form rho_f = rho_0 exp(-(t - t_r)/tau^f)
(independent of the program: first-order decay at constant plasmin, MODEL.md section 4).
"""
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
SWEEP = os.path.join(REPO, "scripts", "sweep")
PRM = os.path.join(REPO, "examples", "point", "strip_biaxial.prm")
END = 2.0e5          # s, 0.1 tau^f
TAU_F = 2.0e6        # 1 / (k0^f c^pl) = 1 / (2e-4 * 2.5e-3) s
T_REACT = 1.0        # strip_biaxial.prm: Reactions start = 1 s

failures = []


def expect(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL: " + message)


def main():
    work = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="test_sweep.")
    out = os.path.join(work, "sweep")
    for old in (out, os.path.join(work, "bad")):
        shutil.rmtree(old, ignore_errors=True)
    cmd = [SWEEP, PRM, "--out", out, "--mode", "point", "--jobs", "2",
           "--set", f"Time/End time={END:g}", "--grid", "Thrombus/Fibrin/Gamma=0|2|-1"]
    print("running: " + " ".join(f"'{c}'" if " " in c or "|" in c else c for c in cmd))
    run = subprocess.run(cmd, capture_output=True, text=True)
    print(run.stdout, end="")
    print(run.stderr, end="", file=sys.stderr)
    expect(run.returncode == 1, f"sweep exit status {run.returncode}, expected 1 (a case failed)")
    lines = [l for l in run.stdout.splitlines() if l.strip()]
    expect(bool(lines) and lines[-1] == "3 cases, 1 failed",
           f"last line {lines[-1] if lines else None!r}, expected '3 cases, 1 failed'")

    summary = os.path.join(out, "summary.csv")
    expect(os.path.isfile(summary), "no summary.csv")
    if not os.path.isfile(summary):
        return
    with open(summary, newline="") as f:
        rows = list(csv.DictReader(f))
    expect(len(rows) == 3, f"summary.csv has {len(rows)} rows, expected 3")
    by_gamma = {r.get("Thrombus/Fibrin/Gamma"): r for r in rows}
    expect(set(by_gamma) == {"0", "2", "-1"},
           f"column Thrombus/Fibrin/Gamma holds {sorted(by_gamma)}, expected 0, 2, -1")
    expect(sum(r["status"] == "ok" for r in rows) == 2, "expected 2 ok cases")
    expect(sum(r["status"] == "failed" for r in rows) == 1, "expected 1 failed case")

    bad = by_gamma.get("-1", {})
    expect(bad.get("status") == "failed", "the Gamma=-1 case is not marked failed")
    expect(bad.get("exit_code") not in (None, "", "0"), "the failed case has no exit code")
    expect("Gamma" in bad.get("error", ""),
           f"the failed case's error does not name the parameter: {bad.get('error')!r}")

    for gamma in ("0", "2"):
        row = by_gamma.get(gamma, {})
        folder = os.path.join(out, row.get("case", "?"))
        expect(row.get("case") == f"Gamma={gamma}", f"case name {row.get('case')!r}")
        for name in ("point.csv", "stdout.txt", "stderr.txt", "parameters.prm"):
            expect(os.path.isfile(os.path.join(folder, name)), f"{folder}/{name} missing")
        expect(row.get("error", "x") == "", f"ok case Gamma={gamma} has an error column")
        try:
            t, rho = float(row["final_time"]), float(row["final_rho_f"])
        except (KeyError, ValueError):
            expect(False, f"Gamma={gamma}: no final_time/final_rho_f in summary.csv")
            continue
        expect(abs(t - END) < 1e-6 * END, f"Gamma={gamma}: final time {t}, expected {END}")
        if gamma == "0":
            exact = 2.0 * math.exp(-(END - T_REACT) / TAU_F)
            # The exponential update is exact at fixed deformation (MODEL.md section 4);
            # 1e-9 allows the CSV's printed digits.
            expect(abs(rho - exact) < 1e-9 * exact,
                   f"Gamma=0: final rho_f {rho}, closed form {exact}")
        else:
            expect(0 < rho < 2, f"Gamma=2: final rho_f {rho} not degraded")

    # A --with must have as many values as its --grid: a usage error (status 2), no runs.
    bad_with = subprocess.run(
        [SWEEP, PRM, "--out", os.path.join(work, "bad"), "--mode", "point",
         "--grid", "Thrombus/Fibrin/Gamma=0|1", "--with", "Point/Axis x=stretch 1.1"],
        capture_output=True, text=True)
    expect(bad_with.returncode == 2 and "--with" in bad_with.stderr,
           f"mismatched --with: status {bad_with.returncode}, stderr {bad_with.stderr!r}")
    expect(not os.path.exists(os.path.join(work, "bad")), "mismatched --with still ran cases")


if __name__ == "__main__":
    main()
    if failures:
        print(f"test_sweep: {len(failures)} check(s) failed")
        sys.exit(1)
    print("test_sweep: all checks passed")
