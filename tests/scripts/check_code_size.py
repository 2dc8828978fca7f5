#!/usr/bin/env python3
"""Requirement: no C++ file of source/, include/ or app/ is longer than 600 lines and no
function in them is longer than 80 lines (STYLE.md, habit 13), except the ones listed in
tests/scripts/code_size_exceptions.txt, each with its current length; a listed one may not
grow (the list is a ratchet: it only shrinks) and must still exceed its limit (a split one
leaves the list).

Lengths: a file's lines; a function's lines from the first line of its declaration (the return
type's line in deal.II's layout; a leading template <...> line and comments not counted) to
its closing brace. Functions are the definitions at namespace or class scope (free functions,
member functions defined out of or in their class); a lambda or a local class inside a
function counts as part of it.

Usage: check_code_size.py [SOURCE_DIR] [--exceptions FILE] [--all]
  --all  lists every file and function (longest first), not only the long ones.
Exit status 0 if every length is allowed, 1 otherwise (each violation on its own line). A
listed item that shrank but is still over its limit is a note: record its new length."""
import argparse
import pathlib
import re
import sys

FILE_LIMIT = 600
FUNCTION_LIMIT = 80
FOLDERS = ("source", "include", "app")
SUFFIXES = (".cc", ".h")


def blank_out(text):
    """The text with comments, string and character literals and preprocessor lines replaced
    by spaces (newlines kept, so that offsets and line numbers stay those of the file)."""
    out = list(text)
    i, n = 0, len(text)

    def clear(a, b):
        for k in range(a, b):
            if out[k] != "\n":
                out[k] = " "

    at_line_start = True
    while i < n:
        c = text[i]
        if c == "\n":
            at_line_start = True
            i += 1
            continue
        if at_line_start and c in " \t":
            i += 1
            continue
        if at_line_start and c == "#":
            # A preprocessor line, with its continuation lines.
            j = i
            while j < n and (text[j] != "\n" or text[j - 1] == "\\"):
                j += 1
            clear(i, j)
            i = j
            continue
        at_line_start = False
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            clear(i, j)
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            clear(i, j)
            i = j
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            open_paren = text.find("(", i)
            delimiter = text[i + 2:open_paren]
            j = text.find(")" + delimiter + '"', open_paren)
            j = n if j < 0 else j + len(delimiter) + 2
            clear(i, j)
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum() and text[i - 1] != "u" and text[i - 1] != "L":
                i += 1  # a digit separator (1'000)
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            clear(i, min(j + 1, n))
            i = j + 1
        else:
            i += 1
    return "".join(out)


def matching_brace(code, i):
    """The offset of the brace that closes the one at @p i."""
    depth = 0
    for j in range(i, len(code)):
        if code[j] == "{":
            depth += 1
        elif code[j] == "}":
            depth -= 1
            if depth == 0:
                return j
    return len(code) - 1


def strip_template_prefix(header):
    """The header without leading 'template <...>' clauses, and the offset where the rest
    starts."""
    offset = 0
    while True:
        m = re.match(r"\s*template\s*<", header[offset:])
        if not m:
            break
        j, depth = offset + m.end(), 1
        while j < len(header) and depth > 0:
            depth += {"<": 1, ">": -1}.get(header[j], 0)
            j += 1
        offset = j
    while offset < len(header) and header[offset].isspace():
        offset += 1
    return header[offset:], offset


def top_level(header):
    """The header with everything inside (), [] and <> of templates removed (kept: the
    outermost characters), for the classification."""
    out, depth = [], 0
    for c in header:
        if c in "([":
            if depth == 0:
                out.append(c)
            depth += 1
        elif c in ")]":
            depth -= 1
            if depth == 0:
                out.append(c)
        elif depth == 0:
            out.append(c)
    return "".join(out)


