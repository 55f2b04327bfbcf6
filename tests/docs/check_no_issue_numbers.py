#!/usr/bin/python3
"""Fails when a source, script, binding, test or doc names an issue number.

Comments and docs say why, not when (docs/contributing.md): a reader of the
tree has no access to the tracker, and a tracker number tells them nothing about
the code in front of them. CHANGELOG.md is the one place for history and is
not checked.

Usage: check_no_issue_numbers.py SOURCE_DIR
       check_no_issue_numbers.py --self-test
"""
import os
import re
import shutil
import sys
import tempfile

# The word, singular or plural, in any case, then an optional "#" and a number.
PATTERN = re.compile(r"\bissues?\s*#?\s*\d+", re.IGNORECASE)
ROOTS = ["src", "scripts", "bindings", "docs", "include", "tests", "examples", "cmake", ".ci"]
TOP_FILES = ["README.md", "CMakeLists.txt", "rover-mdp.pc.in"]
SKIP_DIRS = {"__pycache__", ".git"}
SKIP_SUFFIXES = (".png", ".jpg", ".gz", ".pdf", ".bin", ".pol")


def files_of(source):
    for name in TOP_FILES:
        p = os.path.join(source, name)
        if os.path.isfile(p):
            yield p
    for root in ROOTS:
        top = os.path.join(source, root)
        for d, dirs, names in os.walk(top):
            dirs[:] = sorted(x for x in dirs if x not in SKIP_DIRS)
            for n in sorted(names):
                if n == "CHANGELOG.md" or n.endswith(SKIP_SUFFIXES):
                    continue
                yield os.path.join(d, n)


def check(source):
    found = []
    for path in files_of(source):
        try:
            text = open(path, "rb").read().decode("utf-8")
        except (UnicodeDecodeError, OSError):
            continue  # binary data, not prose
        for number, line in enumerate(text.split("\n"), start=1):
            for m in PATTERN.finditer(line):
                found.append(f"{os.path.relpath(path, source)}:{number}: '{m.group(0)}' in: {line.strip()[:160]}")
    return found


def main(argv):
    if argv == ["--self-test"]:
        return self_test()
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    found = check(argv[0])
    for f in found:
        print(f)
    if found:
        print(f"{len(found)} issue numbers outside CHANGELOG.md: say what the code does and why instead "
              "(the history belongs in CHANGELOG.md)")
        return 1
    print("no issue numbers outside CHANGELOG.md")
    return 0


def self_test():
    """The check must be able to fail: three ways of naming an issue are
    found, in a comment, a script and a doc; CHANGELOG.md and prose about
    issues without a number are not."""
    root = tempfile.mkdtemp(prefix="rover-issue-selftest-")
    word = "iss" + "ue"  # so that this file does not match itself
    try:
        for d in ("src/util", "scripts", "docs"):
            os.makedirs(os.path.join(root, d))
        open(os.path.join(root, "src/util/a.cpp"), "w").write(f"int a;  // see {word} 7\n")
        open(os.path.join(root, "scripts/b.sh"), "w").write(f"# from {word.capitalize()} #14\n")
        open(os.path.join(root, "docs/c.md"), "w").write(f"text\nthe targets of {word}s 9 and 15\nno {word} here\n")
        open(os.path.join(root, "docs/CHANGELOG.md"), "w").write(f"{word} 3\n")
        open(os.path.join(root, "CHANGELOG.md"), "w").write(f"{word} 3\n")
        open(os.path.join(root, "README.md"), "w").write(f"a known {word}, with no number\n")
        found = check(root)
        want = ["src/util/a.cpp:1:", "scripts/b.sh:1:", "docs/c.md:2:"]
        got = [f.split(" ")[0] for f in found]
        if sorted(got) != sorted(want):
            print(f"self-test FAILED: expected {want}, found {found}")
            return 1
        print(f"self-test passed: {len(found)} found, as expected")
        return 0
    finally:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
