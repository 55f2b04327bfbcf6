#!/usr/bin/python3
"""Smoke tests of `rover-mdp learn --algorithm/--actions` and
`rover-mdp experiment learners` (docs/learners.md, docs/cli.md).

Usage: test_learners_cli.py ROVER_MDP_BINARY WORK_DIR

Seconds, not minutes: small budgets. No figure of the model is hard-coded;
the checks are shapes, consistency (the default learner equals --algorithm mc
--actions macro byte for byte; results do not depend on the thread count)
and usage errors.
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


def ok_json(*args):
    r = run(*args, "--format", "json")
    check(r.returncode == 0 and r.stderr == "", f"{' '.join(args)}: exit {r.returncode}, stderr {r.stderr!r}")
    try:
        return json.loads(r.stdout)
    except ValueError:
        check(False, f"{' '.join(args)}: invalid JSON")
        return {}


def read(name):
    with open(os.path.join(WORK, name), "rb") as f:
        return f.read()


# The paper's learner, with and without the new options: the same bytes.
ok_json("learn", "--seed", "3", "--episodes", "20000", "--out", "plain.json")
ok_json("learn", "--seed", "3", "--episodes", "20000", "--out", "mc.json", "--algorithm", "mc", "--actions", "macro")
check(read("plain.json") == read("mc.json"), "--algorithm mc --actions macro differs from the default learner")
check(b'"algorithm"' not in read("plain.json"), "the paper's learner file names an algorithm (it must stay version 1)")

for alg in ("mc", "mc-every", "q", "sarsa"):
    for actions in ("macro", "primitive"):
        out = f"{alg}-{actions}.json"
        j = ok_json("learn", "--seed", "2", "--episodes", "3000", "--algorithm", alg, "--actions", actions, "--out", out)
        if alg != "mc" or actions != "macro":
            check(j.get("algorithm") == alg and j.get("actions") == actions, f"learn {alg} {actions}: JSON {j}")
        check(j.get("states") == (60 if actions == "macro" else 360), f"learn {alg} {actions}: states {j.get('states')}")
        check(("thresholds_per_time_bin" in j) == (actions == "macro"), f"learn {alg} {actions}: thresholds")
        e = ok_json("evaluate", "--policy", out, "--episodes", "500", "--seed", "4")
        check(isinstance(e.get("mean"), float), f"evaluate {out}: {e}")

# Usage errors.
for args, needle in ((["--algorithm", "td"], "--algorithm"), (["--actions", "both"], "--actions"),
                     (["--lambda", "2"], "--lambda")):
    r = run("learn", "--out", "x.json", "--episodes", "10", *args)
    check(r.returncode == 2 and needle in r.stderr, f"learn {args}: exit {r.returncode}, {r.stderr!r}")
r = run("experiment", "learners", "--learners", "mc,zz")
check(r.returncode == 2 and "--learners" in r.stderr, f"experiment --learners mc,zz: {r.returncode} {r.stderr!r}")

# The experiment, small: shapes, and the same figures with 1 and 2 threads.
small = ["experiment", "learners", "--seeds", "2", "--episodes", "3000", "--first", "300", "--eval-episodes", "200",
         "--final-episodes", "400"]
j = ok_json(*small, "--threads", "2")
names = [x.get("name") for x in j.get("learners", [])]
check(names == ["mc", "mc-every", "q", "sarsa", "hierarchical", "mc-primitive", "mc-every-primitive", "q-primitive",
                 "sarsa-primitive", "hierarchical-primitive", "mc-primitive(time=12,battery=4,epsilon=0.1)"],
      f"experiment learners: names {names}")
opt = j.get("optimum", {})
check(opt.get("upper", 0) > opt.get("macro", {}).get("lower", {}).get("mean", 1e9), f"optimum {opt}")
check(opt.get("primitive", {}).get("upper", 0) > 0, f"optimum {opt}")
for x in j.get("learners", []):
    curve = x.get("curve", [])
    check([p.get("episodes") for p in curve] == [300, 949, 3000], f"{x.get('name')}: checkpoints {curve}")
    check(all(set(p) >= {"episodes", "mean", "ci95"} for p in curve), f"{x.get('name')}: curve keys")
    check(set(x.get("final", {})) >= {"mean", "se"}, f"{x.get('name')}: final {x.get('final')}")
    check(("vs_mc" in x) == (x.get("name") != "mc"), f"{x.get('name')}: vs_mc")
    if "vs_mc" in x:
        check(0.0 <= x["vs_mc"]["p"] <= 1.0, f"{x.get('name')}: p {x['vs_mc']}")
macro = ok_json(*small, "--actions", "macro", "--threads", "1")
check(macro.get("learners") == j.get("learners", [])[:5], "experiment learners: results depend on the thread count")
r = run(*small, "--actions", "macro", "--learners", "q,mc")
check(r.returncode == 0 and "p (Welch)" in r.stdout and "q" in r.stdout, f"table output: {r.stdout!r} {r.stderr!r}")

# A learner item's own options: the experiment's learner is `learn` with the
# same settings (its final figure is that policy's mean on the same episodes).
item = "q(time=3,battery=2,epsilon=0.2,alpha=0.05)"
one = ["experiment", "learners", "--seeds", "1", "--seed", "5", "--episodes", "2000", "--first", "2000",
       "--eval-episodes", "100", "--final-episodes", "700", "--eval-seed", "11", "--actions", "both"]
e = ok_json(*one, "--learners", "mc," + item + ",sarsa(actions=primitive,lambda=0.5)")
by_name = {x.get("name"): x for x in e.get("learners", [])}
check(sorted(by_name) == sorted(["mc", item, "mc-primitive", "q-primitive(time=3,battery=2,epsilon=0.2,alpha=0.05)",
                                 "sarsa-primitive(lambda=0.5)"]), f"item names {sorted(by_name)}")
x = by_name.get(item, {})
check(x.get("abstraction") == {"time_bins": 3, "battery_bins": 2, "storage_bins": 1, "difficulty_bins": 1}
      and x.get("settings", {}).get("epsilon") == 0.2 and x.get("settings", {}).get("alpha") == 0.05,
      f"item settings {x.get('abstraction')} {x.get('settings')}")
ok_json("learn", "--seed", "5", "--episodes", "2000", "--algorithm", "q", "--abstraction", "time=3,battery=2",
        "--epsilon", "0.2", "--alpha", "0.05", "--out", "item.json")
ev = ok_json("evaluate", "--policy", "item.json", "--episodes", "700", "--seed", "11")
check(abs(ev.get("mean", 0) - x.get("final", {}).get("mean", 1e9)) < 1e-9,
      f"item learner {x.get('final')} differs from learn + evaluate {ev.get('mean')}")
for bad, needle in (("mc(", "without its ')'"), ("mc)", "without its '('"), ("mc(foo=1)", "unknown key 'foo'"),
                    ("mc()", "ALGORITHM(KEY=VALUE"), ("mc(time=0)", "time"), ("mc(actions=both)", "actions"),
                    ("mc(time=2,time=3)", "twice"), ("mc(epsilon=2)", "epsilon"), ("mc(difficulty=2)", "2 bins")):
    r = run("experiment", "learners", "--learners", bad)
    check(r.returncode == 2 and needle in r.stderr, f"experiment --learners {bad}: {r.returncode} {r.stderr!r}")
r = run("experiment", "learners", "--learners", "mc(actions=primitive)", "--actions", "macro")
check(r.returncode == 2 and "no learner" in r.stderr, f"an empty experiment: {r.returncode} {r.stderr!r}")

if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("ok")