def function_name(header):
    """The (qualified) name of the function that @p header declares, template arguments of
    the qualification dropped: MixtureProblem<dim>::run -> MixtureProblem::run."""
    op = re.search(r"\boperator\b\s*(\(\s*\)|[^\s(]+)", header)
    if op:
        p, suffix = op.start(), "operator" + re.sub(r"\s+", "", op.group(1))
    else:
        depth, p = 0, -1
        for k, c in enumerate(header):
            depth += {"<": 1, ">": -1}.get(c, 0)
            if c == "(" and depth <= 0:
                p = k
                break
        if p < 0:
            return "?"
        suffix = ""
    j = p
    while j > 0 and header[j - 1].isspace():
        j -= 1
    end = j
    if op and not header[:j].endswith("::"):
        return suffix  # a member operator declared in its class: no qualification
    while j > 0:
        c = header[j - 1]
        if c.isalnum() or c in "_~:":
            j -= 1
        elif c == ">":
            depth = 0
            while j > 0:
                j -= 1
                depth += {">": 1, "<": -1}.get(header[j], 0)
                if depth == 0:
                    break
        else:
            break
    name = header[j:end]
    while True:
        stripped = re.sub(r"<[^<>]*>", "", name)
        if stripped == name:
            break
        name = stripped
    return re.sub(r"\s+", "", name) + suffix


def classify(header):
    """What the brace after @p header opens: 'namespace', 'class', 'function' or 'other'."""
    body, _ = strip_template_prefix(header)
    body = re.sub(r"^(\s*(public|private|protected)\s*:)+", "", body).strip()
    if re.match(r"(inline\s+)?namespace\b", body) or re.match(r"extern\b", body):
        return "namespace"
    if re.match(r"(typedef\s+)?(class|struct|union)\b", body) and "(" not in top_level(body):
        return "class"
    if re.match(r"enum\b", body):
        return "other"
    flat = top_level(body)
    if "(" not in flat:
        return "other"  # a brace initializer
    before_paren = flat[:flat.index("(")]
    if "=" in before_paren and "operator" not in before_paren:
        return "other"  # an initializer (a lambda, a braced value)
    return "function"


def functions(path, text):
    """(qualified name, first line, length in lines) of every function defined in @p text."""
    code = blank_out(text)
    line_of = [0] * (len(code) + 1)
    line = 1
    for k, c in enumerate(code):
        line_of[k] = line
        if c == "\n":
            line += 1
    line_of[len(code)] = line
    found = []

    def scan(a, b, scopes):
        """The declarations between offsets a and b, at namespace or class scope; scopes: the
        names of the enclosing classes."""
        header_start = a
        i = a
        while i < b:
            c = code[i]
            if c == ";" or c == "}":
                header_start = i + 1
            elif c == "{":
                header = code[header_start:i]
                kind = classify(header)
                close = matching_brace(code, i)
                if kind == "function" and re.search(r"\)[^)]*:[^:]", top_level(header).replace("::", "  ")):
                    # A constructor's initialiser list: a member initialised with braces,
                    # x{...}, is not the body (which follows ')' or '}' or a qualifier).
                    before = header.rstrip()
                    word = re.search(r"(\w+|>)$", before)
                    if word and word.group(1) not in ("const", "override", "final", "noexcept", "try", "mutable"):
                        i = close + 1
                        continue
                if kind == "namespace":
                    scan(i + 1, close, scopes)
                elif kind == "class":
                    m = re.match(r"(?:typedef\s+)?(?:class|struct|union)\s+(?:alignas\s*\([^)]*\)\s*)?([A-Za-z_]\w*)",
                                 strip_template_prefix(header)[0].strip())
                    scan(i + 1, close, scopes + [m.group(1) if m else "<anonymous>"])
                elif kind == "function":
                    rest, offset = strip_template_prefix(header)
                    access = re.match(r"(\s*(public|private|protected)\s*:)*\s*", rest)
                    start = header_start + offset + access.end()
                    name = "::".join(scopes + [function_name(rest)])
                    first, last = line_of[start], line_of[close]
                    found.append((name, first, last - first + 1))
                i = close
                header_start = close + 1
            elif c == ":" and re.search(r"(public|private|protected)\s*$", code[header_start:i]):
                header_start = i + 1
            i += 1

    scan(0, len(code), [])
    return found


