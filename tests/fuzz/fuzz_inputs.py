#!/usr/bin/env python3
"""Requirement: no input makes thrombosim crash or hang; every input it refuses gets one line
naming the file and what is wrong (issue 12); an input `check` accepts is one `run` starts on
(issue 30); and no case writes outside its own scratch folder.

A corpus of damaged inputs is generated (seeded, so the same corpus every time) from the
example parameter files and from a small Gmsh mesh: deleted, duplicated and swapped lines,
values replaced by NaN/Inf/huge/negative/empty/text, unknown sections and parameters,
truncation, binary garbage, empty and unreadable files, bad load curves and boundary specs,
damaged meshes and unwritable output directories.

Each case is a Case: the arguments after the binary (`check FILE`, or `run FILE -o OUT ...`),
the outcomes it allows, and the words a refusal must contain. Outcomes:
  refused  status 1 and one line on stderr, "thrombosim: error: ...", holding every word of
           the case (a file, a parameter's name; a tuple: one of its words);
  ran      `check` accepted (status 0) and then a one-step `run` of the same file started and
           finished its first step (status 0, or killed by THROMBOSIM_FAULT=step:1 right after
           it), or a `run` case finished (status 0);
  stopped  status 3 and one line: the run started but cannot go on (physics, not input).
Anything else fails the test: a crash (a signal, an abort, status 4 = an exception no handler
expected, any other status), a hang (the time limit), a message of more than one line or one
that misses a word, `check` accepting what `run` then refuses (status 1 from the one-step
run), or an outcome the case does not allow. The counts of each outcome are printed.

Every case runs in its own folder (WORK_DIR/cases/NNN, its working directory): a `run` writes
only to OUT (that folder's out/) or to a target that cannot be written even as root (under
/proc, /dev/null); the runner refuses a case table that says otherwise. (A scan of / after
the run was tried: on a shared machine it saw other suites' files, so it is not part of it.)

Adding a case (in make_corpus, or in extra_cases for hand-written ones):
    cases.append(Case("what it is", ["check", prm], REFUSED, [prm, "Mesh/File"]))
    cases.append(Case("what it is", ["run", prm, "-o", OUT] + SHORT, RUNS))
  - args: after the binary; the word OUT is replaced by the case's output folder.
  - expect: REFUSED, RUNS, EITHER (refused or ran), or ANY (refused, ran or stopped).
  - words: what a refusal must name; the parameter file at least. A tuple: any one of its words.
  - after: a function of the case's folder, called once the case has run: None, or what is
    wrong there (a user's file the run removed).
  - cwd: the working directory (default: the case's own folder), e.g. a folder holding a mesh
    that the parameter file names without a path; files a case needs are written by
    make_corpus before the cases run (case_dir(work, len(cases)) is the folder of the case
    about to be appended).
A value mutation of a parameter whose pattern (`thrombosim parameters`) cannot hold the new
value expects a refusal naming the parameter; other random mutations allow any outcome but
a refusal must still name the file (and the parameter, for a value).

Usage: fuzz_inputs.py BINARY SOURCE_DIR WORK_DIR [--jobs N] [--only TEXT]
  --only TEXT: run only the cases whose name holds TEXT (while writing one).
  --verbose: print every case's outcome and message.
"""

import concurrent.futures
import os
import random
import re
import shutil
import stat
import subprocess
import sys
import time

SEED = 12
CHECK_LIMIT = 60  # s per `check`; the slowest valid one takes about 2 s
RUN_LIMIT = 120  # s per `run`: the one-step runs take 1 to 8 s (the 3D thrombus example)

REFUSED = frozenset(["refused"])
RUNS = frozenset(["ran"])
EITHER = frozenset(["refused", "ran"])
ANY = frozenset(["refused", "ran", "stopped"])

OUT = "OUT"  # in a case's args: its output folder
# Targets a run may name that no one can write, root included (procfs refuses every new file).
UNWRITABLE = ("/proc/", "/dev/null/")
# The short `run` cases' settings: a few steps, no VTU.
SHORT = ["--set", "Time/End time=2", "--set", "Time/Maximum steps=100", "--set",
         "Output/VTU=false"]


class Case:
    def __init__(self, name, args, expect, words=(), cwd=None, after=None):
        self.name, self.args, self.expect, self.words, self.cwd = name, args, expect, words, cwd
        # after(folder): None, or what is wrong with the case's folder once it has run
        self.after = after
        self.index = None  # set by main(): the case's folder is case_dir(index)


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


