#!/usr/bin/python3
"""Requirement: a `thrombosim check` started without mpirun is an isolated MPI singleton, with no
orted daemon forked, and has a session folder of its own, so that 8 started at once all succeed
and leave no folder behind; the folders of killed singletons are swept when they hold folders
only; the user's own OpenMPI settings win; under `mpirun -np 2` nothing is changed (the
session folder is mpirun's). See doc/performance.md, Start-up.

  tests/scripts/test_singleton.py WORKDIR      (binary: $THROMBOSIM_BIN, else build/thrombosim)

How it is seen: while the processes run, /proc is polled for their children (OpenMPI 4.1 forks
`orted` from MPI_Init and keeps it until MPI_Finalize, most of a `check`) and TMPDIR (a fresh
folder) for the session folders OpenMPI creates there.
"""
import os
import re
import shutil
import socket
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
BIN = os.environ.get("THROMBOSIM_BIN", os.path.join(REPO, "build", "thrombosim"))
CASE = os.path.join(REPO, "examples", "terzaghi", "terzaghi.prm")
AT_ONCE = 8

failures = []


def expect(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL: " + message)


def clean_environment(tmpdir):
    """This environment without any launcher's or MPI setting, TMPDIR the given folder."""
    env = {k: v for k, v in os.environ.items()
           if not (k.startswith("OMPI_MCA_") or k.startswith("OMPI_COMM_WORLD")
                   or k.startswith("PMIX_") or k.startswith("PMI_"))}
    for k in ("TEMP", "TMP"):
        env.pop(k, None)
    env.update(TMPDIR=tmpdir, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    return env


def children():
    """(parent pid, command name) of every process now."""
    out = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/stat") as f:
                s = f.read()
        except OSError:
            continue
        comm = s[s.index("(") + 1:s.rindex(")")]
        out.append((int(s[s.rindex(")") + 2:].split()[1]), comm))
    return out


def folders(top):
    """Every folder under @p top, relative to it."""
    out = set()
    for root, dirs, _ in os.walk(top):
        for d in dirs:
            out.add(os.path.relpath(os.path.join(root, d), top))
    return out


def watch(commands, env, tmpdir):
    """Starts @p commands at once; returns their results and the children and folders seen."""
    procs = [subprocess.Popen(c, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              stdin=subprocess.DEVNULL, text=True) for c in commands]
    pids = {p.pid for p in procs}
    kids, seen = set(), set()
    deadline = time.monotonic() + 120
    while any(p.poll() is None for p in procs) and time.monotonic() < deadline:
        kids |= {comm for ppid, comm in children() if ppid in pids}
        seen |= folders(tmpdir)
        time.sleep(0.005)
    results = []
    for p in procs:
        try:
            out, err = p.communicate(timeout=max(1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            p.kill()
            out, err = p.communicate()
        results.append((p.returncode, out, err))
    return procs, results, kids, seen


def main():
    work = sys.argv[1] if len(sys.argv) > 1 else "singleton-test"
    shutil.rmtree(work, ignore_errors=True)
    tmpdir = os.path.abspath(os.path.join(work, "tmp"))
    os.makedirs(tmpdir)
    env = clean_environment(tmpdir)
    prefix = f"ompi.{socket.gethostname()}.{os.getuid()}."
    own = re.compile(re.escape(prefix) + r"(\d+)$")

    # 1. Eight singletons at once, twice: all succeed, none forks a daemon, each has its own
    #    session folder TMPDIR/ompi.HOST.UID.PID, and none is left.
    for round_ in (1, 2):
        procs, results, kids, seen = watch([[BIN, "check", CASE]] * AT_ONCE, env, tmpdir)
        for p, (code, out, err) in zip(procs, results):
            expect(code == 0 and out.strip().endswith("is valid"),
                   f"round {round_}: check (pid {p.pid}) exit {code}: {err.strip()[:300]}")
            expect(err.strip() == "", f"round {round_}: check (pid {p.pid}) wrote to stderr: "
                   f"{err.strip()[:300]}")
        expect(not kids, f"round {round_}: the singletons forked {sorted(kids)} (no daemon "
               "expected: ess_singleton_isolated)")
        tops = {s.split(os.sep)[0] for s in seen}
        pids = {p.pid for p in procs}
        mine = {int(own.match(t).group(1)) for t in tops if own.match(t)}
        expect(tops and all(own.match(t) for t in tops),
               f"round {round_}: session folders not one per process: {sorted(tops)}")
        expect(mine <= pids and len(mine) >= AT_ONCE // 2,
               f"round {round_}: per-process session folders {sorted(mine)} of pids {sorted(pids)}")
        expect(os.listdir(tmpdir) == [], f"round {round_}: left behind: {os.listdir(tmpdir)}")
        print(f"round {round_}: {AT_ONCE} at once, exits {[r[0] for r in results]}, children "
              f"{sorted(kids)}, session folders of {len(mine)} of the {AT_ONCE} seen")

    # 2. A killed singleton's folder (folders only) is swept by the next start; one holding a
    #    file is kept.
    dead = subprocess.Popen(["true"])
    dead.wait()
    stale = os.path.join(tmpdir, prefix + str(dead.pid))
    os.makedirs(os.path.join(stale, "jf.0", "1", "0"))
    dead2 = subprocess.Popen(["true"])
    dead2.wait()
    kept = os.path.join(tmpdir, prefix + str(dead2.pid))
    os.makedirs(os.path.join(kept, "jf.0"))
    with open(os.path.join(kept, "jf.0", "note"), "w") as f:
        f.write("not OpenMPI's\n")
    _, results, _, _ = watch([[BIN, "check", CASE]], env, tmpdir)
    expect(results[0][0] == 0, f"check beside stale folders: exit {results[0][0]}")
    expect(not os.path.exists(stale), f"the stale empty session folder {stale} was not swept")
    expect(os.path.isfile(os.path.join(kept, "jf.0", "note")),
           "a stale folder holding a file was removed")
    shutil.rmtree(tmpdir)
    os.makedirs(tmpdir)

    # 3. The user's settings win: a daemon when asked for, the user's session folder.
    _, results, kids, seen = watch([[BIN, "check", CASE]],
                                   dict(env, OMPI_MCA_ess_singleton_isolated="0"), tmpdir)
    expect(results[0][0] == 0 and "orted" in kids,
           f"OMPI_MCA_ess_singleton_isolated=0: exit {results[0][0]}, children {sorted(kids)}")
    expect(not any(own.match(s.split(os.sep)[0]) for s in seen),
           f"OMPI_MCA_ess_singleton_isolated=0: a per-process session folder: {sorted(seen)}")
    theirs = os.path.join(tmpdir, "theirs")
    _, results, kids, seen = watch([[BIN, "check", CASE]],
                                   dict(env, OMPI_MCA_orte_top_session_dir=theirs), tmpdir)
    expect(results[0][0] == 0 and not kids and "theirs" in seen,
           f"OMPI_MCA_orte_top_session_dir: exit {results[0][0]}, children {sorted(kids)}, "
           f"folders {sorted(seen)}")
    shutil.rmtree(tmpdir)
    os.makedirs(tmpdir)

    # 4. mpirun -np 2: the ranks are mpirun's children, and the session folder is mpirun's
    #    (no per-process one).
    procs, results, kids, seen = watch([["mpirun", "-np", "2", BIN, "check", CASE]], env, tmpdir)
    tops = {s.split(os.sep)[0] for s in seen}
    expect(results[0][0] == 0, f"mpirun -np 2 check: exit {results[0][0]}: "
           f"{results[0][2].strip()[:300]}")
    expect(tops and not any(own.match(t) for t in tops),
           f"mpirun -np 2: session folders {sorted(tops)} (mpirun's own expected)")
    print(f"mpirun -np 2: exit {results[0][0]}, children {sorted(kids)}, folders {sorted(tops)}")

    shutil.rmtree(work, ignore_errors=True)
    if failures:
        print(f"{len(failures)} failure(s)")
        sys.exit(1)
    print("singleton: all checks passed")


if __name__ == "__main__":
    main()
