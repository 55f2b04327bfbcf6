#!/usr/bin/python3
"""The manual pages (docs/man/*.1.scd, made by scdoc at build time).

Every subcommand of rover-mdp has a page written for it (a source in
docs/man, not the fallback made from --help); each page has the sections of a
manual page, names every option its command's --help lists, reads without a
troff warning (`man --warnings`) and fits 80 columns.

Usage: test_man_pages.py ROVER_MDP MAN_DIR DOCS_MAN_DIR [ROVER_MDP_SWEEP_MPI MPI_MAN_DIR]
"""
import os
import re
import subprocess
import sys

SECTIONS = ["NAME", "SYNOPSIS", "DESCRIPTION", "OPTIONS", "EXIT STATUS", "FILES", "EXAMPLES", "SEE ALSO"]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)
    return cond


# The help reader of the pages' generator, so that the test reads --help as
# the pages were made from it.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "man"))
from man_pages import block, help_text  # noqa: E402


def subcommands(binary, words):
    return [l.split()[0] for l in block(help_text(binary, words), "Subcommands") if l.startswith("  ")]


def options(binary, words):
    out = set()
    for line in block(help_text(binary, words), "Options"):
        if line.startswith("  -"):
            out.update(n for n in line.split()[0].split(",") if n.startswith("--"))
    return out


def leaves(binary, words):
    subs = subcommands(binary, words)
    if not subs:
        return [words]
    return [leaf for s in subs for leaf in leaves(binary, words + [s])]


def check_page(path, binary, command_words):
    name = os.path.basename(path)
    env = dict(os.environ, MANWIDTH="80", LC_ALL="C.UTF-8")
    r = subprocess.run(["man", "--warnings", "-l", path], capture_output=True, text=True, env=env)
    check(r.returncode == 0, f"{name}: man failed ({r.returncode}): {r.stderr!r}")
    check(r.stderr == "", f"{name}: man --warnings printed: {r.stderr.strip()!r}")
    text = r.stdout
    heads = [l for l in text.splitlines() if re.match(r"^[A-Z][A-Z ]+$", l)]
    for s in SECTIONS:
        check(s in heads, f"{name}: no section {s} (has {heads})")
    order = [h for h in heads if h in SECTIONS]
    check(order == SECTIONS, f"{name}: sections out of order: {order}")
    long_lines = [l for l in text.splitlines() if len(l) > 80]
    check(not long_lines, f"{name}: lines over 80 columns: {long_lines[:3]!r}")
    body = text.split("\nOPTIONS\n", 1)[-1]
    for words in leaves(binary, command_words):
        for opt in options(binary, words):
            check(re.search(r"(^|[\s,])" + re.escape(opt) + r"\b", body, re.M),
                  f"{name}: option {opt} of '{' '.join(words)}' is not in its OPTIONS")


def main():
    binary, man_dir, src_dir = sys.argv[1:4]
    pages = [("rover-mdp", [])] + [(f"rover-mdp-{s}", [s]) for s in subcommands(binary, [])]
    for page, words in pages:
        check(os.path.exists(os.path.join(src_dir, page + ".1.scd")),
              f"{page}: no docs/man/{page}.1.scd (the page is only the fallback made from --help)")
        path = os.path.join(man_dir, page + ".1.gz")
        if check(os.path.exists(path), f"no page {path}"):
            # The overview page lists the top-level options only.
            check_page(path, binary, words) if words else check_top(path, binary)
    if len(sys.argv) > 5:
        mpi, mpi_dir = sys.argv[4:6]
        check_page(os.path.join(mpi_dir, "rover-mdp-sweep-mpi.1.gz"), mpi, [])
    print(f"{len(pages)} pages of rover-mdp checked: {len(failures)} failure(s)")
    return 1 if failures else 0


def check_top(path, binary):
    env = dict(os.environ, MANWIDTH="80", LC_ALL="C.UTF-8")
    r = subprocess.run(["man", "--warnings", "-l", path], capture_output=True, text=True, env=env)
    check(r.stderr == "", f"rover-mdp.1: man --warnings printed: {r.stderr.strip()!r}")
    heads = [l for l in r.stdout.splitlines() if re.match(r"^[A-Z][A-Z ]+$", l)]
    check([h for h in heads if h in SECTIONS] == SECTIONS, f"rover-mdp.1: sections {heads}")
    check(not [l for l in r.stdout.splitlines() if len(l) > 80], "rover-mdp.1: lines over 80 columns")
    for s in subcommands(binary, []):
        check(f"rover-mdp-{s}(1)" in re.sub(r"-\n\s+", "-", r.stdout),
              f"rover-mdp.1: SEE ALSO lacks rover-mdp-{s}(1)")


if __name__ == "__main__":
    sys.exit(main())