# The parameters' patterns, from `thrombosim parameters`: (section path, name) -> "allowed:" text.
PATTERNS = {}


def read_patterns(binary):
    section = ""
    name = None
    text = subprocess.run([binary, "parameters"], stdout=subprocess.PIPE, check=True,
                          stdin=subprocess.DEVNULL).stdout.decode()
    for line in text.split("\n"):
        if line.startswith("subsection "):
            section = line[len("subsection "):].strip()
        elif line.startswith("  ") and not line.startswith("   ") and "=" in line:
            name = line.split("=")[0].strip()
        elif line.strip().startswith("allowed:") and name is not None:
            PATTERNS[(section, name)] = line.strip()[len("allowed:"):].strip()
            name = None


NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")
INTEGER = re.compile(r"[+-]?\d+")


def pattern_refuses(pattern, value):
    """True if the pattern certainly refuses @p value (deal.II reads numbers with an
    istringstream: the whole value must be a decimal number within the bounds); False if it
    may accept it (or it is not known)."""
    v = value.strip()
    bounds = re.match(r"A floating point number v such that (\S+) <= v <= (\S+)$", pattern) or \
        re.match(r"An integer n such that (\S+) <= n <= (\S+)$", pattern)
    if bounds:
        lo, hi = [float(b.replace("MAX_DOUBLE", "1.7976931348623157e308")) for b in bounds.groups()]
        whole = INTEGER if pattern.startswith("An integer") else NUMBER
        if not whole.fullmatch(v):
            return True
        x = float(v)
        if 0 < abs(x) < 1e-300:
            return False  # below the normal range: the stream's reading is not certain
        return not lo <= x <= hi
    if pattern.startswith("A boolean value"):
        return v not in ("true", "false", "yes", "no", "0", "1", "-0")
    if pattern.startswith("Any one of "):
        return v not in [o.strip() for o in pattern[len("Any one of "):].split(",")]
    return False


def section_at(lines, i):
    """The section path of line @p i, as `thrombosim parameters` names it."""
    path = []
    for l in lines[:i]:
        s = l.strip()
        if s.startswith("subsection "):
            path.append(s[len("subsection "):].strip())
        elif s == "end" and path:
            path.pop()
    if len(path) > 1 and path[0] == "Solutes":
        path[1] = "<name>"  # a solute's own subsection
    return "/".join(path)


def line_kind(line):
    s = line.strip()
    if s.startswith("set "):
        return "set"
    if s == "" or s.startswith("#"):
        return "blank"
    return "structure"  # subsection / end


def mutate_lines(text, rng):
    """One random line-level or value-level mutation of a valid parameter file: returns the
    damaged text, the outcomes it allows and the words a refusal must hold (beside the file)."""
    lines = text.split("\n")
    sets = [i for i, l in enumerate(lines) if l.strip().startswith("set ")]
    kind = rng.choice(["delete", "duplicate", "swap", "value", "value", "value", "curve",
                       "boundary", "section", "parameter", "truncate", "garbage", "end"])
    if kind == "delete" and lines:
        i = rng.randrange(len(lines))
        k = line_kind(lines[i])
        del lines[i]
        # a comment is nothing; a subsection without its end (or an end without its
        # subsection) is always wrong; a missing set line takes the default
        return "\n".join(lines), {"blank": RUNS, "structure": REFUSED, "set": ANY}[k], []
    if kind == "duplicate" and lines:
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i])
        # a set line given twice keeps its value: the same case
        return "\n".join(lines), REFUSED if line_kind(lines[i]) == "structure" else RUNS, []
    if kind == "swap" and len(lines) > 1:
        i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
        return "\n".join(lines), ANY, []
    if kind == "value" and sets:
        i = rng.choice(sets)
        name = lines[i].split("=")[0]
        value = rng.choice(BAD_VALUES)
        lines[i] = name + "= " + value
        name = name.strip()[4:].strip()
        pattern = PATTERNS.get((section_at(lines, i), name), "")
        # a refusal names the parameter (the name, as deal.II's messages give it); a value its
        # pattern does not allow is refused
        return ("\n".join(lines), REFUSED if pattern_refuses(pattern, value) else ANY, [name])
    if kind == "curve":
        lines += ["subsection Load curves", "  set Curves = " + rng.choice(BAD_CURVES), "end"]
        return "\n".join(lines), ANY, [("curve", "Curves")]
    if kind == "boundary":
        which = rng.choice(["Displacement", "Pressure", "Fluid pressure", "Fluid flux",
                            "Concentration", "Solute flux"])
        lines += ["subsection Boundary conditions",
                  "  set " + which + " = " + rng.choice(BAD_BOUNDARY), "end"]
        # the example's own boundary values are replaced too: a refusal may be about them
        return "\n".join(lines), ANY, [("oundary", "curve", "solute")]
    if kind == "section":
        i = rng.randrange(len(lines) + 1)
        lines[i:i] = ["subsection Bogus section", "  set Something = 1", "end"]
        return "\n".join(lines), REFUSED, ["Bogus section"]
    if kind == "parameter" and sets:
        i = rng.choice(sets)
        lines.insert(i, "  set No such parameter = 3")
        return "\n".join(lines), REFUSED, ["No such parameter"]
    if kind == "truncate":
        return text[: rng.randrange(max(1, len(text)))], ANY, []
    if kind == "garbage":
        i = rng.randrange(len(text) + 1)
        junk = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 64)))
        return (text[:i].encode() + junk + text[i:].encode()), ANY, []
    if kind == "end":
        lines.append(rng.choice(["end", "subsection", "subsection Time", "set = 1", "set"]))
        return "\n".join(lines), REFUSED, []
    return "\n".join(lines), RUNS, []  # nothing to change


