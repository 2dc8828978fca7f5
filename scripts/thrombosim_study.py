"""Parameter studies with thrombosim: the library behind scripts/sweep and scripts/figures.

A *sweep* runs one parameter file over a grid of parameter values, every case in its own
process and output folder, and keeps a summary CSV of the cases:

    sweep = Sweep("examples/sensitivity/A_fibrin.prm", "out/A", mode="point",
                  dims=[Dimension(["Thrombus/Fibrin/Gamma"], [["0"], ["1"], ["2"]])])
    run_sweeps([sweep], jobs=2)          # -> out/A/<case>/..., out/A/summary.csv

Each --grid adds a dimension (cartesian product of all dimensions); a --with parameter is
varied together with the dimension before it. Case k runs

    thrombosim <mode> CASE.prm -o OUT/<case name> --set <fixed>... --set <case values>...

with stdout/stderr in OUT/<case name>/stdout.txt, stderr.txt. A failed case is reported in
the summary and does not stop the others.

Only the Python 3 standard library is used here (numpy/matplotlib are for scripts/figures).
"""

import argparse
import concurrent.futures
import csv
import io
import itertools
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class UsageError(Exception):
    """Bad command-line input (the scripts exit with status 2 and the message)."""


def thrombosim_binary():
    """The executable: $THROMBOSIM_BIN if set, else <repo>/build/thrombosim."""
    return os.environ.get("THROMBOSIM_BIN") or os.path.join(REPO, "build", "thrombosim")


# --------------------------------------------------------------------------------------------
# Parameter files (deal.II ParameterHandler syntax: subsection/end, set Name = value, # comments)


def read_prm(path):
    """Flat dict 'Section/Sub/Name' -> value string of a .prm file (the subset thrombosim
    writes and reads: nested subsections, 'set', '#' comments, '\\' line continuation)."""
    values = {}
    stack = []
    with open(path, encoding="utf-8") as f:
        text = f.read().replace("\\\n", " ")
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        if line.startswith("subsection "):
            stack.append(line[len("subsection "):].strip())
        elif line == "end":
            if stack:
                stack.pop()
        elif line.startswith("set "):
            name, _, value = line[4:].partition("=")
            values["/".join(stack + [name.strip()])] = value.strip()
    return values


def split_assignment(text, option):
    """'Sec/Name=v' -> ('Sec/Name', 'v'); exits with a message naming the option if malformed."""
    name, sep, value = text.partition("=")
    if not sep or not name.strip() or "/" not in name:
        raise UsageError(f"sweep: {option} '{text}': expected \"Section/Name=value\"")
    return name.strip(), value.strip()


# --------------------------------------------------------------------------------------------
# Cases


class Dimension:
    """One grid dimension: parameters varied together, values[i] = one value per parameter."""

    def __init__(self, names, values):
        self.names = list(names)
        self.values = [list(v) for v in values]


def parse_dimensions(grid_args):
    """grid_args: ordered list of ('grid'|'with', 'Sec/Name=v1|v2|...')."""
    dims = []
    for kind, text in grid_args:
        option = "--" + kind
        name, value = split_assignment(text, option)
        values = [v.strip() for v in value.split("|")]
        if kind == "grid":
            dims.append(Dimension([name], [[v] for v in values]))
            continue
        if not dims:
            raise UsageError(f"sweep: --with '{text}' needs a --grid before it")
        dim = dims[-1]
        if len(values) != len(dim.values):
            raise UsageError(
                f"sweep: --with '{name}' has {len(values)} values, but the --grid it is "
                f"linked to ('{dim.names[0]}') has {len(dim.values)}")
        dim.names.append(name)
        for row, v in zip(dim.values, values):
            row.append(v)
    for dim in dims:
        if len(set(dim.names)) != len(dim.names):
            raise UsageError(f"sweep: parameter given twice in one dimension: {dim.names}")
    return dims


def short_names(names):
    """Shortest unique trailing parts of the parameter paths: Thrombus/Fibrin/Gamma -> Gamma,
    unless another swept parameter also ends in Gamma (then Fibrin/Gamma, shown Fibrin.Gamma)."""
    parts = {n: n.split("/") for n in names}
    depth = {n: 1 for n in names}
    while True:
        shown = {n: "/".join(parts[n][-depth[n]:]) for n in names}
        clashes = [n for n in names
                   if list(shown.values()).count(shown[n]) > 1 and depth[n] < len(parts[n])]
        if not clashes:
            return {n: shown[n].replace("/", ".") for n in names}
        for n in clashes:
            depth[n] += 1


