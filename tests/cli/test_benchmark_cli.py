#!/usr/bin/python3
"""rover-mdp benchmark (docs/cli.md, docs/benchmark.md) and the seeds it
reserves: the JSON, the score interval against the reference file, the
refusals, and `learn` refusing the reserved seeds.

Usage: test_benchmark_cli.py ROVER_MDP WORK_DIR REFERENCE_JSON
"""
import json
import os
import shutil
import subprocess
import sys

cli, work, reference = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
env = dict(os.environ, ROVER_MDP_BENCHMARK_REFERENCE=reference)
failures = 0


def run(*args, expect=0, environ=env):
    r = subprocess.run([cli, *args], capture_output=True, text=True, env=environ)
    if r.returncode != expect:
        raise AssertionError(f"{args}: exit {r.returncode}, expected {expect}; stderr {r.stderr!r}")
    return r


def check(name, fn):
    global failures
    try:
        fn()
        print(f"ok - {name}")
    except AssertionError as e:
        failures += 1
        print(f"not ok - {name}: {e}")


ref = json.load(open(reference))
FIRST = 0x62656E6368000000


def json_output():
    d = json.loads(run("benchmark", "--policy", "threshold:3", "--episodes", "1000", "--format", "json").stdout)
    want = {"policy", "action_set", "episodes", "first_seed", "streams", "mean", "sd", "se", "ci95_low",
            "ci95_high", "score_low", "score_high", "zero", "optimum_lower", "optimum_upper", "reference"}
    assert set(d) == want, sorted(d)
    assert d["policy"] == "threshold:3" and d["action_set"] == "macro" and d["episodes"] == 1000
    assert d["first_seed"] == FIRST and d["streams"] == 100
    assert d["ci95_low"] < d["mean"] < d["ci95_high"]
    z, lo, hi = ref["zero"]["mean"], ref["optimum"]["macro"]["lower"], ref["optimum"]["macro"]["upper"]
    assert d["zero"] == z and d["optimum_lower"] == lo and d["optimum_upper"] == hi
    s = sorted([100 * (d["mean"] - z) / (hi - z), 100 * (d["mean"] - z) / (lo - z)])
    assert abs(d["score_low"] - s[0]) < 1e-9 and abs(d["score_high"] - s[1]) < 1e-9
    raw = json.loads(run("benchmark", "--policy", "threshold:3", "--episodes", "1000", "--raw", "--format",
                         "json", "--threads", "1").stdout)
    assert raw["mean"] == d["mean"] and "score_low" not in raw  # threads change nothing


def zero_policy_scores_zero():
    # the reference's zero policy on the reference's episodes: exactly 0 at both ends
    if ref["episodes"] > 100000:
        return
    d = json.loads(run("benchmark", "--policy", ref["zero"]["policy"], "--episodes", str(ref["episodes"]),
                       "--format", "json").stdout)
    assert d["mean"] == ref["zero"]["mean"] and d["score_low"] == 0.0 and d["score_high"] == 0.0


def table_and_csv():
    t = run("benchmark", "--policy", "threshold:10", "--episodes", "200").stdout
    assert "score:" in t and "95% CI:" in t and "reserved seeds" in t, t
    c = run("benchmark", "--policy", "threshold:10", "--episodes", "200", "--format", "csv").stdout.splitlines()
    assert len(c) == 2 and c[0].startswith("policy,action_set,episodes"), c


def refusals():
    r = run("benchmark", "--policy", "threshold:3", "--episodes", "150", expect=2)
    assert "multiple of 100" in r.stderr and "try 200" in r.stderr, r.stderr
    r = run("benchmark", "--policy", "threshold:3", "--raw", "--reference", reference, expect=2)
    assert "--raw" in r.stderr
    r = run("benchmark", "--policy", "threshold:3", "--episodes", "100", "--reference", os.path.join(work, "none.json"),
            expect=1)
    assert "cannot read the benchmark reference" in r.stderr and "--raw" in r.stderr, r.stderr
    other = dict(ref, model_fingerprint="0000000000000000")
    path = os.path.join(work, "other.json")
    json.dump(other, open(path, "w"))
    r = run("benchmark", "--policy", "threshold:3", "--episodes", "100", "--reference", path, expect=1)
    assert "another model" in r.stderr, r.stderr
    json.dump(dict(ref, version=2), open(path, "w"))
    r = run("benchmark", "--policy", "threshold:3", "--episodes", "100", "--reference", path, expect=1)
    assert "version" in r.stderr, r.stderr
    r = run("benchmark", "--episodes", "100", expect=2)
    assert "--policy" in r.stderr


def learn_refuses_reserved_seeds():
    out = os.path.join(work, "l.json")
    for seed in (FIRST - 1, FIRST, FIRST + 99):
        r = run("learn", "--episodes", "10", "--seed", str(seed), "--out", out, expect=2)
        assert "reserved" in r.stderr and "benchmark" in r.stderr, r.stderr
        assert not os.path.exists(out)
    run("learn", "--episodes", "10", "--seed", str(FIRST + 100), "--out", out)
    r = run("learn", "--episodes", "10", "--seed", "1", "--warm-start-policy", "threshold:3",
            "--warm-start-episodes", "10", "--warm-start-seed", str(FIRST + 5), "--out", out, expect=2)
    assert "--warm-start-seed" in r.stderr and "reserved" in r.stderr, r.stderr


for name, fn in [("json output and score", json_output), ("zero policy scores zero", zero_policy_scores_zero),
                 ("table and csv", table_and_csv), ("refusals", refusals),
                 ("learn refuses the reserved seeds", learn_refuses_reserved_seeds)]:
    check(name, fn)
sys.exit(1 if failures else 0)