def mutate_mesh(rng):
    """A damaged copy of VALID_MSH and the outcomes it allows."""
    lines = VALID_MSH.split("\n")
    kind = rng.choice(["delete", "duplicate", "node", "element", "truncate", "garbage",
                       "count", "nan"])
    if kind == "delete":
        del lines[rng.randrange(len(lines))]
        return "\n".join(lines), EITHER
    if kind == "duplicate":
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i])
        return "\n".join(lines), EITHER
    if kind == "node":
        lines[5 + rng.randrange(6)] = rng.choice(["1 0 0", "7 0 0 0", "1 a b c", "",
                                                  "1 1e308 0 0", "-5 0 0 0"])
        return "\n".join(lines), EITHER
    if kind == "element":
        lines[15 + rng.randrange(7)] = rng.choice(["6 3 2 7 1 1 2 3 99", "6 3 2 7 1 1 1 1 1",
                                                   "6 99 2 7 1 1 2 3 4", "6 3 2", "",
                                                   "6 3 2 7 1 1 2 3 4 5 6 7 8",
                                                   "1 1 2 2 1 1 1"])
        return "\n".join(lines), EITHER
    if kind == "count":
        i = rng.choice([4, 13])
        lines[i] = rng.choice(["0", "-1", "1000000", "x", "3"])
        return "\n".join(lines), REFUSED
    if kind == "nan":
        lines[5 + rng.randrange(6)] = "2 nan inf 0"
        return "\n".join(lines), REFUSED
    if kind == "truncate":
        return VALID_MSH[: rng.randrange(len(VALID_MSH))], EITHER
    return bytes(rng.randrange(256) for _ in range(rng.randrange(1, 400))), REFUSED


def write(path, content):
    with open(path, "wb") as f:
        f.write(content if isinstance(content, bytes) else content.encode("utf-8", "replace"))


def union(a, b):
    return frozenset(a | b)