def safe_token(text):
    """Filesystem-safe, readable: spaces and other odd characters (',' too: it separates the
    parameters of a case name) -> '_', runs collapsed."""
    text = re.sub(r"\s+", "_", text.strip())
    text = re.sub(r"[^A-Za-z0-9._+\-=]", "_", text)
    return re.sub(r"_+", "_", text).strip("_")


def case_name(assignments, short):
    if not assignments:
        return "base"
    name = ",".join(f"{safe_token(short[n])}={safe_token(v)}" for n, v in assignments)
    name = name.lstrip(".-") or "case"
    return name[:150]


class Case:
    def __init__(self, index, name, assignments):
        self.index = index
        self.name = name
        self.assignments = assignments  # [(full name, value)]
        self.status = None              # 'ok' | 'failed' once finished
        self.exit_code = None
        self.seconds = None
        self.error = ""
        self.final = {}                 # column -> last-row value of the main CSV


def build_cases(dims):
    names = [n for d in dims for n in d.names]
    short = short_names(names)
    cases, used = [], set()
    for k, combo in enumerate(itertools.product(*[range(len(d.values)) for d in dims])):
        assignments = []
        for dim, i in zip(dims, combo):
            assignments.extend(zip(dim.names, dim.values[i]))
        base = case_name(assignments, short)
        name, n = base, 2
        while name in used:
            name, n = f"{base}_{n}", n + 1
        used.add(name)
        cases.append(Case(k, name, assignments))
    return cases


# --------------------------------------------------------------------------------------------
# CSV helpers


def read_csv(path):
    """Rows of a CSV as a dict column -> list of strings, skipping '#' comment lines;
    also returns the comment lines (the per-direction tables keep directions there)."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    comments = [l for l in lines if l.startswith("#")]
    body = [l for l in lines if l.strip() and not l.startswith("#")]
    if not body:
        return {}, comments
    reader = csv.reader(body)
    header = next(reader)
    cols = {h: [] for h in header}
    for row in reader:
        if len(row) != len(header):
            continue  # a half-written last line of a running case
        for h, v in zip(header, row):
            cols[h].append(v)
    return cols, comments


def last_row(path):
    cols, _ = read_csv(path)
    return {k: v[-1] for k, v in cols.items() if v}


def write_atomic(path, text):
    """Write text to path via a temporary file in the same folder and os.replace."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", dir=folder)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as f:
            f.write(text)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the file the usual mode
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


# --------------------------------------------------------------------------------------------
# Sweeps


class Sweep:
    """One parameter file over a grid of values; see the module docstring."""

    def __init__(self, prm, out, mode="run", sets=(), dims=(), label=None):
        if mode not in ("run", "point"):
            raise ValueError(f"mode must be run or point, not {mode}")
        self.prm = os.path.abspath(prm)
        self.out = os.path.abspath(out)
        self.mode = mode
        self.sets = list(sets)          # fixed 'Sec/Name=value' strings
        self.dims = list(dims)
        self.label = os.path.basename(self.out) if label is None else label
        self.cases = build_cases(self.dims)
        self.lock = threading.Lock()
        if not os.path.isfile(self.prm):
            raise UsageError(f"sweep: parameter file '{prm}' not found")

    def param_names(self):
        return [n for d in self.dims for n in d.names]

    def case_dir(self, case):
        return os.path.join(self.out, case.name)

    def main_csv(self, case):
        """The case's main CSV: Point/Output file (point mode) or probes.csv (run mode)."""
        if self.mode == "run":
            return os.path.join(self.case_dir(case), "probes.csv")
        name = "point.csv"
        used = os.path.join(self.case_dir(case), "parameters.prm")
        try:
            if os.path.isfile(used):
                name = read_prm(used).get("Point/Output file", name) or name
            else:
                name = read_prm(self.prm).get("Point/Output file", name) or name
        except (OSError, UnicodeDecodeError):
            pass
        for s in self.sets + [f"{n}={v}" for n, v in case.assignments]:
            n, _, v = s.partition("=")
            if n.strip() == "Point/Output file":
                name = v.strip()
        return os.path.join(self.case_dir(case), name)

    def command(self, case):
        cmd = [thrombosim_binary(), self.mode, self.prm, "-o", self.case_dir(case)]
        for s in self.sets:
            cmd += ["--set", s]
        for n, v in case.assignments:
            cmd += ["--set", f"{n}={v}"]
        return cmd

    def finished(self):
        return [c for c in self.cases if c.status is not None]

    def write_summary(self):
        """summary.csv of the finished cases (rewritten, atomically, after each case)."""
        with self.lock:
            done = self.finished()
            final_cols = []
            for c in done:
                for k in c.final:
                    if k not in final_cols:
                        final_cols.append(k)
            buf = io.StringIO()
            w = csv.writer(buf, lineterminator="\n")
            w.writerow(["case", "status", "exit_code", "seconds"] + self.param_names()
                       + ["error"] + ["final_" + k for k in final_cols])
            for c in done:
                values = dict(c.assignments)
                w.writerow([c.name, c.status, c.exit_code, f"{c.seconds:.3f}"]
                           + [values[n] for n in self.param_names()]
                           + [c.error] + [c.final.get(k, "") for k in final_cols])
            write_atomic(os.path.join(self.out, "summary.csv"), buf.getvalue())


