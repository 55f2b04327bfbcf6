#!/usr/bin/python3
"""The progress layer of rover-mdp (docs/cli.md, "Common options").

On a pseudo-terminal (Python's pty) the long commands show a progress line
with the time elapsed and an estimate of the time left, rewritten in place;
--quiet shows none there; without a terminal nothing is shown unless
--progress asks for it, and then as plain lines. A learn stopped by SIGINT
names --checkpoint-every in the command that continues it.

Usage: test_progress_cli.py ROVER_MDP_BINARY WORKDIR
"""
import json
import os
import pty
import re
import shutil
import signal
import subprocess
import sys
import time

BIN = os.path.abspath(sys.argv[1])
WORK = os.path.abspath(sys.argv[2])
os.makedirs(WORK, exist_ok=True)
failures = []

# "label: [D / T unit ](P%), m:ss elapsed, ETA m:ss"
LINE = re.compile(r"(?:\d+ / \d+ [a-z]+ \()?\d+%\)?, \d+:\d\d elapsed, ETA (\d+:\d\d|--:--)")


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)
    return cond


def on_pty(args, timeout=300):
    """Runs the command with a pseudo-terminal as stdin, stdout and stderr; returns (status, output)."""
    pid, fd = pty.fork()
    if pid == 0:
        os.chdir(WORK)
        os.execv(BIN, [BIN, *args])
    out = b""
    deadline = time.time() + timeout
    while time.time() < deadline:
        try:
            chunk = os.read(fd, 65536)
        except OSError:  # EIO: the child closed the terminal
            break
        if not chunk:
            break
        out += chunk
    _, status = os.waitpid(pid, 0)
    os.close(fd)
    return os.waitstatus_to_exitcode(status), out.decode("utf-8", "replace")


def progress_lines(text):
    """The progress lines written in place: each starts with carriage return and erase-line."""
    return [seg for seg in text.split("\r\x1b[K") if LINE.search(seg)]


def shows_progress(args, label):
    name = "rover-mdp " + " ".join(args)
    code, out = on_pty(args)
    check(code == 0, f"{name} on a terminal: exit {code}: {out[-500:]!r}")
    lines = [l for l in progress_lines(out) if l.startswith(label)]
    check(lines, f"{name}: no progress line '{label}: ... elapsed, ETA ...' on the terminal: {out[:800]!r}")
    # The line is erased before the results: the output's first line is clean.
    rest = out.split("\r\x1b[K")[-1]
    check(not LINE.search(rest), f"{name}: a progress line is left before the output: {rest[:300]!r}")
    return lines


# learn: episodes with a count and an estimate; the estimate becomes a time once there is a pace.
lines = shows_progress(["learn", "--episodes", "300000", "--out", "l.json"], "learning")
check(any(re.search(r"\d+ / 300000 episodes \(\d+%\), \d+:\d\d elapsed, ETA \d+:\d\d", l) for l in lines),
      f"learn: no line with episodes and an ETA: {lines[:3]!r}")
check(any("recent mean return" in l for l in lines), f"learn: the line shows the recent mean return: {lines[:3]!r}")

# evaluate: the episodes of one evaluation, reported a block at a time by the library.
lines = shows_progress(["evaluate", "--threshold", "3", "--episodes", "2000000"], "evaluating threshold:3")
check(any(re.search(r"\d+ / 2000000 episodes", l) for l in lines), f"evaluate: no episode count: {lines[:3]!r}")
# thresholds: the ten evaluations; solve: the share of the time slices.
shows_progress(["thresholds", "--episodes", "20000"], "evaluating the thresholds")
shows_progress(["solve", "--actions", "macro", "--time-step", "0.1", "--battery-step", "0.5", "--episodes", "1000"],
               "solving")
# experiment learners: the episodes of all learning runs on one line.
shows_progress(["experiment", "learners", "--learners", "mc,q", "--actions", "macro", "--seeds", "2",
                "--episodes", "20000", "--eval-episodes", "200", "--final-episodes", "200"], "experiment")

# sweep: cells done of the total.
spec = os.path.join(WORK, "sweep.json")
with open(spec, "w") as f:
    json.dump({"format": "rover-mdp/sweep", "version": 1, "episodes": 2000, "seeds": [1, 2],
               "policies": ["threshold:3", "threshold:5"], "params": {"day_length": [4, 8, 12]}}, f)
shutil.rmtree(os.path.join(WORK, "sweep-out"), ignore_errors=True)
code, out = on_pty(["sweep", spec, "--out", os.path.join(WORK, "sweep-out")])
if code == 0:
    check(any(l.startswith("sweep: ") and "cells (" in l for l in progress_lines(out)),
          f"sweep: no progress line of cells: {out[:600]!r}")
else:
    check(False, f"sweep on a terminal: exit {code}: {out[-500:]!r}")

# --quiet: no line even on a terminal.
code, out = on_pty(["learn", "--episodes", "200000", "--out", "q.json", "--quiet"])
check(code == 0 and not progress_lines(out) and "ETA" not in out, f"learn --quiet on a terminal shows progress: {out[:300]!r}")

# Not a terminal: nothing by default, plain lines (no escape sequence) with --progress.
r = subprocess.run([BIN, "learn", "--episodes", "200000", "--out", "n.json"], capture_output=True, text=True, cwd=WORK)
check(r.returncode == 0 and r.stderr == "", f"learn without a terminal must be quiet: {r.stderr!r}")
r = subprocess.run([BIN, "learn", "--episodes", "200000", "--out", "p.json", "--progress"], capture_output=True, text=True,
                   cwd=WORK)
check(r.returncode == 0, f"learn --progress: exit {r.returncode}: {r.stderr!r}")
check(LINE.search(r.stderr) and "\x1b" not in r.stderr and r.stderr.endswith("\n"),
      f"learn --progress without a terminal: plain lines expected: {r.stderr!r}")
r = subprocess.run([BIN, "learn", "--out", "x.json", "--progress", "--quiet"], capture_output=True, text=True, cwd=WORK)
check(r.returncode == 2 and "give one" in r.stderr, f"--progress with --quiet: usage error expected: {r.stderr!r}")

# SIGINT during a checkpointed learn: the hint repeats --checkpoint-every, so that
# the continued run keeps saving (a second Ctrl-C then loses at most N episodes).
p = subprocess.Popen([BIN, "learn", "--episodes", "100000000", "--checkpoint-every", "50000", "--out", "s.json"],
                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=WORK)
time.sleep(1.5)
p.send_signal(signal.SIGINT)
out, err = p.communicate(timeout=120)
check(p.returncode == 130, f"learn stopped by SIGINT: exit {p.returncode}, stderr {err!r}")
check("--resume" in err and "--checkpoint-every 50000" in err,
      f"the hint to continue must repeat --checkpoint-every: {err!r}")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