def make_corpus(binary, source, work):
    """The cases, with the files they read written into WORK_DIR/corpus."""
    read_patterns(binary)
    rng = random.Random(SEED)
    cases = []
    examples = []
    for root, _, files in sorted(os.walk(os.path.join(source, "examples"))):
        for f in sorted(files):
            # fit.prm is read by `thrombosim fit`: `check` refuses its Fit section whatever
            # else it holds, so its mutations would test nothing
            if f.endswith(".prm") and f != "fit.prm":
                examples.append(os.path.join(root, f))
    corpus = os.path.join(work, "corpus")
    os.makedirs(corpus)
    # Parameter-file mutations: 23 per example, one in three of them two stacked.
    for ex in examples:
        text = open(ex, encoding="utf-8").read()
        stem = os.path.basename(ex)[:-4]
        for k in range(23):
            m, expect, words = mutate_lines(text, rng)
            if k % 3 == 2:
                if isinstance(m, bytes):
                    m = m.decode("utf-8", "replace")
                m, expect2, _ = mutate_lines(m, rng)
                # two changes: either may be what a refusal names
                expect, words = union(expect, expect2), []
                if expect != RUNS:
                    expect = ANY
            p = os.path.join(corpus, "%s-%02d.prm" % (stem, k))
            write(p, m)
            cases.append(Case(p, ["check", p], expect, [p] + words))
    # Gmsh meshes: the valid one, then damaged ones; a refusal names the mesh or the case.
    for k in range(30):
        mesh = os.path.join(corpus, "mesh-%02d.msh" % k)
        content, expect = (VALID_MSH, RUNS) if k == 0 else mutate_mesh(rng)
        write(mesh, content)
        p = os.path.join(corpus, "gmsh-%02d.prm" % k)
        write(p, GMSH_CASE.format(mesh=mesh))
        cases.append(Case(p, ["check", p], expect, [(p, mesh)]))
        # The same from the case's own folder, named without a folder, as most people type it
        # (issue 25: every Gmsh case ended with exit 4 this way).
        folder = case_dir(work, len(cases))
        os.makedirs(folder)
        write(os.path.join(folder, "mesh.msh"), content)
        write(os.path.join(folder, "case.prm"), GMSH_CASE.format(mesh="mesh.msh"))
        cases.append(Case("gmsh-%02d by its bare name" % k, ["check", "case.prm"], expect,
                          [("case.prm", "mesh.msh")]))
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
        cases.append(Case(p, ["check", p], REFUSED, [p]))
    # Binary input named without a folder: refused, its bytes quoted (one_line_error).
    folder = case_dir(work, len(cases))
    os.makedirs(folder)
    write(os.path.join(folder, "binary.prm"), special["binary.prm"])
    cases.append(Case("binary.prm by its bare name", ["check", "binary.prm"], REFUSED,
                      ["binary.prm"]))
    missing = os.path.join(corpus, "does-not-exist.prm")
    cases.append(Case(missing, ["check", missing], REFUSED, [missing]))
    folder = os.path.join(corpus, "a-folder.prm")
    os.makedirs(folder)
    cases.append(Case(folder, ["check", folder], REFUSED, [folder, "directory"]))
    fifo = os.path.join(corpus, "fifo.prm")
    os.mkfifo(fifo)
    cases.append(Case(fifo, ["check", fifo], REFUSED, [fifo, "regular file"]))
    dangling = os.path.join(corpus, "dangling.prm")
    os.symlink(os.path.join(corpus, "nowhere"), dangling)
    cases.append(Case(dangling, ["check", dangling], REFUSED, [dangling]))
    noread = os.path.join(corpus, "unreadable.prm")
    write(noread, open(examples[0], encoding="utf-8").read())
    os.chmod(noread, 0)
    # root reads it anyway: then it is simply the valid example
    cases.append(Case(noread, ["check", noread], RUNS if os.geteuid() == 0 else REFUSED,
                      [noread]))
    # Short runs: the diffusion slab with damaged time, load and boundary settings.
    slab = os.path.join(source, "examples", "diffusion", "slab.prm")
    slab_text = open(slab, encoding="utf-8").read()
    for k in range(10):
        lines = slab_text + "\n"
        kind = k % 4
        words = []
        if kind == 0:
            name = rng.choice(["End time", "Initial step", "Minimum step", "Maximum step",
                               "Growth factor", "Must points"])
            lines += "subsection Time\n  set %s = %s\nend\n" % (name, rng.choice(BAD_VALUES[:12]))
            words = [name]
        elif kind == 1:
            lines += "subsection Load curves\n  set Curves = %s\nend\n" % rng.choice(BAD_CURVES)
            words = [("curve", "Curves")]
        elif kind == 2:
            lines += "subsection Boundary conditions\n  set %s = %s\nend\n" % (
                rng.choice(["Displacement", "Pressure", "Concentration", "Solute flux"]),
                rng.choice(BAD_BOUNDARY))
            words = [("oundary", "curve", "solute")]
        else:
            lines, _, words = mutate_lines(lines, rng)
        p = os.path.join(corpus, "run-%02d.prm" % k)
        write(p, lines)
        cases.append(Case(p, ["run", p, "-o", OUT] + SHORT, ANY, [p] + words))
    # Output folders that cannot be written (root included): a refusal naming the folder.
    # (Not "/": root may write there, and the run then litters the machine's root folder.)
    for out in ["/proc/thrombosim-cannot", "/proc", "/dev/null/x", "file", "file/sub"]:
        if out.startswith("file"):
            # a file where the folder should be, in the case's own folder
            folder = case_dir(work, len(cases))
            os.makedirs(folder)
            write(os.path.join(folder, "file"), "not a folder")
            out = os.path.join(folder, out)
        cases.append(Case("-o " + out, ["run", slab, "-o", out] + SHORT, REFUSED, [out]))
    # An output folder whose checkpoints/ holds the user's own file: a fresh run keeps it
    # (issue 25: the run removed checkpoints/ whole).
    folder = case_dir(work, len(cases))
    os.makedirs(os.path.join(folder, "out", "checkpoints"))
    write(os.path.join(folder, "out", "checkpoints", "mydata.txt"), "mine\n")
    cases.append(Case("-o OUT with the user's OUT/checkpoints/mydata.txt",
                      ["run", slab, "-o", OUT] + SHORT, RUNS, [slab], after=user_file_kept))
    return cases + extra_cases(source, work)