def last_nonempty_line(path):
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = [l.strip() for l in f.read().splitlines() if l.strip()]
        return lines[-1] if lines else ""
    except OSError:
        return ""


class Runner:
    """Runs cases of several sweeps in one pool of worker processes."""

    def __init__(self, jobs=2, timeout=None, quiet=False):
        self.jobs = max(1, int(jobs))
        self.timeout = timeout
        self.quiet = quiet
        self.procs = set()
        self.lock = threading.Lock()
        self.stopping = False
        self.count = 0
        self.total = 0

    def run_case(self, sweep, case):
        folder = sweep.case_dir(case)
        os.makedirs(folder, exist_ok=True)
        env = dict(os.environ)
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        start = time.monotonic()
        error = ""
        with open(os.path.join(folder, "stdout.txt"), "w") as out, \
                open(os.path.join(folder, "stderr.txt"), "w") as err:
            proc, err_msg = None, None
            if self.stopping:
                err_msg = "interrupted"
            else:
                try:
                    proc = subprocess.Popen(sweep.command(case), stdout=out, stderr=err,
                                            stdin=subprocess.DEVNULL, env=env)
                except OSError as e:
                    err_msg = f"cannot start {thrombosim_binary()}: {e}"
            if proc is not None:
                with self.lock:
                    self.procs.add(proc)
                try:
                    code = proc.wait(timeout=self.timeout)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()
                    code, err_msg = proc.returncode, f"timed out after {self.timeout} s"
                finally:
                    with self.lock:
                        self.procs.discard(proc)
            else:
                code = None
        case.seconds = time.monotonic() - start
        case.exit_code = code if code is not None else ""
        if err_msg is None and self.stopping and code != 0:
            err_msg = "interrupted"
        main = sweep.main_csv(case)
        if os.path.isfile(main):
            try:
                case.final = last_row(main)
            except (OSError, UnicodeDecodeError, csv.Error) as e:
                error = f"cannot read {os.path.basename(main)}: {e}"
        if code == 0 and err_msg is None:
            case.status = "ok"
            if not case.final and not error:
                error = f"no {os.path.basename(main)}"
        else:
            case.status = "failed"
            error = err_msg or last_nonempty_line(os.path.join(folder, "stderr.txt")) \
                or last_nonempty_line(os.path.join(folder, "stdout.txt")) \
                or f"exit code {code}"
        case.error = error
        sweep.write_summary()
        with self.lock:
            self.count += 1
            n = self.count
        if not self.quiet:
            where = f"{sweep.label}/{case.name}" if sweep.label else case.name
            line = f"[{n}/{self.total}] {case.status:6s} {where}  ({case.seconds:.1f} s)"
            if case.status == "failed":
                line += f"  exit {case.exit_code}: {case.error}"
            print(line, flush=True)
        return case

    def run(self, sweeps, order=None):
        """Run every case of every sweep; order: optional list of (sweep, case) to submit first
        (long cases first keeps the pool busy)."""
        work = [(s, c) for s in sweeps for c in s.cases]
        if order:
            first = [w for w in order if w in work]
            work = first + [w for w in work if w not in first]
        self.total = len(work)
        for s in sweeps:
            os.makedirs(s.out, exist_ok=True)
            s.write_summary()
        pool = concurrent.futures.ThreadPoolExecutor(max_workers=self.jobs)
        try:
            futures = [pool.submit(self.run_case, s, c) for s, c in work]
            for f in futures:
                while True:
                    try:
                        f.result(timeout=0.5)
                        break
                    except concurrent.futures.TimeoutError:
                        continue
        except KeyboardInterrupt:
            self.stopping = True
            with self.lock:
                for p in list(self.procs):
                    p.terminate()
            pool.shutdown(wait=True, cancel_futures=True)
            raise
        pool.shutdown(wait=True)
        return [c for s in sweeps for c in s.cases]


