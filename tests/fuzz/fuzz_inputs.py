#!/usr/bin/env python3
"""Requirement: no input makes thrombosim crash or hang, and every input it rejects gets one
line naming the file and what is wrong (issue 12).

A corpus of damaged inputs is generated (seeded, so the same corpus every time) from every
example parameter file and from a small Gmsh mesh: deleted, duplicated and swapped lines,
values replaced by NaN/Inf/huge/negative/empty/text, unknown sections and parameters,
truncation, binary garbage, empty and unreadable files, bad load curves and boundary specs,
damaged meshes and unwritable output directories. Each case runs `thrombosim check` (the
parameters, the mesh, the setup) or, for a few, a short `thrombosim run`, with a time limit.

Outcomes: accepted (status 0), rejected (status 1, one line on stderr), crash (a signal, an
abort, status 4 = an exception no handler expected, or any other status), hang (the time
limit). The assertion: no crash, no hang, and every rejection names the file (the parameter
file or the mesh it reads, or the option) in one line. The counts of each outcome are printed.

Usage: fuzz_inputs.py BINARY SOURCE_DIR WORK_DIR [--jobs N]
"""

import concurrent.futures
import os
import random
import shutil
import stat
import subprocess
import sys

SEED = 12
CHECK_LIMIT = 60  # s per `check` case; the slowest valid one takes about 2 s
RUN_LIMIT = 120  # s per short `run` case (Time/Maximum steps keeps them short)

VALID_MSH = """$MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
6
1 0 0 0
2 0.25 0 0
3 0.25 0.5 0
4 0 0.5 0
5 0.25 1 0
6 0 1 0
$EndNodes
$Elements
7
1 1 2 2 1 1 2
2 1 2 3 3 5 6
3 1 2 1 4 2 3
4 1 2 1 5 3 5
5 1 2 0 6 4 1
6 3 2 7 1 1 2 3 4
7 3 2 7 1 4 3 5 6
$EndElements
"""

GMSH_CASE = """subsection Problem
  set Geometry = axisymmetric
end
subsection Mesh
  set Type = gmsh
  set File = {mesh}
end
subsection Time
  set End time = 2
  set Initial step = 1
  set Maximum step = 1
end
subsection Load curves
  set Curves = ramp: 0 0, 1 1
end
subsection Boundary conditions
  set Displacement = 0 r 0; 2 z 0
  set Pressure = 3 0.01 ramp
  set Fluid pressure = 3 0
end
"""

BAD_VALUES = ["nan", "NaN", "inf", "-inf", "1e308", "-1e308", "1e-320", "-1", "0", "-0",
              "abc", "", "1,2,3", "true", "99999999999999999999999", "0x10", "1e", "--",
              ";", ":", "\"", "x" * 5000, "\u00e9\u00e8", "1 2", "-1e-300"]
BAD_CURVES = ["ramp: 0 0, 10", "ramp: 10 0, 0 1", "ramp: nan 1", "ramp: 0 inf", "ramp 0 0",
              ": 0 0, 1 1", "ramp: 0 0, 1 1; ramp: 0 0", "ramp: 0 0, 0 1, 0 2",
              "a b: 0 0", "ramp: 1e308 0, -1e308 1", "ramp: 0 0, 1 1;;;"]
BAD_BOUNDARY = ["99 x 0", "0 q 0", "0 x", "x 0 0", "0 x 0 nosuchcurve", ";;;", "0 x nan",
                "-1 x 0", "70000 x 0", "0 x 0; 0 x 0", "0 x 1e308", "0 0 0 0 0 0"]


def mutate_lines(text, rng):
    """One random line-level or value-level mutation of a parameter file."""
    lines = text.split("\n")
    sets = [i for i, l in enumerate(lines) if l.strip().startswith("set ")]
    kind = rng.choice(["delete", "duplicate", "swap", "value", "value", "value", "curve",
                       "boundary", "section", "parameter", "truncate", "garbage", "end"])
    if kind == "delete" and lines:
        del lines[rng.randrange(len(lines))]
    elif kind == "duplicate" and lines:
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i])
    elif kind == "swap" and len(lines) > 1:
        i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
    elif kind == "value" and sets:
        i = rng.choice(sets)
        name = lines[i].split("=")[0]
        lines[i] = name + "= " + rng.choice(BAD_VALUES)
    elif kind == "curve":
        lines += ["subsection Load curves", "  set Curves = " + rng.choice(BAD_CURVES), "end"]
    elif kind == "boundary":
        which = rng.choice(["Displacement", "Pressure", "Fluid pressure", "Fluid flux",
                            "Concentration", "Solute flux"])
        lines += ["subsection Boundary conditions",
                  "  set " + which + " = " + rng.choice(BAD_BOUNDARY), "end"]
    elif kind == "section":
        i = rng.randrange(len(lines) + 1)
        lines[i:i] = ["subsection Bogus section", "  set Something = 1", "end"]
    elif kind == "parameter" and sets:
        i = rng.choice(sets)
        lines.insert(i, "  set No such parameter = 3")
    elif kind == "truncate":
        return text[: rng.randrange(max(1, len(text)))]
    elif kind == "garbage":
        i = rng.randrange(len(text) + 1)
        junk = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 64)))
        return (text[:i].encode() + junk + text[i:].encode())
    elif kind == "end":
        lines.append(rng.choice(["end", "subsection", "subsection Time", "set = 1", "set"]))
    return "\n".join(lines)