def user_file_kept(folder):
    p = os.path.join(folder, "out", "checkpoints", "mydata.txt")
    if not os.path.isfile(p) or open(p).read() != "mine\n":
        return "the run removed or changed the user's " + p
    return None


def extra_cases(source, work):
    """Hand-written cases, one expected outcome each (the module's docstring: how to add one)."""
    slab = os.path.join(source, "examples", "diffusion", "slab.prm")
    return [
        # check accepted an impossible smallest step, and run then refused it at once
        Case("Minimum step = 1e308", ["check", slab, "--set", "Time/Minimum step=1e308"],
             REFUSED, [slab, "Minimum step"]),
        Case("Minimum step > Initial step", ["check", slab, "--set", "Time/Minimum step=0.5",
                                              "--set", "Time/Initial step=0.1"],
             REFUSED, [slab, "Minimum step", "Initial step"]),
        # check accepted it, and the run stopped at t = 0: the first residual overflowed
        Case("Displacement = 1e308", ["check", slab, "--set",
                                      "Boundary conditions/Displacement=3 z 1e308"],
             REFUSED, [slab, "Boundary conditions/Displacement", "1e308"]),
        # the unmutated example, as a control of the one-step run
        Case("slab.prm as it is", ["check", slab], RUNS),
    ]


def case_dir(work, index):
    return os.path.join(work, "cases", "%03d" % index)


def check_targets(case, folder):
    """A run's -o must be OUT, inside the case's folder, or a target no one can write."""
    args = case.args
    for i, a in enumerate(args[:-1]):
        if a in ("-o", "--output"):
            target = args[i + 1]
            if target == OUT or target == "/proc" or target.startswith(UNWRITABLE):
                continue
            if not (os.path.realpath(target) + "/").startswith(os.path.realpath(folder) + "/"):
                raise SystemExit("fuzz_inputs.py: case '%s' writes to %s, outside its folder %s"
                                 % (case.name, target, folder))
    if args[0] == "run" and "-o" not in args and "--output" not in args:
        raise SystemExit("fuzz_inputs.py: run case '%s' has no -o" % case.name)


def one_line_error(err, words):
    """None if err is one 'thrombosim: error:' line holding every word, else what is wrong."""
    lines = err.split("\n")
    if len(lines) != 1 or not lines[0].startswith("thrombosim: error: "):
        return "not one 'thrombosim: error:' line: " + err[:500]
    # Safe on a terminal (issue 25): no control byte, DEL or invalid UTF-8 (execute() marks it)
    # of the input echoed raw; such bytes are quoted as \xNN. (A U+FFFD is valid UTF-8: the
    # stacked mutations write it into the files themselves.)
    if any(ord(c) < 0x20 or ord(c) == 0x7f for c in lines[0]):
        return "bytes not quoted: " + ascii(lines[0][:300])
    for w in words:
        alternatives = w if isinstance(w, tuple) else (w,)
        if not any(a in err for a in alternatives):
            return "does not name %s: %s" % (" or ".join("'%s'" % a for a in alternatives),
                                              err[:500])
    return None


def execute(binary, args, cwd, limit, env=None):
    try:
        p = subprocess.run([binary] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           stdin=subprocess.DEVNULL, timeout=limit, cwd=cwd, env=env)
    except subprocess.TimeoutExpired:
        return None, ""
    try:
        err = p.stderr.decode("utf-8")
    except UnicodeDecodeError:
        # bytes the program echoed raw (one_line_error refuses the marker, a control byte)
        err = "\x00invalid UTF-8: " + p.stderr.decode("utf-8", "replace")
    return p.returncode, err.strip()


