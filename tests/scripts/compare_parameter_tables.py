#!/usr/bin/env python3
"""Requirement (issue 26): restructuring the parameters changes doc/parameters.md in number
format and wording only. Compares two parameter references (the Markdown of
`thrombosim parameters --markdown`) by value: every parameter of the old table is in the new
one under the same section and name, with a numerically equal default, the same allowed
range (numbers compared as numbers) and the same unit (the first [...] of its meaning). New
parameters and grown selections are refused unless listed in ADDED / GROWN below, each with
the change that brought it.

usage: compare_parameter_tables.py OLD.md NEW.md   (NEW.md '-' or a thrombosim binary: run it)
"""
import re
import subprocess
import sys

# Parameters that a later change added, with the change.
ADDED = {
    "Material/Permeability/Holmes-Mow/k0": "Holmes-Mow permeability law (issue 26)",
    "Material/Permeability/Holmes-Mow/kappa": "Holmes-Mow permeability law (issue 26)",
    "Material/Permeability/Holmes-Mow/M": "Holmes-Mow permeability law (issue 26)",
    "Boundary conditions/Traction": "dead-load traction, the boundary-condition registry (issue 26)",
    "Time/Integrator": "backward Euler or BDF2 (issue 27)",
    "Time/Tolerance": "error-controlled steps (issue 27)",
    "Newton/Jacobian reuse": "Newton's Jacobian reuse, modified Newton (issue 27)",
    "Newton/Jacobian reuse contraction": "Newton's Jacobian reuse, modified Newton (issue 27)",
}
# Selections whose choices a later change extended: the added choices.
GROWN = {
    "Material/Permeability/Law": {"Holmes-Mow"},
}


def read_table(text):
    """{section/name: (default, allowed, meaning)} from the Markdown reference."""
    entries, section = {}, None
    for line in text.splitlines():
        m = re.match(r"^## (.+)$", line)
        if m:
            section = m.group(1).strip()
            continue
        if section is None or not line.startswith("| ") or line.startswith("| Parameter |"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
        if len(cells) != 4:
            raise SystemExit(f"malformed row in section {section}: {line}")
        name, default, allowed, meaning = cells
        entries[f"{section}/{name}"] = (default.strip("`"), allowed, meaning)
    return entries


def as_number(text):
    try:
        return float(text)
    except ValueError:
        return None


def same_value(a, b):
    x, y = as_number(a), as_number(b)
    if x is not None and y is not None:
        return x == y
    # Lists of numbers ("1, 1, 4") and other text: compare word by word, numbers by value.
    wa, wb = re.split(r"[\s,]+", a.strip()), re.split(r"[\s,]+", b.strip())
    if len(wa) != len(wb):
        return False
    for u, v in zip(wa, wb):
        nu, nv = as_number(u), as_number(v)
        if not ((nu is not None and nu == nv) or u == v):
            return False
    return True


def choices(allowed):
    m = re.match(r"^Any one of (.*)$", allowed)
    return None if m is None else {c.strip() for c in m.group(1).split(", ")}


def unit(meaning):
    m = re.search(r"\[([^\]]*)\]", meaning)
    return None if m is None else m.group(1).strip()


def compare(old, new):
    problems = []
    for key, (default, allowed, meaning) in old.items():
        if key not in new:
            problems.append(f"{key}: missing from the new table")
            continue
        d2, a2, m2 = new[key]
        if not same_value(default, d2):
            problems.append(f"{key}: default {default!r} became {d2!r}")
        c1, c2 = choices(allowed), choices(a2)
        if c1 is not None and c2 is not None:
            if c1 != c2 and c2 - c1 != GROWN.get(key, set()) or not c1 <= c2:
                problems.append(f"{key}: choices {sorted(c1)} became {sorted(c2)}")
        elif not same_value(allowed, a2):
            problems.append(f"{key}: allowed {allowed!r} became {a2!r}")
        if unit(meaning) != unit(m2):
            problems.append(f"{key}: unit {unit(meaning)!r} became {unit(m2)!r}")
    for key in new:
        if key not in old and key not in ADDED:
            problems.append(f"{key}: new, and not listed as added")
    for key in ADDED:
        if key not in new:
            problems.append(f"{key}: listed as added but not in the new table")
    return problems


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    old = read_table(open(sys.argv[1], encoding="utf-8").read())
    if sys.argv[2].endswith(".md"):
        new_text = open(sys.argv[2], encoding="utf-8").read()
    else:
        new_text = subprocess.run([sys.argv[2], "parameters", "--markdown"], check=True,
                                  capture_output=True, text=True).stdout
    new = read_table(new_text)
    problems = compare(old, new)
    print(f"{len(old)} parameters before, {len(new)} now ({len(ADDED)} added by later changes)")
    for p in problems:
        print("  " + p)
    if problems:
        print(f"FAILED: {len(problems)} differences by value")
        return 1
    print("every name, default, range and unit equal")
    return 0


if __name__ == "__main__":
    sys.exit(main())
