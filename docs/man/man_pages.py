#!/usr/bin/python3
"""Builds the manual pages of rover-mdp and rover-mdp-sweep-mpi.

One source per page, docs/man/<page>.1.scd, written as a manual page in
scdoc's markup (NAME, SYNOPSIS, DESCRIPTION, OPTIONS, EXIT STATUS, FILES,
EXAMPLES, SEE ALSO). Its OPTIONS come from the program itself, so that they
cannot drift from it: a line "@OPTIONS words...@" is replaced by the options
that `<program> words... --help` lists, as scdoc definitions. "@VERSION@"
and "@DOCDIR@" are the release and the installed documentation. scdoc turns
each page into roff, written gzip -9n (no name or time stamp) to OUTDIR.

A subcommand without a source still gets a page, made from its --help, so
that the build never lacks one; tests/cli/test_man_pages.py fails on it, as
every subcommand is to have its own written page.

Usage: man_pages.py --program BIN [--name NAME] --src DIR --out DIR
                    --scdoc SCDOC --version V --docdir DIR
"""
import argparse
import gzip
import os
import re
import subprocess
import sys


def help_text(program, words):
    r = subprocess.run([program, *words, "--help"], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"man_pages.py: '{program} {' '.join(words)} --help' failed ({r.returncode}): {r.stderr}")
    return r.stdout


def block(text, title):
    """The lines of a help text's 'Title:' block, up to the next blank line."""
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


def subcommands(text):
    return [(l.split()[0], l.split(None, 1)[1].strip() if len(l.split(None, 1)) > 1 else "")
            for l in block(text, "Subcommands") if l.startswith("  ")]


def escape(text):
    """Plain text for scdoc: its markup characters taken literally."""
    return re.sub(r"([\\*_`])", r"\\\1", text)


def entries(lines):
    """(names, value, notes, description) of each option of a help block.

    CLI11 writes "NAMES [VALUE] [REQUIRED] [Excludes: OPTS] [Needs: OPTS]", then
    the description after two spaces or, for a long head, on the next lines;
    a head one column short of the description's column is followed by a
    single space, so the head is read word by word."""
    items = []
    for line in lines:
        if re.match(r"^  \S", line):
            items.append(line.strip())
        elif items and line.strip():
            items[-1] += "  " + line.strip()
    out = []
    for item in items:
        head, _, desc = item.partition("  ")
        words = head.split()
        names = words.pop(0)
        value = ""
        if words and re.fullmatch(r"[A-Z][A-Z_]*|[a-z]+", words[0]) and words[0] != "REQUIRED":
            value = words.pop(0)
        notes = []
        while words:
            w = words.pop(0)
            if w == "REQUIRED":
                notes.insert(0, "Required.")
            elif w in ("Excludes:", "Needs:"):
                opts = []
                while words and words[0].startswith("-"):
                    opts.append(words.pop(0))
                notes.append(("Not with " if w == "Excludes:" else "Needs ") + ", ".join(opts) + ".")
            else:
                words.insert(0, w)
                break
        desc = " ".join(words + desc.split())
        out.append((names, value, notes, desc))
    return out


def definition(names, value, notes, desc, positional=False):
    """One option as a scdoc definition: the names in bold, the value's name underlined, then its rules."""
    if positional:
        head = "_" + escape(names) + "_"
    else:
        head = ", ".join("*" + escape(n) + "*" for n in names.split(","))
        if value:
            head += " _" + escape(value) + "_"
    body = escape(desc.rstrip(".") + ".") if desc else ""
    if notes:
        body = (body + " " + escape(" ".join(notes))).strip()
    return f"{head}\n\t{body}\n"


def options_section(program, words):
    text = help_text(program, words)
    parts = []
    for names, value, notes, desc in entries(block(text, "Positionals")):
        parts.append(definition(names, "", notes, desc, positional=True))
    for names, value, notes, desc in entries(block(text, "Options")):
        parts.append(definition(names, value, notes, desc))
    return "\n".join(parts).rstrip("\n")


def expand(source, program, version, docdir):
    def options(m):
        return options_section(program, m.group(1).split())
    text = re.sub(r"^@OPTIONS ?([a-z0-9 -]*)@$", options, source, flags=re.M)
    return text.replace("@VERSION@", version).replace("@DOCDIR@", escape(docdir))


def fallback(name, program, words, summary, version):
    """The page of a subcommand that has no source: its --help, in the sections of a page."""
    cmd = " ".join([name, *words])
    return (f"{name}-{'-'.join(words)}(1) \"rover-mdp {version}\"\n\n"
            f"# NAME\n\n{name}-{'-'.join(words)} - {escape(summary)}\n\n"
            f"# SYNOPSIS\n\n*{cmd}* [_OPTIONS_]\n\n"
            f"# DESCRIPTION\n\n{escape(summary)}.\n\n"
            f"# OPTIONS\n\n@OPTIONS {' '.join(words)}@\n\n"
            f"# EXIT STATUS\n\n0 on success, 1 on a runtime or input error, 2 on a usage error.\n\n"
            f"# FILES\n\nNone of its own.\n\n"
            f"# EXAMPLES\n\n*{cmd} --help*\n\n"
            f"# SEE ALSO\n\n*{name}*(1)\n")


def write_page(scdoc, text, out_path):
    r = subprocess.run([scdoc], input=text, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"man_pages.py: scdoc refused {out_path}: {r.stderr}")
    # Ragged right and no hyphenation: option names and file names stay
    # whole, and no line has to be stretched (troff's "cannot adjust line").
    roff = re.sub(r"^(\.TH .*)$", r"\1\n.nh\n.ad l", r.stdout, count=1, flags=re.M)
    # A long list without spaces ("mc,mc-every,q,...") may break after a comma.
    roff = "\n".join(line if line.startswith(".") else re.sub(r",(?=\S)", r",\\:", line) for line in roff.split("\n"))
    # gzip -9n: no name or time stamp inside, as Debian wants.
    with open(out_path, "wb") as raw:
        with gzip.GzipFile(filename="", mode="wb", compresslevel=9, fileobj=raw, mtime=0) as z:
            z.write(roff.encode("utf-8"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--program", required=True)
    ap.add_argument("--name", default="rover-mdp")
    ap.add_argument("--src", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--scdoc", required=True)
    ap.add_argument("--version", required=True)
    ap.add_argument("--docdir", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)

    pages = [((), None)]
    if a.name == "rover-mdp":
        pages += [((sub,), summary) for sub, summary in subcommands(help_text(a.program, []))]
    for words, summary in pages:
        page = "-".join([a.name, *words])
        src = os.path.join(a.src, page + ".1.scd")
        if os.path.exists(src):
            with open(src, encoding="utf-8") as f:
                text = f.read()
        else:
            text = fallback(a.name, a.program, list(words), summary or a.name, a.version)
        write_page(a.scdoc, expand(text, a.program, a.version, a.docdir), os.path.join(a.out, page + ".1.gz"))


if __name__ == "__main__":
    main()
