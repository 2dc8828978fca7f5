#!/usr/bin/python3
"""Benchmark: the start-up of two binaries in paired whole-process timings. Not a test.

Runs each command line with binary A, then with binary B, alternating A B A B ... for N pairs
(so that a machine's slow moments fall on both alike), and prints each wall time (the whole
process, fork to exit, time.perf_counter), the medians and the ratio of the medians B / A.
A run that exits non-zero stops the benchmark.

  bench/startup_pairs.py A_BINARY B_BINARY [--pairs N] [--env NAME=VALUE ...] -- ARGS...
  e.g. bench/startup_pairs.py old/thrombosim build/thrombosim -- check \
           examples/terzaghi/terzaghi.prm
"""
import argparse
import os
import statistics
import subprocess
import sys
import time


def once(binary, args, env):
    start = time.perf_counter()
    r = subprocess.run([binary] + args, env=env, stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, stdin=subprocess.DEVNULL)
    wall = time.perf_counter() - start
    if r.returncode != 0:
        sys.exit(f"startup_pairs: {binary} {' '.join(args)} exit {r.returncode}: "
                 f"{r.stderr.decode(errors='replace').strip()[:500]}")
    return wall


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--pairs", type=int, default=7)
    p.add_argument("--env", action="append", default=[], metavar="NAME=VALUE")
    p.add_argument("args", nargs=argparse.REMAINDER)
    o = p.parse_args()
    args = o.args[1:] if o.args[:1] == ["--"] else o.args
    env = dict(os.environ)
    for e in o.env:
        k, _, v = e.partition("=")
        env[k] = v
    once(o.a, args, env)  # warm the page cache for both
    once(o.b, args, env)
    a, b = [], []
    for i in range(o.pairs):
        a.append(once(o.a, args, env))
        b.append(once(o.b, args, env))
        print(f"pair {i + 1}: A {a[-1]:.3f} s  B {b[-1]:.3f} s  B/A {b[-1] / a[-1]:.2f}",
              flush=True)
    ma, mb = statistics.median(a), statistics.median(b)
    print(f"median A {ma:.3f} s (min {min(a):.3f}, max {max(a):.3f})")
    print(f"median B {mb:.3f} s (min {min(b):.3f}, max {max(b):.3f})")
    print(f"B/A {mb / ma:.2f} (medians); per pair {statistics.median(y / x for x, y in zip(a, b)):.2f}"
          " (median of the pair ratios)")


if __name__ == "__main__":
    main()
