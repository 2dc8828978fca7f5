#!/usr/bin/env python3
"""Requirement (issue 26): a parameter's default value is written once in the source, as the
initial value of the member that holds it, which the component's parameters() declares
through a ParameterVisitor (base/parameter_visitor.h). Lists every parameter whose default is
written more than once:

  A. declared with a literal default, `declare(prm, "Name", "default", ...)`, not by its
     owner's parameters() (`thrombosim parameters --owners` says which): the member it is
     parsed into has an initial value of its own, so the default is written twice (an
     empty default, a list or a name that is empty unless given, is not counted: it is parsed
     into an empty container or string, which has no initial value to disagree);
  B. a default value that appears as an initial value (`x = value;`, a default argument, a
     brace list) more often in the code than there are parameters with that value: a copy of
     the default in a second struct (the positional {0.01, 0., 1.00, ...} of old, a
     Settings struct repeating the parameter's value). Small integers (-1 to 10) are too
     common to attribute and are skipped.

Parameters not yet moved to their owner are listed in default_literal_exceptions.txt, one
Section/Name per line with the reason; the list is a ratchet: a listed parameter that no
longer has two defaults must leave it. A line `not a default: FILE NAME # reason` says that
the initial value of NAME in FILE equals a parameter's default by coincidence (a constant of
an analytic reference, an internal threshold) and is not counted.

usage: check_default_literals.py SOURCE_DIR THROMBOSIM_BINARY [--exceptions FILE]
Exit status 0 if no parameter outside the list has two defaults and every listed one does."""
import argparse
import collections
import pathlib
import re
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from check_code_size import blank_out  # noqa: E402
from compare_parameter_tables import read_table, as_number  # noqa: E402

FOLDERS = ("source", "include", "app")
NUMBER = r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?"
# An initial value: after '=' (member initialiser, default argument: `x = 0.1;`,
# `double theta = 1.)`), or a brace list of numbers (`Fibre f{0.01, 0., 1.00}`).
ASSIGNED = re.compile(r"(?<![=!<>])=\s*(" + NUMBER + r")(?=\s*[;,)])")
BRACES = re.compile(r"\{([-+\d.eE,\s]*)\}")


def trivial(v):
    return v == int(v) and -1 <= v <= 10


def files(root):
    for folder in FOLDERS:
        for p in sorted((root / folder).rglob("*")):
            if p.suffix in (".cc", ".h"):
                yield p


def literal_declarations(binary):
    """The parameters (Section/Name) declared with a literal default."""
    out = subprocess.run([binary, "parameters", "--owners"], check=True, capture_output=True,
                         text=True).stdout
    return {key for key, how in (line.split("\t") for line in out.splitlines()) if how == "literal"}


def initial_values(root, not_defaults):
    """{value: ["file name (line n)", ...]} of the numbers in an initial-value position, except
    the (file, name) pairs of @p not_defaults."""
    found = collections.defaultdict(list)
    for p in files(root):
        code = blank_out(p.read_text(encoding="utf-8"))
        hits = [(m.group(1), m.start(1), m.start()) for m in ASSIGNED.finditer(code)]
        for m in BRACES.finditer(code):
            hits += [(n.group(0), m.start(1) + n.start(), m.start())
                     for n in re.finditer(NUMBER, m.group(1))]
        for number, at, before in hits:
            v = float(number)
            if trivial(v):
                continue
            ident = re.findall(r"\w+", code[max(0, before - 200):before])
            where = f"{p.relative_to(root)} {ident[-1] if ident else ''}"
            if where not in not_defaults:
                found[v].append(f"{where} (line {code.count(chr(10), 0, at) + 1})")
    return found


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("source_dir")
    ap.add_argument("binary")
    ap.add_argument("--exceptions",
                    default=str(pathlib.Path(__file__).with_name("default_literal_exceptions.txt")))
    a = ap.parse_args()
    root = pathlib.Path(a.source_dir)
    table = read_table(subprocess.run([a.binary, "parameters", "--markdown"], check=True,
                                      capture_output=True, text=True).stdout)
    listed, not_defaults = {}, {}
    for line in open(a.exceptions, encoding="utf-8"):
        line = line.split("#", 1)
        key = line[0].strip()
        reason = line[1].strip() if len(line) > 1 else ""
        if key.startswith("not a default:"):
            not_defaults[" ".join(key[len("not a default:"):].split())] = reason
        elif key:
            listed[key] = reason

    literal = literal_declarations(a.binary)
    values = initial_values(root, not_defaults)
    by_value = collections.defaultdict(list)
    for key, (default, _, _) in table.items():
        v = as_number(default)
        if v is not None and not trivial(v):
            by_value[v].append(key)

    twice = {}
    for key, (default, _, _) in table.items():
        if key in literal and default != "":
            twice[key] = "declared with a literal default, not by its owner's parameters()"
    for v, keys in by_value.items():
        # Each parameter with this default owns one initial value; one listed as not yet moved
        # may have its second.
        if len(values.get(v, [])) > len(keys) + sum(key in listed for key in keys):
            for key in keys:
                where = ", ".join(values[v])
                twice.setdefault(key, f"value {v:g} is an initial value {len(values[v])} times "
                                      f"for {len(keys)} parameter(s): {where}")

    problems = []
    for key, why in sorted(twice.items()):
        if key not in listed:
            problems.append(f"{key}: default written more than once: {why}")
    for key in sorted(listed):
        if key not in table:
            problems.append(f"{key}: listed in the exceptions but not a parameter")
        elif key not in twice:
            problems.append(f"{key}: listed in the exceptions but its default is written once "
                            "now: remove it from the list")
    print(f"{len(table)} parameters, {len(twice)} with their default written more than once, "
          f"{len(listed)} of them listed as not yet moved")
    for p in problems:
        print("  " + p)
    if problems:
        print(f"FAILED: {len(problems)} problems")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