def terminate_on_sigterm():
    """Turn SIGTERM (e.g. a ctest timeout) into KeyboardInterrupt, so that the runner stops
    the cases it started instead of leaving them orphaned."""
    def handler(signum, frame):
        raise KeyboardInterrupt
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, handler)


def run_sweeps(sweeps, jobs=2, timeout=None, quiet=False, order=None):
    """Run the sweeps' cases in one pool; returns the number of failed cases."""
    cases = Runner(jobs, timeout, quiet).run(sweeps, order)
    failed = sum(1 for c in cases if c.status != "ok")
    if not quiet:
        print(f"{len(cases)} cases, {failed} failed", flush=True)
    return failed


# --------------------------------------------------------------------------------------------
# Command line of scripts/sweep


class _Ordered(argparse.Action):
    """Keeps --grid and --with in their command-line order (a --with binds to the grid before)."""

    def __call__(self, parser, namespace, values, option_string=None):
        items = getattr(namespace, self.dest, None) or []
        items.append((option_string.lstrip("-"), values))
        setattr(namespace, self.dest, items)


def sweep_parser():
    p = argparse.ArgumentParser(
        prog="sweep",
        description="Run a grid of parameter values over one thrombosim case, cases in "
                    "parallel processes, each in DIR/<case>, with DIR/summary.csv.",
        epilog='example: scripts/sweep examples/sensitivity/A_fibrin.prm --out sweep-gamma '
               '--mode point --grid "Thrombus/Fibrin/Gamma=0|1|2"')
    p.add_argument("case", metavar="CASE.prm")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--mode", choices=["run", "point"], default="run",
                   help="thrombosim command (default run)")
    p.add_argument("--jobs", type=int, default=2, help="parallel cases (default 2)")
    p.add_argument("--set", dest="sets", action="append", default=[], metavar='"Sec/Name=v"',
                   help="fixed parameter for every case (repeatable)")
    p.add_argument("--grid", dest="grid", action=_Ordered, metavar='"Sec/Name=v1|v2"',
                   help="a grid dimension (cartesian product over all --grid)")
    p.add_argument("--with", dest="grid", action=_Ordered, metavar='"Sec/Name=w1|w2"',
                   help="varied together with the preceding --grid (same number of values)")
    p.add_argument("--timeout", type=float, default=None, metavar="SECONDS",
                   help="kill a case after this long (it counts as failed)")
    return p


def sweep_main(argv=None):
    args = sweep_parser().parse_args(argv)
    try:
        if args.jobs < 1:
            raise UsageError("sweep: --jobs must be at least 1")
        for s in args.sets:
            split_assignment(s, "--set")
        dims = parse_dimensions(args.grid or [])
        sweep = Sweep(args.case, args.out, args.mode, args.sets, dims, label="")
        binary = thrombosim_binary()
        if not os.access(binary, os.X_OK):
            raise UsageError(f"sweep: {binary} is not an executable (set THROMBOSIM_BIN)")
    except UsageError as e:
        print(e, file=sys.stderr)
        return 2
    terminate_on_sigterm()
    try:
        failed = run_sweeps([sweep], jobs=args.jobs, timeout=args.timeout)
    except KeyboardInterrupt:
        print("sweep: interrupted", file=sys.stderr)
        return 130
    return 1 if failed else 0


# --------------------------------------------------------------------------------------------
# The sensitivity study's figures (scripts/figures sensitivity, scripts/check-figures)

SENSITIVITY_PANELS = ["fig3A", "fig3B", "fig3C", "fig3D", "fig3E",
                      "fig4A", "fig4B", "fig4C", "fig4D", "fig4E", "fig4F"]