def mutate_mesh(rng):
    lines = VALID_MSH.split("\n")
    kind = rng.choice(["delete", "duplicate", "node", "element", "truncate", "garbage",
                       "count", "nan"])
    if kind == "delete":
        del lines[rng.randrange(len(lines))]
    elif kind == "duplicate":
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i])
    elif kind == "node":
        lines[5 + rng.randrange(6)] = rng.choice(["1 0 0", "7 0 0 0", "1 a b c", "",
                                                  "1 1e308 0 0", "-5 0 0 0"])
    elif kind == "element":
        lines[15 + rng.randrange(7)] = rng.choice(["6 3 2 7 1 1 2 3 99", "6 3 2 7 1 1 1 1 1",
                                                   "6 99 2 7 1 1 2 3 4", "6 3 2", "",
                                                   "6 3 2 7 1 1 2 3 4 5 6 7 8",
                                                   "1 1 2 2 1 1 1"])
    elif kind == "count":
        i = rng.choice([4, 13])
        lines[i] = rng.choice(["0", "-1", "1000000", "x", "3"])
    elif kind == "nan":
        lines[5 + rng.randrange(6)] = "2 nan inf 0"
    elif kind == "truncate":
        return VALID_MSH[: rng.randrange(len(VALID_MSH))]
    elif kind == "garbage":
        return bytes(rng.randrange(256) for _ in range(rng.randrange(1, 400)))
    return "\n".join(lines)


def write(path, content):
    with open(path, "wb") as f:
        f.write(content if isinstance(content, bytes) else content.encode("utf-8", "replace"))