def read_exceptions(path):
    """{key: recorded length} from @p path: 'KEY LENGTH  # why' lines, '#' comments."""
    allowed = {}
    for n, raw in enumerate(path.read_text().splitlines(), 1):
        entry = raw.split("#", 1)[0].strip()
        if not entry:
            continue
        key, _, length = entry.rpartition(" ")
        if not key or not length.isdigit():
            sys.exit(f"{path}:{n}: expected 'FILE LENGTH' or 'FILE:FUNCTION LENGTH', got '{raw}'")
        if key.strip() in allowed:
            sys.exit(f"{path}:{n}: '{key.strip()}' is listed twice")
        allowed[key.strip()] = int(length)
    return allowed


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("root", nargs="?", type=pathlib.Path,
                        default=pathlib.Path(__file__).resolve().parents[2])
    parser.add_argument("--exceptions", type=pathlib.Path)
    parser.add_argument("--all", action="store_true")
    options = parser.parse_args(argv)
    root = options.root
    exceptions_file = options.exceptions or root / "tests" / "scripts" / "code_size_exceptions.txt"
    allowed = read_exceptions(exceptions_file)

    measured = {}  # key -> (kind, length, limit)
    n_files = n_functions = 0
    for folder in FOLDERS:
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in SUFFIXES or not path.is_file():
                continue
            rel = path.relative_to(root).as_posix()
            text = path.read_text(errors="replace")
            n_files += 1
            measured[rel] = ("file", len(text.splitlines()), FILE_LIMIT)
            seen = {}
            for name, first, length in functions(rel, text):
                n_functions += 1
                seen[name] = seen.get(name, 0) + 1
                key = f"{rel}:{name}" + (f"#{seen[name]}" if seen[name] > 1 else "")
                measured[key] = ("function", length, FUNCTION_LIMIT)

    errors, notes, rows = [], [], []
    for key, (kind, length, limit) in measured.items():
        over = length > limit
        if key in allowed:
            if length > allowed[key]:
                status = "GREW"
                errors.append(f"{key}: {length} lines, more than the {allowed[key]} recorded in "
                              f"{exceptions_file.name} (the list only shrinks: split it, do not grow it)")
            elif not over:
                status = "FIXED"
                errors.append(f"{key}: {length} lines, within the limit of {limit} now: remove it "
                              f"from {exceptions_file.name}")
            elif length < allowed[key]:
                status = "shrank"
                notes.append(f"{key}: {length} lines, fewer than the {allowed[key]} recorded in "
                             f"{exceptions_file.name}: record {length} (the ratchet follows it down)")
            else:
                status = "listed"
        elif over:
            status = "OVER"
            errors.append(f"{key}: {length} lines, over the {kind} limit of {limit} (split it along "
                          f"its seams, STYLE.md habit 13; an exception goes into {exceptions_file.name} "
                          f"with the reason)")
        else:
            status = "ok"
        if over or key in allowed or options.all:
            rows.append((kind, length, limit, status, key))
    for key in allowed:
        if key not in measured:
            errors.append(f"{key}: listed in {exceptions_file.name} but not found (renamed or "
                          f"removed: update the list)")
            rows.append(("?", 0, 0, "MISSING", key))

    rows.sort(key=lambda r: (r[0] != "file", -r[1], r[4]))
    print(f"code size: {n_files} files, {n_functions} functions in {', '.join(FOLDERS)}; "
          f"limits {FILE_LIMIT} lines per file, {FUNCTION_LIMIT} per function")
    print(f"{'kind':<9}{'lines':>6}{'limit':>6}  {'status':<8}where")
    for kind, length, limit, status, key in rows:
        print(f"{kind:<9}{length:>6}{limit:>6}  {status:<8}{key}")
    for n in notes:
        print("note: " + n)
    if errors:
        print(f"\ncode size: {len(errors)} problem(s):")
        for e in errors:
            print("  " + e)
        return 1
    print(f"\ncode size: every file within {FILE_LIMIT} lines and every function within "
          f"{FUNCTION_LIMIT}, but the {len(allowed)} listed exceptions (none grew)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
