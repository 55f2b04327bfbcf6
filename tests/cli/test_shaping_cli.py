#!/usr/bin/python3
"""`rover-mdp learn --warm-start-policy / --potential / --shaping solver`
(docs/cli.md, docs/learners.md, "Warm start from a policy" and "Shaping").

Usage: test_shaping_cli.py ROVER_MDP_BINARY WORK_DIR

Shaping changes the learning; the potential from a solver-policy file and
from a solve in the command (same grid) give the same bytes; a shaped run
split by --resume (the potential given again) or checkpointed writes the
bytes of the uninterrupted run; a warm start from a policy is deterministic
and changes Q; every misuse is refused with a clear message. Coarse grids
and small budgets: seconds.
"""
import json
import os
import subprocess
import sys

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


def refused(code, text, *args):
    r = run(*args)
    check(r.returncode == code and text in r.stderr,
          f"{' '.join(args)}: exit {r.returncode} (expected {code}), stderr {r.stderr!r} (expected {text!r})")


def read(name):
    with open(os.path.join(WORK, name), "rb") as f:
        return f.read()


GRID = ["--time-step", "0.0625", "--battery-step", "0.4"]
ok("solve", "--actions", "primitive", *GRID, "--episodes", "100", "--threads", "1", "--out", "prim.solver")
ok("solve", "--actions", "macro", *GRID, "--episodes", "100", "--threads", "1", "--out", "macro.solver")
P = ["--seed", "5", "--algorithm", "q", "--actions", "primitive", "--abstraction", "time=4,battery=2"]

# Shaping changes Q; the file and the in-command solve agree.
ok("learn", *P, "--episodes", "2000", "--out", "plain.json")
r = ok("learn", *P, "--episodes", "2000", "--potential", "prim.solver", "--out", "shaped.json", "--format", "json")
check(json.loads(r.stdout or "{}").get("potential") == "prim.solver", f"--potential JSON {r.stdout!r}")
check(read("shaped.json") != read("plain.json"), "--potential changes nothing")
r = ok("learn", *P, "--episodes", "2000", "--shaping", "solver", "--shaping-time-step", "0.0625",
       "--shaping-battery-step", "0.4", "--out", "shaped-here.json", "--format", "json")
j = json.loads(r.stdout or "{}")
check(j.get("shaping") == "solver" and j.get("shaping_time_step") == 0.0625, f"--shaping JSON {r.stdout!r}")
check(read("shaped-here.json") == read("shaped.json"), "--shaping solver differs from --potential of the same solve")
r = ok("learn", *P, "--episodes", "100", "--shaping", "solver", "--out", "shaped-default.json")
check("shaped with the solver's value (time step 0.03125 h x battery step 0.1 Ah)" in r.stdout, f"table {r.stdout!r}")
# The file is a plain learner file: it loads, evaluates and resumes like any other.
ok("evaluate", "--policy", "shaped.json", "--episodes", "1000", "--threads", "1")

# A shaped run resumed (with the potential again) or checkpointed: the bytes of the whole run.
ok("learn", *P, "--episodes", "1000", "--potential", "prim.solver", "--out", "shaped-half.json")
ok("learn", "--resume", "shaped-half.json", "--episodes", "2000", "--potential", "prim.solver", "--out", "shaped-resumed.json")
check(read("shaped-resumed.json") == read("shaped.json"), "a resumed shaped run differs from the uninterrupted one")
ok("learn", "--resume", "shaped-half.json", "--episodes", "2000", "--out", "unshaped-resumed.json")
check(read("unshaped-resumed.json") != read("shaped.json"), "resuming without the potential still shapes")
ok("learn", *P, "--episodes", "2000", "--potential", "prim.solver", "--checkpoint-every", "300", "--out", "shaped-cp.json")
check(read("shaped-cp.json") == read("shaped.json"), "a checkpointed shaped run differs")
# SARSA over the primitive actions and Monte Carlo over the macro ones, shaped, resumed.
for alg, actions, solver in (("sarsa", "primitive", "prim.solver"), ("mc", "macro", "macro.solver")):
    L = ["--seed", "6", "--algorithm", alg, "--actions", actions, "--potential", solver]
    ok("learn", *L, "--episodes", "1500", "--out", f"{alg}-whole.json")
    ok("learn", *L, "--episodes", "700", "--out", f"{alg}-part.json")
    ok("learn", "--resume", f"{alg}-part.json", "--potential", solver, "--episodes", "1500", "--out", f"{alg}-resumed.json")
    check(read(f"{alg}-resumed.json") == read(f"{alg}-whole.json"), f"{alg} {actions}: shaped resume differs")