def make_corpus(source, work):
    """Returns the cases: (name, argv after the binary, the file names a message may name)."""
    rng = random.Random(SEED)
    cases = []
    examples = []
    for root, _, files in sorted(os.walk(os.path.join(source, "examples"))):
        for f in sorted(files):
            if f.endswith(".prm"):
                examples.append(os.path.join(root, f))
    corpus = os.path.join(work, "corpus")
    os.makedirs(corpus)
    # Parameter-file mutations: 23 per example, some of them stacked.
    for ex in examples:
        text = open(ex, encoding="utf-8").read()
        stem = os.path.basename(ex)[:-4]
        for k in range(23):
            m = text
            for _ in range(1 + (k % 3 == 2)):
                m = mutate_lines(m if isinstance(m, str) else m.decode("utf-8", "replace"), rng)
            p = os.path.join(corpus, "%s-%02d.prm" % (stem, k))
            write(p, m)
            # Relative mesh files of an example stay found: the case is beside a copy.
            cases.append((p, ["check", p], [p]))
    # Gmsh meshes: the valid one, then damaged ones.
    for k in range(30):
        mesh = os.path.join(corpus, "mesh-%02d.msh" % k)
        write(mesh, VALID_MSH if k == 0 else mutate_mesh(rng))
        p = os.path.join(corpus, "gmsh-%02d.prm" % k)
        write(p, GMSH_CASE.format(mesh=mesh))
        cases.append((p, ["check", p], [p, mesh]))
    # Files that are not parameter files.
    special = {
        "empty.prm": b"",
        "blank.prm": b"   \n\n\t\n",
        "comments.prm": b"# only a comment\n",
        "binary.prm": bytes(rng.randrange(256) for _ in range(2000)),
        "nul.prm": b"\x00" * 100,
        "bom.prm": b"\xef\xbb\xbf",
        "utf16.prm": "set x = 1".encode("utf-16"),
        "longline.prm": b"set " + b"x" * 200000 + b" = 1\n",
        "deep.prm": b"subsection A\n" * 500 + b"end\n" * 500,
    }
    for name, content in special.items():
        p = os.path.join(corpus, name)
        write(p, content)
        cases.append((p, ["check", p], [p]))
    missing = os.path.join(corpus, "does-not-exist.prm")
    cases.append((missing, ["check", missing], [missing]))
    folder = os.path.join(corpus, "a-folder.prm")
    os.makedirs(folder)
    cases.append((folder, ["check", folder], [folder]))
    fifo = os.path.join(corpus, "fifo.prm")
    os.mkfifo(fifo)
    cases.append((fifo, ["check", fifo], [fifo]))
    dangling = os.path.join(corpus, "dangling.prm")
    os.symlink(os.path.join(corpus, "nowhere"), dangling)
    cases.append((dangling, ["check", dangling], [dangling]))
    noread = os.path.join(corpus, "unreadable.prm")
    write(noread, open(examples[0], encoding="utf-8").read())
    os.chmod(noread, 0)
    if os.geteuid() != 0:  # root reads it anyway: then it is simply valid
        cases.append((noread, ["check", noread], [noread]))
    # Short runs: the diffusion slab with damaged time, load and boundary settings, and
    # output directories that cannot be written.
    slab = os.path.join(source, "examples", "diffusion", "slab.prm")
    short = ["--set", "Time/End time=2", "--set", "Time/Maximum steps=100", "--set",
             "Output/VTU=false"]
    slab_text = open(slab, encoding="utf-8").read()
    for k in range(10):
        lines = slab_text + "\n"
        kind = k % 4
        if kind == 0:
            lines += "subsection Time\n  set %s = %s\nend\n" % (
                rng.choice(["End time", "Initial step", "Minimum step", "Maximum step",
                            "Growth factor", "Must points"]), rng.choice(BAD_VALUES[:12]))
        elif kind == 1:
            lines += "subsection Load curves\n  set Curves = %s\nend\n" % rng.choice(BAD_CURVES)
        elif kind == 2:
            lines += "subsection Boundary conditions\n  set %s = %s\nend\n" % (
                rng.choice(["Displacement", "Pressure", "Concentration", "Solute flux"]),
                rng.choice(BAD_BOUNDARY))
        else:
            lines = mutate_lines(lines, rng)
        p = os.path.join(corpus, "run-%02d.prm" % k)
        write(p, lines)
        out = os.path.join(work, "out-%02d" % k)
        cases.append((p, ["run", p, "-o", out] + short, [p]))
    blocker = os.path.join(work, "a-file")
    write(blocker, "not a folder")
    for k, out in enumerate(["/proc/thrombosim-cannot", os.path.join(blocker, "sub"), blocker,
                             "/dev/null/x", "/"]):
        cases.append(("-o " + out, ["run", slab, "-o", out] + short, [out, slab]))
    return cases


def run_case(binary, case):
    name, args, files = case
    limit = RUN_LIMIT if args[0] == "run" else CHECK_LIMIT
    try:
        p = subprocess.run([binary] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           stdin=subprocess.DEVNULL, timeout=limit)
    except subprocess.TimeoutExpired:
        return name, "hang", "no answer in %d s" % limit
    err = p.stderr.decode("utf-8", "replace").strip()
    if p.returncode == 0:
        return name, "accepted", ""
    if p.returncode in (1, 3):
        lines = err.split("\n")
        if len(lines) != 1 or not lines[0].startswith("thrombosim: error: "):
            return name, "bad message", err[:500]
        if p.returncode == 1 and not any(f in err for f in files):
            return name, "bad message", "names no file: " + err[:500]
        return name, "rejected" if p.returncode == 1 else "stopped", ""
    return name, "crash", "status %d: %s" % (p.returncode, err[-800:])


def main():
    binary, source, work = sys.argv[1:4]
    jobs = int(sys.argv[sys.argv.index("--jobs") + 1]) if "--jobs" in sys.argv else 2
    if os.path.exists(work):
        for root, dirs, files in os.walk(work):
            for f in files:
                try:
                    os.chmod(os.path.join(root, f), stat.S_IRUSR | stat.S_IWUSR)
                except OSError:
                    pass
        shutil.rmtree(work)
    os.makedirs(work)
    cases = make_corpus(source, work)
    counts = {}
    problems = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        for name, outcome, detail in pool.map(lambda c: run_case(binary, c), cases):
            counts[outcome] = counts.get(outcome, 0) + 1
            if outcome in ("crash", "hang", "bad message"):
                problems.append("%s: %s: %s" % (outcome, name, detail))
    print("fuzz corpus: %d cases" % len(cases))
    for outcome in ["accepted", "rejected", "stopped", "bad message", "crash", "hang"]:
        print("  %-12s %d" % (outcome, counts.get(outcome, 0)))
    for p in problems:
        print(p)
    if len(cases) < 300:
        print("the corpus must hold at least 300 cases")
        return 1
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
