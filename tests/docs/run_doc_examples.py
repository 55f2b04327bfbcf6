#!/usr/bin/python3
"""Runs every fenced example of README.md and docs/*.md marked runnable.

A fence is runnable when the line right before its opening line is the HTML
comment `<!-- runnable -->` (docs/contributing.md). Its info string names the
language: sh, bash or shell (run by bash with -e and -o pipefail), python
(/usr/bin/python3) or lua (luajit). A marker on another language, or a
marker that no fence follows, is an error: the example would silently not
run.

Each example runs as a user of a built tree would type it, in a scratch
directory of its own that links the source tree's top-level entries (so
`bindings/python`, `tests/lua/...` resolve) with `build` linking the build
tree under test, so that the files an example writes stay there. The
environment is that of docs/python.md and docs/lua.md: rover-mdp on PATH,
PYTHONPATH at bindings/python, ROVER_MDP_LIBRARY at the shared library,
LUA_PATH at bindings/lua.

Usage: run_doc_examples.py --source SRC --build BUILD --cli-dir DIR --library FILE
                           [--timeout S] [--list] [FILE.md ...]
       run_doc_examples.py --self-test
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

MARKER = "<!-- runnable -->"
FENCE = re.compile(r"^(\s*)(`{3,}|~{3,})\s*([^\s`]*)")
RUNNERS = {
    "sh": ["bash", "-e", "-o", "pipefail"],
    "bash": ["bash", "-e", "-o", "pipefail"],
    "shell": ["bash", "-e", "-o", "pipefail"],
    "python": ["/usr/bin/python3"],
    "lua": ["luajit"],
}


def default_files(source):
    docs = os.path.join(source, "docs")
    names = sorted(n for n in os.listdir(docs) if n.endswith(".md"))
    return [os.path.join(source, "README.md")] + [os.path.join(docs, n) for n in names]


def extract(path, shown):
    """Returns (examples, errors): examples as (line, language, code); errors
    name the file as `shown`."""
    lines = open(path, encoding="utf-8").read().split("\n")
    examples, errors = [], []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            if lines[i].strip() == MARKER:
                nxt = lines[i + 1] if i + 1 < len(lines) else ""
                if not FENCE.match(nxt):
                    errors.append(f"{shown}:{i + 1}: '{MARKER}' is not followed by a fence on the next line")
            i += 1
            continue
        indent, fence, lang = m.group(1), m.group(2), m.group(3).lower()
        j = i + 1
        while j < len(lines) and not lines[j].strip().startswith(fence):
            j += 1
        body = [line[len(indent):] if line.startswith(indent) else line.lstrip() for line in lines[i + 1:j]]
        if i > 0 and lines[i - 1].strip() == MARKER:
            if lang not in RUNNERS:
                errors.append(f"{shown}:{i + 1}: a runnable example in '{lang or '(no language)'}', "
                              f"which has no runner (use one of {', '.join(sorted(RUNNERS))})")
            else:
                examples.append((i + 1, lang, "\n".join(body) + "\n"))
        i = j + 1
    return examples, errors


def scratch_dir(source, build):
    d = tempfile.mkdtemp(prefix="rover-doc-example-")
    for name in os.listdir(source):
        if name in ("build", ".git") or name.startswith("build-"):
            continue
        os.symlink(os.path.join(source, name), os.path.join(d, name))
    os.symlink(os.path.abspath(build), os.path.join(d, "build"))
    return d


def environment(source, cli_dir, library):
    env = dict(os.environ)
    env["PATH"] = os.path.abspath(cli_dir) + os.pathsep + env.get("PATH", "/usr/bin:/bin")
    env["PYTHONPATH"] = os.path.join(source, "bindings", "python")
    env["ROVER_MDP_LIBRARY"] = os.path.abspath(library)
    env["LUA_PATH"] = os.path.join(source, "bindings", "lua", "?.lua") + ";;"
    env.pop("PYTHONHOME", None)
    return env


def run_one(where, lang, code, source, build, env, timeout):
    d = scratch_dir(source, build)
    try:
        start = time.monotonic()
        try:
            r = subprocess.run(RUNNERS[lang], input=code, cwd=d, env=env, capture_output=True, text=True,
                               timeout=timeout)
            rc, out = r.returncode, r.stdout + r.stderr
        except subprocess.TimeoutExpired as e:
            rc = None
            out = (e.stdout or b"").decode(errors="replace") if isinstance(e.stdout, bytes) else (e.stdout or "")
        except FileNotFoundError as e:
            rc, out = 127, f"{RUNNERS[lang][0]}: {e}"
        seconds = time.monotonic() - start
    finally:
        shutil.rmtree(d, ignore_errors=True)
    if rc == 0:
        print(f"ok - {where} ({lang}, {seconds:.1f} s)")
        return True
    why = f"timed out after {timeout} s" if rc is None else f"exit status {rc}"
    print(f"FAIL - {where} ({lang}): {why}\n--- the example:\n{code}--- its output (last 40 lines):")
    print("\n".join(out.rstrip("\n").split("\n")[-40:]))
    return False


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--source")
    ap.add_argument("--build")
    ap.add_argument("--cli-dir")
    ap.add_argument("--library")
    ap.add_argument("--timeout", type=float, default=600.0)
    ap.add_argument("--list", action="store_true", help="list the runnable examples, run nothing")
    ap.add_argument("--self-test", action="store_true")
    ap.add_argument("files", nargs="*")
    a = ap.parse_args(argv)
    if a.self_test:
        return self_test()
    if not a.source or (not a.list and not (a.build and a.cli_dir and a.library)):
        ap.error("--source, and to run --build, --cli-dir and --library, are required")
    source = os.path.abspath(a.source)
    files = [os.path.abspath(f) for f in a.files] or default_files(source)
    examples, errors = [], []
    for f in files:
        shown = os.path.relpath(f, source)
        ex, err = extract(f, shown)
        examples += [(f"{shown}:{line}", lang, code) for line, lang, code in ex]
        errors += err
    for e in errors:
        print(f"FAIL - {e}")
    if a.list:
        for where, lang, _ in examples:
            print(f"{where} ({lang})")
        return 1 if errors else 0
    env = environment(source, a.cli_dir, a.library)
    failed = len(errors)
    for where, lang, code in examples:
        if not run_one(where, lang, code, source, a.build, env, a.timeout):
            failed += 1
    print(f"{len(examples)} runnable examples, {failed} failed" + (f" ({len(errors)} marker errors)" if errors else ""))
    if not examples and not errors:
        print("FAIL - no example is marked runnable: the marker or the extraction is broken")
        return 1
    return 1 if failed else 0


def self_test():
    """The check must be able to fail: a broken example, a marker on a
    language without a runner and a dangling marker are each reported, an
    unmarked broken example is not run, and a good one passes."""
    root = tempfile.mkdtemp(prefix="rover-doc-selftest-")
    try:
        os.makedirs(os.path.join(root, "docs"))
        os.makedirs(os.path.join(root, "build"))
        open(os.path.join(root, "README.md"), "w").write(
            "# t\n\n" + MARKER + "\n```sh\ntest \"$(echo ok)\" = ok\necho written > out.txt\n```\n\n"
            "```sh\nexit 3\n```\n\n" + MARKER + "\n```python\nimport sys\nsys.exit(0)\n```\n")
        open(os.path.join(root, "docs", "a.md"), "w").write(
            "# a\n\n" + MARKER + "\n```sh\nfalse\necho never\n```\n\n" + MARKER + "\n```c\nint x;\n```\n\n"
            + MARKER + "\n\nno fence here\n\n" + MARKER + "\n  ```python\n  raise SystemExit(4)\n  ```\n")
        cli = os.path.join(root, "build")
        args = ["--source", root, "--build", os.path.join(root, "build"), "--cli-dir", cli,
                "--library", os.path.join(root, "build", "lib.so"), "--timeout", "60"]
        r = subprocess.run([sys.executable, os.path.abspath(__file__), *args], capture_output=True, text=True)
        out = r.stdout
        expect = [
            (r.returncode == 1, f"exit status 1, got {r.returncode}"),
            ("ok - README.md:4 (sh" in out, "the good shell example passes"),
            ("ok - README.md:14 (python" in out, "the good Python example passes"),
            ("FAIL - docs/a.md:4 (sh): exit status 1" in out, "a failing shell line fails its example (bash -e)"),
            ("docs/a.md:10: a runnable example in 'c'" in out, "a marker on C is reported"),
            ("docs/a.md:14: '" + MARKER + "' is not followed by a fence" in out, "a dangling marker is reported"),
            ("FAIL - docs/a.md:19 (python): exit status 4" in out, "an indented Python example runs and fails"),
            ("exit 3" not in out and "README.md:9" not in out, "the unmarked example is not run"),
            ("4 runnable examples, 4 failed (2 marker errors)" in out,
             "four examples found, two failed plus two marker errors"),
            (not os.path.exists(os.path.join(root, "out.txt")), "an example's files stay in its scratch directory"),
        ]
        bad = [what for ok, what in expect if not ok]
        if bad:
            print("self-test FAILED:\n  " + "\n  ".join(bad) + "\n--- output:\n" + out + r.stderr)
            return 1
        print(f"self-test passed ({len(expect)} checks)")
        return 0
    finally:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