# Warm start from a policy: threshold:K, a learner file, a solver-policy file.
M = ["--seed", "2", "--algorithm", "q", "--episodes", "10"]
ok("learn", *M, "--out", "cold.json")
r = ok("learn", *M, "--warm-start-policy", "threshold:3", "--warm-start-episodes", "500", "--out", "warm3.json",
       "--format", "json")
j = json.loads(r.stdout or "{}")
check(j.get("warm_start_policy") == "threshold:3" and j.get("warm_start_episodes") == 500, f"warm JSON {r.stdout!r}")
# Early in the day every return is well above the unvisited pairs' 0: the greedy table is threshold 3's.
# (Late, a leave whose mean return is 0 ties with an unvisited investigate, and ties investigate.)
check((j.get("thresholds_per_time_bin") or [None])[:3] == [3] * 3, f"a warm start from threshold 3 is not threshold 3: {r.stdout!r}")
check(read("warm3.json") != read("cold.json"), "--warm-start-policy changes nothing")
ok("learn", *M, "--warm-start-policy", "threshold:3", "--warm-start-episodes", "500", "--out", "warm3-again.json")
check(read("warm3-again.json") == read("warm3.json"), "a warm start from a policy is not deterministic")
ok("learn", *M, "--warm-start-policy", "threshold:3", "--warm-start-episodes", "500", "--warm-start-seed", "3",
   "--out", "warm3-seed3.json")
check(read("warm3-seed3.json") == read("warm3.json"), "--warm-start-seed 3 (seed + 1) differs from the default")
ok("learn", *M, "--warm-start-policy", "threshold:3", "--warm-start-episodes", "500", "--warm-start-seed", "9",
   "--out", "warm3-seed9.json")
check(read("warm3-seed9.json") != read("warm3.json"), "--warm-start-seed changes nothing")
ok("learn", *M, "--warm-start-policy", "cold.json", "--warm-start-episodes", "200", "--out", "warm-learner.json")
ok("learn", "--seed", "2", "--episodes", "10", "--actions", "primitive", "--warm-start-policy", "prim.solver",
   "--warm-start-episodes", "200", "--out", "warm-solver.json")
ok("learn", "--seed", "2", "--episodes", "10", "--actions", "primitive", "--warm-start-policy", "macro.solver",
   "--warm-start-episodes", "200", "--potential", "prim.solver", "--out", "warm-solver-shaped.json")
# A warm-started run resumes like any other (the warm start is in Q).
ok("learn", *M[:-1], "20", "--warm-start-policy", "threshold:3", "--warm-start-episodes", "500", "--out", "w20.json")
ok("learn", "--resume", "warm3.json", "--episodes", "20", "--out", "w20-resumed.json")
check(read("w20-resumed.json") == read("w20.json"), "a resumed warm-started run differs")

# Misuse.
refused(2, "--warm-start-policy", "learn", *M, "--warm-start-episodes", "5", "--out", "x.json")
refused(2, "--warm-start-policy", "learn", *M, "--warm-start-seed", "5", "--out", "x.json")
refused(2, "--warm-start", "learn", *M, "--actions", "primitive", "--warm-start", "cold.json", "--warm-start-policy",
        "threshold:3", "--out", "x.json")
refused(2, "--warm-start-policy", "learn", "--resume", "cold.json", "--episodes", "20", "--warm-start-policy",
        "threshold:3", "--out", "x.json")
refused(2, "--warm-start-episodes", "learn", *M, "--warm-start-policy", "threshold:3", "--warm-start-episodes", "0",
        "--out", "x.json")
refused(2, "--shaping", "learn", *M, "--potential", "prim.solver", "--shaping", "solver", "--out", "x.json")
refused(2, "--shaping", "learn", *M, "--shaping", "value", "--out", "x.json")
refused(2, "--shaping", "learn", *M, "--shaping-time-step", "0.0625", "--out", "x.json")
refused(2, "--shaping-battery-step", "learn", *M, "--shaping", "solver", "--shaping-battery-step", "-1", "--out", "x.json")
refused(1, "solver policy", "learn", *M, "--potential", "cold.json", "--out", "x.json")
refused(1, "primitive actions", "learn", *M, "--warm-start-policy", "prim.solver", "--out", "x.json")
refused(2, "threshold:K", "learn", *M, "--warm-start-policy", "threshold:x", "--out", "x.json")
refused(1, "no-such.json", "learn", *M, "--warm-start-policy", "no-such.json", "--out", "x.json")
refused(1, "longer than the shortest action", "learn", *M, "--shaping", "solver", "--shaping-time-step", "0.5",
        "--out", "x.json")
check(not os.path.exists(os.path.join(WORK, "x.json")), "a refused command wrote its --out")

if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("ok")
