#!/usr/bin/python3
"""Benchmark of the example material fit (examples/fit/fit.prm, doc/fitting.md): wall time,
Ceres iterations, FE runs (each a full axisymmetric run of one sample) and the seconds per FE
run and per iteration. The derivatives are central finite differences of FE runs, so one
Jacobian costs 2 n_parameters runs per sample. Not a test: it prints figures.

  bench/bench_fit.py [OUT] [--set Fit/Name=value ...]   (binary: $THROMBOSIM_BIN)
"""
import csv
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
BIN = os.environ.get("THROMBOSIM_BIN", os.path.join(REPO, "build", "thrombosim"))
PRM = os.path.join(REPO, "examples", "fit", "fit.prm")


def main():
    args = sys.argv[1:]
    out = args.pop(0) if args and not args[0].startswith("--") else "/tmp/bench-fit"
    cmd = [BIN, "fit", PRM, "-o", out] + args
    t0 = time.monotonic()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    total = time.monotonic() - t0
    with open(os.path.join(out, "fit_iterations.csv")) as f:
        its = list(csv.DictReader(f))
    with open(os.path.join(out, "fit_parameters.csv")) as f:
        pars = list(csv.DictReader(f))
    with open(os.path.join(out, "fit_summary.txt")) as f:
        summary = f.read()
    # Every FE run, those of the covariance's Jacobian after the last iteration included.
    runs = int(re.search(r"^FE runs (\d+)", summary, re.M).group(1))
    print(f"example fit: {len(pars)} parameters, {len(its) - 1} Ceres iterations, "
          f"objective {float(its[0]['objective']):.4g} -> {float(its[-1]['objective']):.4g}")
    print(f"  {runs} FE runs, {total:.1f} s wall ({total / runs:.3f} s per FE run, "
          f"{total / max(1, len(its) - 1):.2f} s per iteration)")
    for p in pars:
        print(f"  {p['parameter']:7s} = {float(p['estimate']):.6g} +- "
              f"{float(p['standard_error']):.3g} ({100 * float(p['relative_error']):.2f} %)")


if __name__ == "__main__":
    main()
