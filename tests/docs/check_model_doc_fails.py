"""Shows that check_model_doc.py fails on a hand-edited table of defaults.

Runs the checker on the real docs/model.md (it must pass), then on copies of
it, each with one hand edit of the defaults table (a default, a unit, a range,
an integer range written as real, a row removed, a row added, a row repeated,
two rows swapped): every copy must be refused.

Usage: check_model_doc_fails.py CHECKER LIBRARY MODEL_MD PARAMS_LIST_HPP
"""
import os
import re
import subprocess
import sys
import tempfile


def run(checker, lib, doc, params):
    r = subprocess.run([sys.executable, checker, lib, doc, params], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def table_lines(lines):
    start = next(i for i, l in enumerate(lines) if l.startswith("## Default parameters"))
    return [i for i in range(start, len(lines)) if lines[i].startswith("| `")]


def main():
    checker, lib, doc, params = sys.argv[1:]
    code, out = run(checker, lib, doc, params)
    if code != 0:
        sys.exit(f"the unmodified {doc} must pass:\n{out}")
    lines = open(doc, encoding="utf-8").read().split("\n")
    rows = table_lines(lines)
    first, second = rows[0], rows[1]
    storage = next(i for i in rows if "`storage_capacity`" in lines[i])

    def sub(i, pattern, repl):
        def edit(ls):
            new = re.sub(pattern, repl, ls[i], count=1)
            assert new != ls[i], (pattern, ls[i])
            ls[i] = new
        return edit

    edits = {
        "default changed": sub(first, r"\| 12 \|", "| 12.5 |"),
        "unit changed": sub(first, r"\| h \|", "| min |"),
        "range changed": sub(first, r"\[1, 1000\]", "[1, 100]"),
        "integer range written as real": sub(storage, r"\{0, \.\.\., 64\}", "[0, 64]"),
        "row removed": lambda ls: ls.pop(second),
        "row added": lambda ls: ls.insert(rows[-1] + 1, "| `solar_panel_area` | 1 | 1 | [0, 10] | invented |"),
        "row repeated": lambda ls: ls.insert(second, ls[first]),
        "rows swapped": lambda ls: ls.__setitem__(slice(first, second + 1), [ls[second], ls[first]]),
        "reason emptied": sub(first, r"\| [^|]+ \|$", "|  |"),
    }
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        for what, edit in edits.items():
            copy = list(lines)
            edit(copy)
            path = os.path.join(tmp, "model.md")
            with open(path, "w", encoding="utf-8") as f:
                f.write("\n".join(copy))
            code, out = run(checker, lib, path, params)
            status = "refused" if code == 1 else f"NOT refused (exit {code})"
            print(f"{what}: {status}: {out.strip().splitlines()[0]}")
            if code != 1:
                failures.append(what)
    if failures:
        sys.exit("check_model_doc.py accepted: " + ", ".join(failures))
    print(f"all {len(edits)} hand edits refused")


if __name__ == "__main__":
    main()
