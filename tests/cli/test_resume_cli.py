#!/usr/bin/python3
"""`rover-mdp learn --checkpoint-every / --resume / --warm-start` (docs/cli.md,
docs/learners.md).

Usage: test_resume_cli.py ROVER_MDP_BINARY WORK_DIR

A learner stopped anywhere (after N/2 episodes, or by SIGINT at whatever
episode the signal lands on) and resumed to the total must write the same
bytes as one uninterrupted run: the files hold Q, the visit counts and the
episode count, so any difference in the continued learning shows. Small
budgets: seconds, not minutes.
"""
import json
import os
import signal
import subprocess
import sys
import time

BIN = os.path.abspath(sys.argv[1])
WORK = os.path.abspath(sys.argv[2])
os.makedirs(WORK, exist_ok=True)
failures = []


def run(*args):
    return subprocess.run([BIN, *args], capture_output=True, text=True, cwd=WORK)


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)
    return cond


def ok(*args):
    r = run(*args)
    check(r.returncode == 0 and r.stderr == "", f"{' '.join(args)}: exit {r.returncode}, stderr {r.stderr!r}")
    return r


def read(name):
    with open(os.path.join(WORK, name), "rb") as f:
        return f.read()


def episodes_in(name):
    return json.loads(read(name))["episodes"]


# Straight, split in two by --resume, and checkpointed: the same bytes.
CASES = [("mc", "macro", 4000), ("q", "macro", 4000), ("sarsa", "primitive", 2000), ("mc", "primitive", 2000),
         ("hierarchical", "macro", 4000), ("hierarchical", "primitive", 2000)]
