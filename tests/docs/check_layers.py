"""Checks the include rules that docs/architecture.md states.

The page's "Include rules" table says, for every folder of src/, which other
folders its files may include from (`#include "folder/file.hpp"`). This
script reads that table and every #include of src/, and fails on:

- an include of a folder that the including folder's row does not allow;
- a folder of src/ that has no row (a new layer must be placed in the map);
- a row for a folder that does not exist (the map must stay true);
- a client (src/cli, tests/c, examples/c, the fuzzers' C harnesses) that
  includes anything of src/ instead of the public headers <rover-mdp/...>.

Usage: check_layers.py SOURCE_DIR [ARCHITECTURE_MD]
       check_layers.py --self-test SOURCE_DIR   (the checker must catch edits of the table)
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def read_rules(md_path):
    text = open(md_path, encoding="utf-8").read()
    parts = text.split("## Include rules", 1)
    if len(parts) != 2:
        sys.exit(f"{md_path}: no '## Include rules' section")
    rules = {}
    for line in parts[1].splitlines():
        if line.startswith("## "):
            break
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 2 or not cells[0].startswith("`src/"):
            continue
        folder = cells[0].strip("`").rstrip("/")[len("src/"):]
        # Entries are folders (`src/x/`) or single files (`src/x/file.hpp`).
        allowed = set(e.rstrip("/") for e in re.findall(r"`src/([a-z_-]+/?[A-Za-z0-9_.-]*)`", cells[1]))
        if folder in rules:
            sys.exit(f"{md_path}: src/{folder}/ has two rows in 'Include rules'")
        rules[folder] = allowed
    if not rules:
        sys.exit(f"{md_path}: the 'Include rules' table has no rows")
    return rules


def resolve(src, dirpath, inc, folders):
    """The included file as "folder/file" of src/, or None when it is not in src/."""
    if inc.startswith("rover-mdp/"):
        return None
    here = os.path.normpath(os.path.join(dirpath, inc))
    if os.path.exists(here):
        rel = os.path.relpath(here, src)
        return None if rel.startswith("..") else rel
    as_src = os.path.join(src, inc)
    if os.path.exists(as_src):
        return os.path.normpath(inc)
    # A bare name found through an include directory ("sweep.hpp").
    for f in folders:
        if os.path.exists(os.path.join(src, f, inc)):
            return f"{f}/{inc}"
    return None


def includes(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        return INCLUDE.findall(f.read())


def self_test(root):
    """Each edit of the table must be caught: a folder's row dropped, a
    needed layer taken out of a row, a row for a folder that does not exist."""
    import contextlib
    import io
    import tempfile
    text = open(os.path.join(root, "docs", "architecture.md"), encoding="utf-8").read()
    edits = {
        "row dropped": lambda t: re.sub(r"\n\| `src/sim/` \|[^\n]*", "", t),
        "layer taken out": lambda t: t.replace("| `src/eval/` | `src/policy/`, ", "| `src/eval/` | "),
        "file entry taken out": lambda t: t.replace(", `src/util/escape.hpp`", ""),
        "row for no folder": lambda t: t.replace("| `src/util/` | (nothing) |", "| `src/util/` | (nothing) |\n| `src/nowhere/` | (nothing) |"),
    }
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        for name, edit in edits.items():
            changed = edit(text)
            if changed == text:
                print(f"self-test: the edit '{name}' did not apply to the page")
                failures += 1
                continue
            md = os.path.join(tmp, "architecture.md")
            open(md, "w", encoding="utf-8").write(changed)
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                rc = check(root, md)
            if rc == 0:
                print(f"self-test: the edit '{name}' was not caught")
                failures += 1
            else:
                print(f"self-test: '{name}' caught: " + out.getvalue().splitlines()[0])
    print(f"{len(edits) - failures} passed, {failures} failed")
    return 1 if failures else 0


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--self-test":
        return self_test(sys.argv[2])
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    root = sys.argv[1]
    md = sys.argv[2] if len(sys.argv) == 3 else os.path.join(root, "docs", "architecture.md")
    return check(root, md)


def check(root, md):
    rules = read_rules(md)
    src = os.path.join(root, "src")
    problems = []
    folders = sorted(d for d in os.listdir(src) if os.path.isdir(os.path.join(src, d)))
    for d in folders:
        if d not in rules:
            problems.append(f"src/{d}/ is not in the 'Include rules' table of {md}")
    for d in rules:
        if d not in folders:
            problems.append(f"the 'Include rules' table names src/{d}/, which does not exist")
    checked = 0
    for d in folders:
        if d not in rules:
            continue
        allowed = rules[d] | {d}
        for dirpath, _, files in os.walk(os.path.join(src, d)):
            for name in sorted(files):
                if not name.endswith((".cpp", ".hpp", ".h", ".c")):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, root)
                for inc in includes(path):
                    checked += 1
                    target = resolve(src, dirpath, inc, folders)
                    if target is None:
                        continue  # the public headers (rover-mdp/...) or a file outside src/
                    top, _, rest = target.partition("/")
                    if top in allowed or target in allowed:
                        continue
                    shown = ", ".join(f"src/{a}" for a in sorted(rules[d])) or "nothing else"
                    problems.append(f"{rel}: includes \"{inc}\" (src/{target}), but src/{d}/ may include only {shown}")
    # Clients of the public C API: nothing of src/ at all.
    for client in ("tests/c", "examples/c", "tests/consumer", "tests/python", "tests/fuzz"):
        base = os.path.join(root, client)
        if not os.path.isdir(base):
            continue
        for dirpath, _, files in os.walk(base):
            for name in sorted(files):
                if not name.endswith((".c", ".h")):
                    continue
                path = os.path.join(dirpath, name)
                for inc in includes(path):
                    checked += 1
                    if resolve(os.path.join(root, "src"), dirpath, inc, folders) is not None:
                        problems.append(f"{os.path.relpath(path, root)}: includes \"{inc}\" of src/; "
                                        "a client uses <rover-mdp/...> only")
    for p in problems:
        print("LAYER:", p)
    print(f"check_layers: {checked} includes in {len(folders)} folders checked, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
