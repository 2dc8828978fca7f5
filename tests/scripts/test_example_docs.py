#!/usr/bin/env python3
"""Requirement: the examples' READMEs and comments describe what the files do: only the case
that `scripts/run` runs without arguments (what scripts/run itself says it runs) is called the
main example or shown as bare `scripts/run`, and a box size stated in a parameter file's
comment ("a x b x c mm") is the file's Mesh/Box size.

Usage: test_example_docs.py [SOURCE_DIR]"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parents[2])
errors = []

# What scripts/run runs without arguments: the line after 'if [ $# -eq 0 ]'.
run = (root / "scripts" / "run").read_text()
default_job = run[run.index("$# -eq 0"):].splitlines()[1]

for readme in sorted(root.glob("examples/*/README.md")):
    case = readme.parent.name
    runs_this = case in default_job
    for n, line in enumerate(readme.read_text().splitlines(), 1):
        bare = re.search(r"(^|\s)scripts/run(\s*(#|$))", line)
        if not runs_this and (bare or re.search(r"main example", line, re.I)):
            errors.append(f"{readme}:{n}: '{line.strip()}', but scripts/run runs "
                          f"'{default_job.strip()}'")

number = r"([0-9.]+)"
for prm in sorted(root.glob("examples/*/*.prm")):
    text = prm.read_text()
    m = re.search(r"^\s*set Box size\s*=\s*(.*)$", text, re.M)
    if not m:
        continue
    size = [float(v) for v in re.split(r"[,\s]+", m.group(1).strip()) if v]
    for n, line in enumerate(text.splitlines(), 1):
        if not line.lstrip().startswith("#"):
            continue
        for c in re.finditer(number + r"\s*x\s*" + number + r"(?:\s*x\s*" + number + r")?\s*mm",
                             line):
            stated = [float(v) for v in c.groups() if v is not None]
            if stated != size:
                errors.append(f"{prm}:{n}: the comment says {c.group(0)}, Box size is "
                              f"{m.group(1).strip()}")

for e in errors:
    print("FAIL:", e)
if not errors:
    print("OK")
sys.exit(1 if errors else 0)
