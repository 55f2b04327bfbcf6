#!/usr/bin/python3
"""Checks that docs/cli.md and `rover-mdp ... --help` agree.

For the top level and every leaf subcommand: every option that --help lists
appears in the option table of that subcommand's section of docs/cli.md, and
every option of that table appears in --help. Every subcommand has a section
and every section is a subcommand (calibrate may be absent from the binary:
it exists only when built with calibrate.cpp).

Usage: check_docs.py ROVER_MDP_BINARY DOCS_CLI_MD
"""
import re
import subprocess
import sys

OPTIONAL_SUBCOMMANDS = {"calibrate"}


def help_text(binary, words):
    r = subprocess.run([binary, *words, "--help"], capture_output=True, text=True)
    if r.returncode != 0 or r.stderr:
        raise SystemExit(f"'{' '.join(['rover-mdp', *words, '--help'])}' failed: rc {r.returncode}, stderr {r.stderr!r}")
    return r.stdout


def sections_of(text, title):
    """Lines of the block after a 'Title:' line, up to the next blank line."""
    lines, inside = [], False
    for line in text.splitlines():
        if line.strip() == title + ":":
            inside = True
            continue
        if inside:
            if not line.strip():
                break
            lines.append(line)
    return lines


def help_options(text):
    opts = set()
    for line in sections_of(text, "Options"):
        if not line.startswith("  -"):
            continue
        first = line.split()[0]
        for name in first.split(","):
            if name.startswith("--"):
                opts.add(name)
    return opts


def help_subcommands(text):
    return [line.split()[0] for line in sections_of(text, "Subcommands") if line.startswith("  ")]


def leaves(binary, words=()):
    subs = help_subcommands(help_text(binary, list(words)))
    if not subs:
        return [tuple(words)]
    out = []
    for s in subs:
        out.extend(leaves(binary, (*words, s)))
    return out


def doc_sections(path):
    sections, current = {}, None
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = re.match(r"^## `rover-mdp(.*)`\s*$", line)
            if m:
                current = tuple(m.group(1).split())
                sections[current] = set()
                continue
            if line.startswith("## "):
                current = None
                continue
            if current is not None and line.startswith("| `-"):
                cell = line.split("|")[1]
                sections[current].update(re.findall(r"--[a-z0-9][a-z0-9-]*", cell))
    return sections


def every_subcommand_options(path):
    """Options documented once, under "Common options", as those every subcommand has."""
    opts, inside = set(), False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("#"):
                inside = line.strip() == "### Common options"
                continue
            if inside and line.startswith("* ") and "every subcommand has" in line:
                opts.update(re.findall(r"`(--[a-z0-9][a-z0-9-]*)`", line.split("—")[0]))
    return opts


def main():
    binary, doc = sys.argv[1], sys.argv[2]
    docs = doc_sections(doc)
    every = every_subcommand_options(doc)
    if not every:
        print(f"FAIL: {doc}: no 'every subcommand has' bullet under '### Common options'")
        return 1
    problems = []
    commands = [()] + leaves(binary)
    for words in commands:
        name = " ".join(["rover-mdp", *words])
        opts = help_options(help_text(binary, list(words)))
        if words:
            for o in sorted(every - opts):
                problems.append(f"{name}: --help lacks {o}, which the docs say every subcommand has")
            opts -= every
        if words not in docs:
            problems.append(f"{name}: no section '## `{name}`' in {doc}")
            continue
        for o in sorted(opts - docs[words]):
            problems.append(f"{name}: --help lists {o}, the docs' section does not")
        for o in sorted(docs[words] - opts):
            problems.append(f"{name}: the docs' section lists {o}, --help does not")
    for words in docs:
        if words not in commands and not (words and words[0] in OPTIONAL_SUBCOMMANDS):
            problems.append(f"{doc}: section 'rover-mdp {' '.join(words)}' is not a subcommand of the binary")
    for p in problems:
        print("FAIL:", p)
    print(f"checked {len(commands)} commands against {doc}: {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