for alg, actions, n in CASES:
    tag = f"{alg}-{actions}"
    learner = ["--seed", "4", "--algorithm", alg, "--actions", actions, "--abstraction", "time=4,battery=2"]
    ok("learn", *learner, "--episodes", str(n), "--out", f"{tag}-straight.json")
    ok("learn", *learner, "--episodes", str(n // 2), "--out", f"{tag}-half.json")
    check(read(f"{tag}-half.json") != read(f"{tag}-straight.json"), f"{tag}: half a run equals the whole run")
    r = ok("learn", "--resume", f"{tag}-half.json", "--episodes", str(n), "--out", f"{tag}-resumed.json",
           "--format", "json")
    j = json.loads(r.stdout or "{}")
    check(j.get("resumed_from") == n // 2 and j.get("episodes") == n, f"{tag}: resume JSON {j}")
    check(read(f"{tag}-resumed.json") == read(f"{tag}-straight.json"), f"{tag}: resumed run differs from straight run")
    ok("learn", *learner, "--episodes", str(n), "--checkpoint-every", "700", "--out", f"{tag}-ck.json")
    check(read(f"{tag}-ck.json") == read(f"{tag}-straight.json"), f"{tag}: checkpointed run differs from straight run")
    if alg == "hierarchical":
        # H travels in the file: 4 time x 2 battery bins.
        h = json.loads(read(f"{tag}-half.json"))
        check(len(h.get("high", [])) == 8 and sum(h.get("high_visits", [])) > 0, f"{tag}: no high-level value in the file")

# Resuming in place, with checkpoints, from a checkpoint of a run stopped early.
ok("learn", "--seed", "5", "--episodes", "1500", "--checkpoint-every", "1000", "--out", "inplace.json")
ok("learn", "--resume", "inplace.json", "--episodes", "5000", "--checkpoint-every", "1000", "--out", "inplace.json")
ok("learn", "--seed", "5", "--episodes", "5000", "--out", "inplace-straight.json")
check(read("inplace.json") == read("inplace-straight.json"), "resume in place with checkpoints differs")

# Refusals.
r = run("learn", "--resume", "inplace.json", "--seed", "3", "--out", "x.json")
check(r.returncode == 2 and "--seed" in r.stderr, f"--resume with --seed: exit {r.returncode}, {r.stderr!r}")
r = run("learn", "--resume", "inplace.json", "--episodes", "100", "--out", "x.json")
check(r.returncode == 1 and "already learned 5000" in r.stderr, f"--resume past the total: exit {r.returncode}, {r.stderr!r}")
r = run("learn", "--resume", "missing.json", "--out", "x.json")
check(r.returncode == 1, f"--resume of a missing file: exit {r.returncode}")


# A signal stops a checkpointed run at an episode boundary; the file is a
# learner at that boundary, and resuming it gives the uninterrupted bytes.
def stopped_run(sig, out, seed, learner=()):
    total = 50_000_000  # far more than the test waits for
    path = os.path.join(WORK, out)
    if os.path.exists(path):
        os.remove(path)  # a file of an earlier run is not a checkpoint of this one
    p = subprocess.Popen([BIN, "learn", *learner, "--seed", str(seed), "--episodes", str(total), "--checkpoint-every", "20000",
                          "--out", out], cwd=WORK, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    seen = []
    deadline = time.time() + 60
    # Every checkpoint read while the run goes on is a whole learner file.
    while time.time() < deadline and len(seen) < 3 and p.poll() is None:
        if os.path.exists(path):
            try:
                e = json.loads(read(out))["episodes"]
            except ValueError:
                check(False, f"{out}: a checkpoint is not valid JSON")
                break
            if not seen or e != seen[-1]:
                seen.append(e)
        time.sleep(0.005)
    check(len(seen) >= 1, f"{out}: no checkpoint appeared")
    check(all(e % 20000 == 0 and e > 0 for e in seen), f"{out}: checkpoints at {seen}")
    check(seen == sorted(seen), f"{out}: checkpoints out of order {seen}")
    p.send_signal(sig)
    stdout, stderr = p.communicate(timeout=60)
    name = "SIGINT" if sig == signal.SIGINT else "SIGTERM"
    check(p.returncode == 128 + sig, f"{name}: exit {p.returncode}")
    check(stdout == "", f"{name}: stdout {stdout!r}")
    check(f"stopped by {name}" in stderr and "--resume" in stderr, f"{name}: stderr {stderr!r}")
    e = episodes_in(out)
    check(0 < e < total, f"{name}: stopped at {e}")
    return e


e = stopped_run(signal.SIGINT, "sigint.json", 9)
ok("learn", "--seed", "9", "--episodes", str(e), "--out", "sigint-at.json")
check(read("sigint.json") == read("sigint-at.json"), "the learner saved on SIGINT differs from a run of as many episodes")
ok("learn", "--resume", "sigint.json", "--episodes", str(e + 3000), "--out", "sigint-resumed.json")
ok("learn", "--seed", "9", "--episodes", str(e + 3000), "--out", "sigint-straight.json")
check(read("sigint-resumed.json") == read("sigint-straight.json"), "resumed after SIGINT differs from straight run")
stopped_run(signal.SIGTERM, "sigterm.json", 10)
# The hierarchical learner, stopped by SIGINT and resumed: H continues too.
hier = ["--algorithm", "hierarchical", "--actions", "primitive"]
e = stopped_run(signal.SIGINT, "hier-sigint.json", 11, hier)
ok("learn", "--resume", "hier-sigint.json", "--episodes", str(e + 3000), "--out", "hier-resumed.json")
ok("learn", *hier, "--seed", "11", "--episodes", str(e + 3000), "--out", "hier-straight.json")
check(read("hier-resumed.json") == read("hier-straight.json"), "hierarchical: resumed after SIGINT differs from straight run")

# Warm start: a primitive learner from a macro one.
ab = ["--abstraction", "time=4,battery=2"]
ok("learn", "--seed", "2", "--episodes", "3000", *ab, "--out", "macro.json")
ok("learn", "--seed", "3", "--episodes", "1000", *ab, "--actions", "primitive", "--out", "cold.json")
r = ok("learn", "--seed", "3", "--episodes", "1000", *ab, "--actions", "primitive", "--warm-start", "macro.json",
       "--out", "warm.json", "--format", "json")
check(json.loads(r.stdout or "{}").get("warm_start") == "macro.json", f"warm start JSON {r.stdout!r}")
check(read("warm.json") != read("cold.json"), "a warm start changes nothing")
# A warm-started run resumes like any other.
ok("learn", "--seed", "3", "--episodes", "500", *ab, "--actions", "primitive", "--warm-start", "macro.json",
   "--out", "warm-half.json")
ok("learn", "--resume", "warm-half.json", "--episodes", "1000", "--out", "warm-resumed.json")
check(read("warm-resumed.json") == read("warm.json"), "a resumed warm-started run differs")
r = run("learn", "--seed", "3", "--episodes", "100", "--actions", "primitive", "--warm-start", "macro.json", "--out", "x.json")
check(r.returncode == 1 and "abstractions" in r.stderr, f"warm start across abstractions: exit {r.returncode}, {r.stderr!r}")
r = run("learn", "--seed", "3", "--episodes", "100", *ab, "--warm-start", "macro.json", "--out", "x.json")
check(r.returncode == 2 and "--actions primitive" in r.stderr, f"warm start of a macro learner: exit {r.returncode}, {r.stderr!r}")
r = run("learn", "--seed", "3", "--episodes", "100", *ab, "--actions", "primitive", "--warm-start", "cold.json", "--out", "x.json")
check(r.returncode == 1 and "macro" in r.stderr, f"warm start from a primitive learner: exit {r.returncode}, {r.stderr!r}")

if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("ok")