def run_case(binary, work, case):
    """(outcome, detail): outcome is refused, ran or stopped, or a failure (crash, hang, bad
    message, check/run disagree, or what the case's own after() finds wrong)."""
    outcome, detail = run_case_alone(binary, work, case)
    problem = case.after(case_dir(work, case.index)) if case.after else None
    return ("folder damaged", problem) if problem else (outcome, detail)


def run_case_alone(binary, work, case):
    folder = case_dir(work, case.index)
    out = os.path.join(folder, "out")
    args = [out if a == OUT else a for a in case.args]
    cwd = case.cwd or folder
    limit = RUN_LIMIT if args[0] == "run" else CHECK_LIMIT
    status, err = execute(binary, args, cwd, limit)
    if status is None:
        return "hang", "no answer in %d s" % limit
    if status == 0 and args[0] == "check":
        # Accepted: one step of the same case must start and finish. THROMBOSIM_FAULT kills
        # the run right after its first step (base/interruption.h).
        run_args = ["run"] + args[1:] + ["-o", out]
        env = dict(os.environ, THROMBOSIM_FAULT="step:1")
        status, err = execute(binary, run_args, cwd, RUN_LIMIT, env)
        if status is None:
            return "hang", "the one-step run gave no answer in %d s" % RUN_LIMIT
        if status in (0, -9):
            return "ran", ""
        if status == 1:
            return "check/run disagree", "check accepted, the one-step run refused: " + err[:500]
        if status == 3:
            problem = one_line_error(err, [])
            return ("bad message", "one-step run: " + problem) if problem else ("stopped", err)
        return "crash", "one-step run, status %d: %s" % (status, err[-800:])
    if status == 0:
        return "ran", ""
    if status == 1:
        problem = one_line_error(err, case.words)
        return ("bad message", problem) if problem else ("refused", err)
    if status == 3:
        problem = one_line_error(err, [])
        return ("bad message", problem) if problem else ("stopped", err)
    return "crash", "status %d: %s" % (status, err[-800:])


def main():
    binary, source, work = sys.argv[1:4]
    binary, source, work = os.path.abspath(binary), os.path.abspath(source), os.path.abspath(work)
    jobs = int(sys.argv[sys.argv.index("--jobs") + 1]) if "--jobs" in sys.argv else 2
    only = sys.argv[sys.argv.index("--only") + 1] if "--only" in sys.argv else None
    if os.path.exists(work):
        for root, dirs, files in os.walk(work):
            for f in files:
                try:
                    os.chmod(os.path.join(root, f), stat.S_IRUSR | stat.S_IWUSR)
                except OSError:
                    pass
        shutil.rmtree(work)
    os.makedirs(work)
    cases = make_corpus(binary, source, work)
    for i, c in enumerate(cases):
        c.index = i
        os.makedirs(case_dir(work, i), exist_ok=True)
        check_targets(c, case_dir(work, i))
    if only is not None:
        cases = [c for c in cases if only in c.name]
    counts = {}
    problems = []
    def timed(case):
        start = time.time()
        result = run_case(binary, work, case)
        return result, time.time() - start

    seconds = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        for case, ((outcome, detail), took) in zip(cases, pool.map(timed, cases)):
            seconds.append((took, case.name))
            counts[outcome] = counts.get(outcome, 0) + 1
            if "--verbose" in sys.argv:
                print("%-8s %-14s %s %s" % (outcome, "/".join(sorted(case.expect)), case.name,
                                            detail[:200]))
            if outcome not in ANY:
                problems.append("%s: %s: %s" % (outcome, case.name, detail))
            elif outcome not in case.expect:
                problems.append("unexpected: %s: %s, expected %s %s" % (
                    case.name, outcome, " or ".join(sorted(case.expect)), detail[:300]))
    print("fuzz corpus: %d cases (%d expected refused, %d expected to run, %d either)" % (
        len(cases), sum(c.expect == REFUSED for c in cases), sum(c.expect == RUNS for c in cases),
        sum(c.expect not in (REFUSED, RUNS) for c in cases)))
    for outcome in ["refused", "ran", "stopped", "bad message", "check/run disagree", "crash",
                    "hang", "folder damaged"]:
        print("  %-18s %d" % (outcome, counts.get(outcome, 0)))
    seconds.sort(reverse=True)
    print("  %.0f s in all cases; the slowest: %s" % (
        sum(t for t, _ in seconds), ", ".join("%s %.1f s" % (os.path.basename(n), t)
                                              for t, n in seconds[:4])))
    for p in problems:
        print(p)
    if len(cases) < 300 and only is None:
        print("the corpus must hold at least 300 cases")
        return 1
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
