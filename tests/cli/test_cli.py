#!/usr/bin/python3
"""Tests of the rover-mdp command (run by CTest, see CMakeLists.txt).

Usage: test_cli.py ROVER_MDP_BINARY WORK_DIR GROUP
GROUP is one of: help, success, json, errors, files, simulate, reproduce, solve, hardening, variants.

No figure of the model is hard-coded (the defaults are being recalibrated):
the tests check exit codes, messages, JSON shapes and the consistency of
the command with itself (documented seeds, thread independence, the
primitive trace against the macro trace).
"""
import json
import math
import os
import re
import subprocess
import sys

BIN = os.path.abspath(sys.argv[1])
WORK = os.path.abspath(sys.argv[2])
GROUP = sys.argv[3]
os.makedirs(WORK, exist_ok=True)

failures = []


def run(*args, stdin=None, stdout_path=None):
    if stdout_path:
        with open(stdout_path, "wb") as out:
            r = subprocess.run([BIN, *args], stdout=out, stderr=subprocess.PIPE, text=False, cwd=WORK)
        return subprocess.CompletedProcess(r.args, r.returncode, "", r.stderr.decode())
    return subprocess.run([BIN, *args], capture_output=True, text=True, cwd=WORK, input=stdin)


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)
    return cond


def ok(*args):
    """Runs a command that must succeed quietly; returns its stdout."""
    r = run(*args)
    name = "rover-mdp " + " ".join(args)
    check(r.returncode == 0, f"{name}: exit {r.returncode}, stderr {r.stderr!r}")
    check(r.stderr == "", f"{name}: stderr should be empty on success (not a terminal), got {r.stderr!r}")
    check(r.stdout != "", f"{name}: no output")
    return r.stdout


def ok_json(*args):
    out = ok(*args, "--format", "json")
    try:
        return json.loads(out)
    except ValueError as e:
        check(False, f"rover-mdp {' '.join(args)} --format json: invalid JSON ({e})")
        return {}


def fails(code, args, *needles, stdout_path=None):
    """Runs a command that must fail with `code` and one clear line on stderr."""
    r = run(*args, stdout_path=stdout_path)
    name = "rover-mdp " + " ".join(args)
    lines = r.stderr.splitlines()
    check(r.returncode == code, f"{name}: exit {r.returncode}, expected {code} (stderr {r.stderr!r})")
    check(len(lines) == 1, f"{name}: expected exactly one line on stderr, got {r.stderr!r}")
    check(bool(lines) and lines[0].startswith("rover-mdp: error: "), f"{name}: stderr must start with 'rover-mdp: error: ', got {r.stderr!r}")
    check(r.stdout == "", f"{name}: stdout should be empty on failure, got {r.stdout[:200]!r}")
    for n in needles:
        check(n.lower() in r.stderr.lower(), f"{name}: message should mention {n!r}: {r.stderr!r}")
    return r.stderr


def keys(obj, names, where):
    for k in names:
        check(k in obj, f"{where}: missing key {k!r} (has {sorted(obj)})")


def is_num(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def summary_ok(s, where):
    keys(s, ["mean", "sd", "se"], where)
    check(all(is_num(s.get(k)) for k in ["mean", "sd", "se"]), f"{where}: mean, sd, se must be finite numbers: {s}")
    check(s.get("sd", -1) >= 0 and s.get("se", -1) >= 0, f"{where}: sd, se must be >= 0: {s}")


def write(name, text):
    path = os.path.join(WORK, name)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path


def learner_file(name="learned.json", *extra):
    path = os.path.join(WORK, name)
    ok("learn", "--out", path, "--episodes", "20000", *extra)
    return path


SUBCOMMANDS = [["reproduce"], ["thresholds"], ["learn"], ["evaluate"], ["compare"], ["policy"], ["policy", "show"],
               ["params"], ["params", "show"], ["params", "validate"], ["simulate"], ["solve"]]


def group_help():
    top = ok("--help")
    for sub in ["reproduce", "thresholds", "learn", "evaluate", "compare", "policy", "params", "simulate"]:
        check(re.search(rf"^\s+{sub}\s", top, re.M) is not None, f"--help should list {sub}")
    has_calibrate = re.search(r"^\s+calibrate\s", top, re.M) is not None
    subs = SUBCOMMANDS + ([["calibrate"]] if has_calibrate else [])
    for words in subs:
        out = ok(*words, "--help")
        check("Usage: rover-mdp " + " ".join(words) in out, f"{' '.join(words)} --help: no usage line")
    v = ok("--version")
    check(re.fullmatch(r"rover-mdp \d+\.\d+\.\d+\n", v) is not None, f"--version: unexpected {v!r}")
    if not has_calibrate:
        fails(2, ["calibrate"], "unknown subcommand")
    else:
        # smoke test of the option plumbing only (the search itself is calibrate.cpp's)
        out = ok("calibrate", "--iterations", "2", "--episodes", "200", "--format", "json")
        try:
            fit = json.loads(out)
            room = fit.get("room", {})
            check(room.get("thresholds") == [1, 3, 5, 4, 1, 1], f"calibrate: default room thresholds, got {room}")
            check(is_num(room.get("mean")) and is_num(room.get("edge")), f"calibrate: room mean/edge, got {room}")
        except ValueError as e:
            check(False, f"calibrate --format json: invalid JSON ({e})")
        out = ok("calibrate", "--iterations", "1", "--episodes", "200", "--room-min", "0", "--format", "json")
        check("room" not in json.loads(out), "calibrate --room-min 0: no room requirement expected")
        fails(2, ["calibrate", "--room-thresholds", "1,3,5"], "--room-thresholds", "6 thresholds")
        fails(2, ["calibrate", "--room-thresholds", "1,3,5,4,1,11"], "--room-thresholds")
        fails(2, ["calibrate", "--room-min", "-1"], "--room-min")
        fails(2, ["calibrate", "--iterations", "0"], "--iterations")
        fails(2, ["calibrate", "--episodes", "0"], "--episodes")
        fails(2, ["calibrate", "--format", "csv"], "--format")
        fails(1, ["calibrate", "--params", os.path.join(WORK, "does-not-exist.json")], "does-not-exist.json")


def group_success():
    # thresholds, all formats
    out = ok("thresholds", "--episodes", "2000")
    check("best threshold" in out, "thresholds table: no best threshold line")
    csv = ok("thresholds", "--episodes", "2000", "--format", "csv").splitlines()
    check(csv[0] == "threshold,seed,episodes,mean,sd,se", f"thresholds csv header: {csv[0]!r}")
    check(len(csv) == 11, f"thresholds csv: {len(csv)} lines, expected 11")
    # evaluate
    out = ok("evaluate", "--threshold", "3", "--episodes", "2000")
    check("mean:" in out and "95% CI" in out, "evaluate table: missing mean or CI")
    csv = ok("evaluate", "--threshold", "3", "--episodes", "2000", "--format", "csv").splitlines()
    check(csv[0] == "policy,episodes,seed,mean,sd,se,min,max" and len(csv) == 2, f"evaluate csv: {csv}")
    # learn, then use the file everywhere
    path = learner_file()
    check(os.path.getsize(path) > 0, "learn: file not written")
    ok("evaluate", "--policy", path, "--episodes", "2000")
    out = ok("compare", "--a", path, "--b", "threshold:4", "--episodes", "2000")
    check("Student" in out and "p =" in out, "compare table: missing the test")
    out = ok("compare", "--a", "threshold:3", "--b", "threshold:4", "--episodes", "2000", "--welch")
    check("Welch" in out, "compare --welch: not Welch")
    ok("compare", "--a", "threshold:3", "--b", "threshold:4", "--episodes", "2000", "--format", "csv")
    out = ok("policy", "show", path)
    check("thresholds per time bin" in out, "policy show: no thresholds line")
    check(len(re.findall(r"^\d+\s+\S+\s+(?: [I.]){10}\s+\d+", out, re.M)) == 6, f"policy show: expected 6 grid rows:\n{out}")
    out = ok("params", "show")
    json.loads(out)
    ok("params", "show", "--format", "table")
    defaults = write("defaults.json", out)
    out = ok("params", "validate", defaults)
    check("valid" in out, "params validate: no 'valid'")
    ok("params", "show", defaults)
    ok("simulate", "--threshold", "3")
    ok("simulate", "--policy", path, "--primitive")
    # --threads 0 (auto) is valid; 1 is valid
    ok("evaluate", "--threshold", "3", "--episodes", "100", "--threads", "0")
    ok("evaluate", "--threshold", "3", "--episodes", "1e3", "--threads", "1")
    ok("learn", "--out", os.path.join(WORK, "small.json"), "--episodes", "2000", "--alpha", "0.05", "--epsilon", "0.1",
       "--time-bins", "3", "--initial-q", "100", "--seed", "9")


def group_json():
    # a whole number is decimal ("010" is ten) and may have an exponent; a real keeps every bit
    a = ok_json("evaluate", "--threshold", "3", "--episodes", "1e3", "--seed", "010")
    b = ok_json("evaluate", "--threshold", "3", "--episodes", "1000", "--seed", "10")
    check(a == b and a.get("seed") == 10 and a.get("episodes") == 1000, f"'1e3' / '010' read differently: {a} {b}")
    c = ok_json("compare", "--a", "threshold:3", "--b", "threshold:4", "--confidence", "0.1234567890123456789")
    check(c.get("ci", {}).get("confidence") == 0.1234567890123456789, f"--confidence lost bits: {c.get('ci')}")
    t = ok_json("thresholds", "--episodes", "2000", "--seed", "7")
    keys(t, ["episodes", "seed", "results", "best_threshold"], "thresholds json")
    check(t.get("episodes") == 2000 and t.get("seed") == 7, f"thresholds json: episodes/seed {t.get('episodes')}/{t.get('seed')}")
    res = t.get("results", [])
    check([r.get("threshold") for r in res] == list(range(10)), "thresholds json: thresholds 0..9")
    for r in res:
        summary_ok(r, f"thresholds json result {r.get('threshold')}")
    if len(res) == 10:
        best = max(range(10), key=lambda k: res[k]["mean"])
        check(t.get("best_threshold") == best, "thresholds json: best_threshold is not the largest mean")
        # documented seeds: threshold k is evaluated on seed + k
        for k in (0, 5):
            e = ok_json("evaluate", "--threshold", str(k), "--episodes", "2000", "--seed", str(7 + k))
            check(e.get("mean") == res[k]["mean"] and e.get("sd") == res[k]["sd"],
                  f"thresholds threshold {k} on seed 7+{k} differs from evaluate --seed {7 + k}")
    # thread independence
    t1 = ok_json("thresholds", "--episodes", "2000", "--seed", "7", "--threads", "1")
    t2 = ok_json("thresholds", "--episodes", "2000", "--seed", "7", "--threads", "2")
    check(t1.get("results") == t2.get("results") == t.get("results"), "thresholds: results depend on --threads")

    e = ok_json("evaluate", "--threshold", "3", "--episodes", "2000", "--seed", "5")
    keys(e, ["episodes", "seed", "mean", "sd", "se"], "evaluate json")
    summary_ok(e, "evaluate json")
    check(e.get("episodes") == 2000 and e.get("seed") == 5, "evaluate json: episodes/seed")

    path = learner_file()
    c = ok_json("compare", "--a", path, "--b", "threshold:3", "--episodes", "2000", "--seed", "11")
    keys(c, ["episodes", "seed", "test", "a", "b", "difference", "t", "df", "p_value", "ci"], "compare json")
    for side in ("a", "b"):
        keys(c.get(side, {}), ["policy", "seed", "n", "mean", "sd", "se"], f"compare json {side}")
    if "a" in c and "b" in c:
        check(c["a"]["n"] == c["b"]["n"] == 2000, "compare json: n")
        check(abs(c["difference"] - (c["a"]["mean"] - c["b"]["mean"])) < 1e-9, "compare json: difference != mean(a) - mean(b)")
        check(c["a"]["seed"] == 11 and c["b"]["seed"] == 12, "compare json: seeds")
        check(0.0 <= c["p_value"] <= 1.0, "compare json: p_value in [0, 1]")
        keys(c["ci"], ["confidence", "low", "high"], "compare json ci")
        check(c["ci"]["low"] <= c["difference"] <= c["ci"]["high"], "compare json: difference outside its CI")
        check(c["test"] == "student" and c["df"] == 2 * 2000 - 2, "compare json: Student df")
        # B on seed + 1: the same as evaluate on that seed
        eb = ok_json("evaluate", "--threshold", "3", "--episodes", "2000", "--seed", "12")
        check(eb.get("mean") == c["b"]["mean"], "compare: B is not evaluated on seed + 1")
    w = ok_json("compare", "--a", "threshold:2", "--b", "threshold:3", "--episodes", "2000", "--welch")
    check(w.get("test") == "welch", "compare --welch json: test")
    # Paired: both on seed's episodes, the test on the differences; a narrower
    # interval than the independent samples' for the same episodes.
    pr = ok_json("compare", "--a", "threshold:2", "--b", "threshold:3", "--episodes", "2000", "--seed", "5",
                 "--paired", "--confidence", "0.9")
    st = ok_json("compare", "--a", "threshold:2", "--b", "threshold:3", "--episodes", "2000", "--seed", "5")
    if isinstance(pr, dict) and isinstance(st, dict):
        check(pr.get("test") == "paired" and pr.get("df") == 1999, "compare --paired: test and df")
        check(pr["a"]["seed"] == pr["b"]["seed"] == 5, "compare --paired: both on the seed's episodes")
        check(pr["a"]["mean"] == st["a"]["mean"], "compare --paired: A is not evaluated on the seed")
        ea = ok_json("evaluate", "--threshold", "3", "--episodes", "2000", "--seed", "5")
        check(ea.get("mean") == pr["b"]["mean"], "compare --paired: B is not evaluated on the seed")
        check(pr["ci"]["confidence"] == 0.9, "compare --confidence: level")
        check(pr["ci"]["high"] - pr["ci"]["low"] < st["ci"]["high"] - st["ci"]["low"],
              "compare --paired: the paired interval is not narrower")

    l = ok_json("learn", "--out", os.path.join(WORK, "l2.json"), "--episodes", "20000", "--time-bins", "4")
    keys(l, ["out", "episodes", "seed", "alpha", "epsilon", "initial_q", "time_bins", "states", "thresholds_per_time_bin"], "learn json")
    check(l.get("states") == 40 and len(l.get("thresholds_per_time_bin", [])) == 4, "learn json: 4 time bins = 40 states")
    # A learner over 65536 states is saved in the binary format; policy show reads it
    big = os.path.join(WORK, "big.rml")
    lb = ok_json("learn", "--out", big, "--episodes", "200", "--abstraction", "time=1024,battery=7")
    check(lb.get("states") == 71680, f"learn time=1024,battery=7: {lb.get('states')} states")
    check(open(big, "rb").read(4) == b"\x89RML", "a learner of 71680 states is not in the binary format")
    pb = ok_json("policy", "show", big)
    check(pb.get("states") == 71680 and len(pb.get("choices", [])) == 71680, "policy show of a binary learner file")
    check(pb.get("learner", {}).get("episodes") == 200, "policy show of a binary learner file: its learner settings")
    check(pb.get("thresholds_per_time_bin") == lb.get("thresholds_per_time_bin"),
          "policy show of a binary learner file: thresholds differ from learn's")
    # --abstraction: time=4 is --time-bins 4 (the same learner file, byte for byte); the other bins multiply
    a4 = ok_json("learn", "--out", os.path.join(WORK, "a4.json"), "--episodes", "20000", "--abstraction", "time=4")
    check(a4.get("states") == 40, "learn --abstraction time=4: 40 states")
    check(open(os.path.join(WORK, "a4.json"), "rb").read() == open(os.path.join(WORK, "l2.json"), "rb").read(),
          "learn --abstraction time=4 and --time-bins 4 write different learner files")
    for extra, bins, states in (
            (["--abstraction", "battery=3,time=2"], (2, 3, 1, 1), 60),
            (["--time-bins", "2", "--abstraction", "storage=5,difficulty=3"], (2, 1, 5, 3), 300),
            (["--abstraction", "difficulty=1"], (6, 1, 1, 1), 60)):
        path_a = os.path.join(WORK, "abst.json")
        la = ok_json("learn", "--out", path_a, "--episodes", "2000", *extra)
        got = tuple(la.get(k) for k in ("time_bins", "battery_bins", "storage_bins", "difficulty_bins"))
        check(got == bins and la.get("states") == states, f"learn {' '.join(extra)}: bins {got}, {la.get('states')} states")
        pa = ok_json("policy", "show", path_a)
        got = tuple(pa.get(k) for k in ("time_bins", "battery_bins", "storage_bins", "difficulty_bins"))
        check(got == bins and pa.get("states") == states, f"policy show of learn {' '.join(extra)}: bins {got}")

    p = ok_json("policy", "show", path)
    keys(p, ["kind", "time_bins", "states", "choices", "grid", "thresholds_per_time_bin"], "policy show json")
    check(p.get("kind") == "tabular" and p.get("states") == 60 and len(p.get("choices", [])) == 60, "policy show json: 60 states")
    grid = p.get("grid", [])
    th = p.get("thresholds_per_time_bin", [])
    check(len(grid) == 6 and len(th) == 6, "policy show json: 6 time bins")
    for t_bin, row in enumerate(grid):
        lowest = next((i for i, c in enumerate(row) if c == 1), 10)
        check(th[t_bin] == lowest, f"policy show json: threshold of bin {t_bin} is not the lowest investigated importance")

    s = ok_json("simulate", "--threshold", "3", "--seed", "4", "--episode", "2")
    keys(s, ["seed", "episode", "policy", "decisions", "decision_count", "steps", "total_reward"], "simulate json")
    check(s.get("decision_count") == len(s.get("decisions", [])), "simulate json: decision_count")
    if s.get("decisions"):
        keys(s["decisions"][0], ["decision", "state", "choice", "reward", "total"], "simulate json decision")
        check(abs(s["decisions"][-1]["total"] - s["total_reward"]) < 1e-9, "simulate json: last total != total_reward")
        check(abs(sum(d["reward"] for d in s["decisions"]) - s["total_reward"]) < 1e-6, "simulate json: rewards do not add up")


def group_simulate():
    path = learner_file()
    for policy in (["--threshold", "3"], ["--threshold", "0"], ["--threshold", "10"], ["--policy", path]):
        for seed, episode in (("1", "0"), ("3", "17")):
            a = ok_json("simulate", *policy, "--seed", seed, "--episode", episode)
            b = ok_json("simulate", *policy, "--seed", seed, "--episode", episode, "--primitive")
            where = f"simulate {' '.join(policy)} seed {seed} episode {episode}"
            check(a.get("total_reward") == b.get("total_reward"), f"{where}: --primitive total differs")
            check(a.get("steps") == b.get("steps"), f"{where}: --primitive step count differs")
            check(a.get("decision_count") == b.get("decision_count"), f"{where}: --primitive decisions differ")
            steps = [s for d in b.get("decisions", []) for s in d.get("steps", [])]
            check(len(steps) == b.get("steps"), f"{where}: primitive steps listed {len(steps)} != {b.get('steps')}")
            check([s["step"] for s in steps] == list(range(1, len(steps) + 1)), f"{where}: steps not numbered 1..n")
            for d in b.get("decisions", []):
                acts = {s["action"] for s in d.get("steps", [])}
                if d["choice"] == "leave":
                    check(acts <= {"leave"}, f"{where}: a leave decision took {acts}")
        # one episode of an evaluation is the simulator's episode (seed, i)
    e = ok_json("evaluate", "--threshold", "3", "--episodes", "1", "--seed", "3")
    s = ok_json("simulate", "--threshold", "3", "--seed", "3", "--episode", "0")
    check(e.get("mean") == s.get("total_reward"), "evaluate of 1 episode != simulate of episode 0")
    out = ok("simulate", "--threshold", "3", "--primitive")
    check("investigate: picture" in out and "leave: drive" in out, "simulate --primitive: no macro steps visible")
    # The label of each step of a leave says what the step did: a wait
    # lasts wait_time and, outside the solar window, does not lose charge;
    # a drive lasts a traversal time and loses charge. That also holds for
    # the step the day ends in.
    wait_time = json.loads(ok("params", "show"))["wait_time"]
    day_ending_waits = 0
    for threshold in ("9", "0"):
        for episode in range(4):
            b = ok_json("simulate", "--threshold", threshold, "--episode", str(episode), "--primitive")
            for d in b.get("decisions", []):
                before = d["state"]
                for st in d.get("steps", []):
                    after = st["state"]
                    if st["action"] == "leave":
                        waits = "waits" in st["label"]
                        where = f"simulate --threshold {threshold} --episode {episode} step {st['step']}"
                        if after["time"] > 0:
                            lasted_wait = abs(before["time"] - after["time"] - wait_time) < 1e-9
                            check(waits == lasted_wait, f"{where}: label {st['label']!r} but lasted "
                                                        f"{before['time'] - after['time']} h")
                        else:
                            # the day ends in the afternoon, outside the window
                            check(waits == (after["battery"] >= before["battery"]),
                                  f"{where}: label {st['label']!r} of the last step, battery "
                                  f"{before['battery']} -> {after['battery']}")
                            day_ending_waits += waits
                    before = after
    check(day_ending_waits > 0, "simulate --primitive: no day ending inside a leave's wait among the episodes tried")


def group_errors():
    # usage errors: exit 2
    fails(2, [], "no subcommand")
    fails(2, ["frobnicate"], "unknown subcommand", "frobnicate")
    fails(2, ["policy"], "subcommand")
    fails(2, ["policy", "frob"], "unknown subcommand")
    fails(2, ["thresholds", "--frob"], "--frob")
    fails(2, ["thresholds", "extra"], "extra")
    fails(2, ["--frob"], "--frob")
    for bad in ("0", "-5", "1e20", "abc", "1.5", "", "10000000001", "99999999999999999999999"):
        fails(2, ["thresholds", "--episodes", bad], "--episodes")
    fails(2, ["thresholds", "--episodes=-5"], "--episodes")
    fails(2, ["thresholds", "--episodes"], "--episodes")
    fails(2, ["thresholds", "--episodes", "5", "--episodes", "6"], "--episodes", "more than once")
    fails(2, ["thresholds", "extra", "more"], "unexpected argument: extra more")
    # typed options: CLI11's own readings (octal "010", hexadecimal "0x3", "1_000") are not ours
    for bad in ("0x3", "0b1", "1_0", " 3", "3 "):
        fails(2, ["evaluate", "--threshold", bad], "--threshold")
    fails(2, ["solve", "--actions", "frob"], "--actions", "macro, primitive")
    fails(2, ["sweep", "--threads", "300"], "--threads")
    fails(2, ["thresholds", "--threads", "100000"], "--threads")
    fails(2, ["thresholds", "--threads", "257"], "--threads")
    fails(2, ["thresholds", "--threads", "-1"], "--threads")
    fails(2, ["thresholds", "--seed", "18446744073709551616"], "--seed")
    fails(2, ["thresholds", "--seed", "x"], "--seed")
    fails(2, ["thresholds", "--format", "xml"], "--format", "xml")
    fails(2, ["learn", "--out", "x.json", "--format", "csv"], "--format")
    fails(2, ["thresholds", "--params", ""], "--params")
    fails(2, ["evaluate"], "--policy", "--threshold")
    fails(2, ["evaluate", "--threshold", "3", "--policy", "x.json"], "exactly one")
    fails(2, ["evaluate", "--threshold", "11"], "--threshold")
    fails(2, ["evaluate", "--threshold", "-1"], "--threshold")
    fails(2, ["compare", "--a", "threshold:3"], "--b")
    fails(2, ["compare", "--a", "threshold:3", "--b", "threshold:12"], "--b")
    fails(2, ["compare", "--a", "threshold:x", "--b", "threshold:1"], "--a")
    fails(2, ["compare", "--a", "threshold:1", "--b", "threshold:2", "--episodes", "1"], "--episodes")
    fails(2, ["compare", "--a", "threshold:1", "--b", "threshold:2", "--paired", "--welch"], "--paired")
    for bad in ("0", "1", "1.5", "x"):
        fails(2, ["compare", "--a", "threshold:1", "--b", "threshold:2", "--confidence", bad], "--confidence")
    fails(2, ["learn"], "--out")
    for opt, bad in (("--alpha", "0"), ("--alpha", "1.5"), ("--alpha", "x"), ("--epsilon", "-0.1"), ("--epsilon", "2"),
                     ("--initial-q", "nan"), ("--initial-q", "inf"), ("--time-bins", "0"), ("--time-bins", "1025"),
                     ("--episodes", "0")):
        fails(2, ["learn", "--out", "x.json", opt, bad], opt)
    for bad, needle in (("", "empty"), ("time", "KEY=N"), ("=3", "KEY=N"), ("time=3,", "KEY=N"), ("speed=3", "speed"),
                        ("time=0", "time"), ("time=1025", "time"), ("battery=x", "battery"), ("storage=6", "storage"),
                        ("difficulty=2", "difficulty"), ("difficulty=4", "difficulty"), ("time=2,time=3", "twice")):
        fails(2, ["learn", "--out", "x.json", "--abstraction", bad], "--abstraction", needle)
    fails(2, ["learn", "--out", "x.json", "--time-bins", "4", "--abstraction", "time=4"], "--abstraction", "--time-bins")
    check(not os.path.exists(os.path.join(WORK, "x.json")), "a refused learn must not write its file")
    fails(2, ["reproduce", "--learning-seeds", "0"], "--learning-seeds")
    fails(2, ["reproduce", "--learning-seeds", "1001"], "--learning-seeds")
    fails(2, ["reproduce", "--format", "csv"], "--format")
    fails(2, ["simulate"], "--threshold")
    fails(2, ["simulate", "--threshold", "3", "--episode", "-1"], "--episode")
    fails(2, ["params", "validate"], "FILE")
    fails(2, ["params", "show", "a", "b"], "b")
    fails(2, ["policy", "show"], "FILE")
    # Misspelt names: the nearest valid one is named, for every subcommand (one helper, suggest.cpp).
    fails(2, ["lern"], "unknown subcommand 'lern'; did you mean 'learn'?")
    fails(2, ["policy", "shw"], "did you mean 'policy show'?")
    fails(2, ["experiment", "lerners"], "did you mean 'experiment learners'?")
    fails(2, ["--verison"], "did you mean '--version'?")
    fails(2, ["learn", "--out", "x.json", "--episode", "5"], "unknown option '--episode'; did you mean '--episodes'?")
    fails(2, ["learn", "--out", "x.json", "--episode=5"], "did you mean '--episodes'?")
    fails(2, ["learn", "--out", "x.json", "--checkpoint", "5"], "did you mean '--checkpoint-every'?")
    fails(2, ["learn", "--out", "x.json", "--algorithm", "sarsaa"], "did you mean 'sarsa'?")
    fails(2, ["thresholds", "--format", "jsn"], "did you mean 'json'?")
    msg = fails(2, ["thresholds", "--xyzzy"], "unknown option '--xyzzy'")
    check("did you mean" not in msg, f"no suggestion for a word near no option: {msg!r}")
    for sub in ("thresholds", "evaluate", "compare --a threshold:1 --b threshold:2", "simulate", "solve", "sweep",
                "reproduce", "learn --out x.json", "experiment learners", "experiment variants", "policy show p.json",
                "params show", "params validate p.json"):
        fails(2, sub.split() + ["--quiett"], "did you mean '--quiet'?")
    # A policy spec where a file is expected names the option that takes it.
    fails(2, ["evaluate", "--policy", "threshold:3"], "--policy", "give --threshold 3")
    fails(2, ["simulate", "--policy", "threshold:4"], "--policy", "give --threshold 4")


def group_files():
    missing = os.path.join(WORK, "does-not-exist.json")
    fails(1, ["thresholds", "--params", missing], "does-not-exist.json")
    fails(1, ["params", "validate", missing], "does-not-exist.json")
    fails(1, ["params", "show", missing], "does-not-exist.json")
    fails(1, ["evaluate", "--policy", missing], "does-not-exist.json")
    fails(1, ["policy", "show", missing], "does-not-exist.json")
    fails(1, ["compare", "--a", missing, "--b", "threshold:3"], "does-not-exist.json")
    fails(1, ["simulate", "--policy", missing], "does-not-exist.json")

    bad = write("malformed.json", "{ this is not json")
    fails(1, ["params", "validate", bad], "malformed.json", "ROVER_E_PARSE")
    fails(1, ["thresholds", "--params", bad], "malformed.json")
    fails(1, ["evaluate", "--policy", bad], "malformed.json", "ROVER_E_PARSE")
    fails(1, ["policy", "show", bad], "malformed.json")
    fails(1, ["params", "validate", write("unknown-key.json", '{"no_such_parameter": 1}')], "no_such_parameter")
    fails(1, ["params", "validate", write("out-of-range.json", '{"day_length": -3}')], "day_length")
    # The range reads as a range; the unit, when there is one, stands apart.
    msg = fails(1, ["params", "validate", write("out-of-range-k.json", '{"candidate_sites": 9}')],
                "candidate_sites = 9 is outside its range [1, 8]")
    check("[1, 8] 1" not in msg and msg.rstrip().endswith("(ROVER_E_INVALID_ARGUMENT)"), f"range message: {msg!r}")
    fails(1, ["params", "validate", write("out-of-range-h.json", '{"day_length": 1e9}')], "] (unit: h)")
    # A policy or learner file given as --params is named as the wrong kind of file.
    fails(1, ["thresholds", "--params", write("a-policy.json", '{"format": "rover-mdp/policy", "version": 1, "kind": "threshold", "threshold": 3}')],
          "is a policy file", "not a parameter file")
    ok("learn", "--out", "kind-learner.json", "--episodes", "1000")
    fails(1, ["evaluate", "--threshold", "3", "--params", "kind-learner.json"], "is a learner file", "--policy")
    fails(1, ["evaluate", "--policy", write("not-a-policy.json", '{"format": "something-else", "version": 1}')],
          "not-a-policy.json")
    fails(1, ["evaluate", "--policy", write("empty.json", "")], "empty.json")

    # a policy for another model (same ranges, another fingerprint)
    other = write("other-model.json", '{"picture_energy": 0.5}')
    ok("params", "validate", other)
    path = os.path.join(WORK, "other-learner.json")
    ok("learn", "--params", other, "--out", path, "--episodes", "2000")
    ok("evaluate", "--params", other, "--policy", path, "--episodes", "100")
    fails(1, ["evaluate", "--policy", path, "--episodes", "100"], "fingerprint", "ROVER_E_MISMATCH")
    fails(1, ["policy", "show", path], "fingerprint")
    fails(1, ["compare", "--a", path, "--b", "threshold:3"], "fingerprint")
    fails(1, ["simulate", "--policy", path], "fingerprint")
    r = run("evaluate", "--policy", path, "--episodes", "100", "--allow-model-mismatch")
    check(r.returncode == 0, f"--allow-model-mismatch: exit {r.returncode} ({r.stderr!r})")
    check(len(r.stderr.splitlines()) == 1 and r.stderr.startswith("rover-mdp: warning: "),
          f"--allow-model-mismatch: expected one warning line, got {r.stderr!r}")

    # a policy for another abstraction's ranges (day length)
    longer = write("longer-day.json", '{"day_length": 10}')
    path2 = os.path.join(WORK, "other-ranges.json")
    ok("learn", "--params", longer, "--out", path2, "--episodes", "2000")
    fails(1, ["evaluate", "--policy", path2, "--episodes", "100"], "day_length")
    fails(1, ["evaluate", "--policy", path2, "--episodes", "100", "--allow-model-mismatch"], "day_length")

    # a tabular policy whose table does not fit its abstraction
    good = learner_file("good.json")
    with open(good, encoding="utf-8") as f:
        doc = json.load(f)
    doc["choices"] = doc["choices"][:10]
    doc["q"] = doc["q"][:10]
    fails(1, ["evaluate", "--policy", write("short-table.json", json.dumps(doc))], "short-table.json")

    # a threshold policy file (format of docs/formats.md) for the default model
    fp = ok_json("learn", "--out", os.path.join(WORK, "fp.json"), "--episodes", "10").get("model_fingerprint", "")
    th4 = write("threshold4.json", json.dumps({"format": "rover-mdp/policy", "version": 1, "model_fingerprint": fp,
                                               "kind": "threshold", "threshold": 4}))
    p = ok_json("policy", "show", th4)
    check(p.get("kind") == "threshold" and p.get("threshold") == 4, f"policy show of a threshold file: {p}")
    a = ok_json("evaluate", "--policy", th4, "--episodes", "1000")
    b = ok_json("evaluate", "--threshold", "4", "--episodes", "1000")
    check(a.get("mean") == b.get("mean"), "a threshold policy file evaluates differently from --threshold")
    fails(1, ["evaluate", "--policy", write("threshold11.json", json.dumps(
        {"format": "rover-mdp/policy", "version": 1, "model_fingerprint": fp, "kind": "threshold", "threshold": 11}))],
        "threshold")

    # failed writes
    fails(1, ["learn", "--out", os.path.join(WORK, "no-such-dir", "x.json"), "--episodes", "100"], "no-such-dir")
    if os.path.exists("/dev/full"):
        fails(1, ["params", "show"], "standard output", stdout_path="/dev/full")


def group_reproduce():
    j = ok_json("reproduce", "--learning-seeds", "2", "--seed", "5")
    keys(j, ["thresholds", "learned", "p_value", "thresholds_per_time_bin", "paper", "verdict", "seeds", "learning",
             "seed_plan", "difference_precise"], "reproduce json")
    th = j.get("thresholds", {})
    keys(th, ["results", "best_threshold_paper_protocol", "best_threshold_precise"], "reproduce json thresholds")
    rows = th.get("results", [])
    check([r.get("threshold") for r in rows] == list(range(10)), "reproduce json: thresholds 0..9")
    for r in rows:
        for col, n in (("paper_protocol", 500), ("precise", 100000)):
            summary_ok(r.get(col, {}), f"reproduce threshold {r.get('threshold')} {col}")
            check(r.get(col, {}).get("episodes") == n, f"reproduce threshold {r.get('threshold')} {col}: {n} episodes")
    for col, n in (("paper_protocol", 500), ("precise", 100000)):
        summary_ok(j.get("learned", {}).get(col, {}), f"reproduce learned {col}")
        check(j.get("learned", {}).get(col, {}).get("episodes") == n, f"reproduce learned {col}: {n} episodes")
    check(is_num(j.get("p_value")) and 0 <= j["p_value"] <= 1, "reproduce json: p_value in [0, 1]")
    check(len(j.get("thresholds_per_time_bin", [])) == 6, "reproduce json: 6 time bins")
    paper = j.get("paper", {})
    keys(paper, ["table2", "learned", "p_value", "best_threshold"], "reproduce json paper")
    check(len(paper.get("table2", [])) == 10, "reproduce json paper: 10 rows")
    check(paper.get("learned", {}).get("mean") == 148.4 and paper.get("learned", {}).get("sd") == 27.3,
          "reproduce json paper: learned 148.4 / 27.3 (paper)")
    check(paper.get("p_value") == 0.023 and paper.get("best_threshold") == 3, "reproduce json paper: p 0.023, threshold 3")
    seeds = j.get("seeds", {})
    keys(seeds, ["results", "median_difference", "min_difference", "fraction_p_below_0_05"], "reproduce json seeds")
    res = seeds.get("results", [])
    check([s.get("seed") for s in res] == [5, 6], "reproduce json seeds: seeds 5, 6")
    for s in res:
        keys(s, ["seed", "learned_mean", "difference", "p_value", "thresholds_per_time_bin"], "reproduce json seed")
    if len(res) == 2:
        d = sorted(s["difference"] for s in res)
        check(abs(seeds["median_difference"] - (d[0] + d[1]) / 2) < 1e-9, "reproduce json: median difference")
        check(seeds["min_difference"] == d[0], "reproduce json: min difference")
        check(res[0]["learned_mean"] == j["learned"]["precise"]["mean"], "reproduce json: seed S is the main learned figure")
    verdict = j.get("verdict", "")
    check(verdict.startswith("learned policy "), f"reproduce verdict: {verdict!r}")
    check("\n" not in verdict, "reproduce verdict must be one line")

    # the documented seed plan, checked against the other subcommands
    if len(rows) == 10:
        k = th["best_threshold_paper_protocol"]
        e = ok_json("evaluate", "--threshold", str(k), "--episodes", "500", "--seed", str(5 + 1000 + k))
        check(e.get("mean") == rows[k]["paper_protocol"]["mean"], "reproduce: threshold k 500 column is not seed S+1000+k")
        e = ok_json("evaluate", "--threshold", "2", "--episodes", "100000", "--seed", str(5 + 2000 + 2))
        check(e.get("mean") == rows[2]["precise"]["mean"], "reproduce: threshold k precise column is not seed S+2000+k")
        path = os.path.join(WORK, "reproduce-learner.json")
        ok("learn", "--out", path, "--seed", "6")
        e = ok_json("evaluate", "--policy", path, "--episodes", "500", "--seed", str(5 + 3000 + 1))
        check(e.get("mean") == res[1]["learned_mean_paper_protocol"] if len(res) == 2 else False,
              "reproduce: learning seed S+1 evaluated on seed S+3001 differs from learn + evaluate")
        p = ok_json("policy", "show", path)
        check(len(res) == 2 and p.get("thresholds_per_time_bin") == res[1]["thresholds_per_time_bin"],
              "reproduce: thresholds per time bin differ from learn + policy show")
    # against the optimum: the figures are those of the other parts and of solve (seeds S+5000, S+6000)
    opt = j.get("optimum", {})
    keys(opt, ["available", "grid", "episodes", "best_threshold", "learned", "macro", "primitive"], "reproduce optimum")
    if opt.get("available") and len(rows) == 10:
        bp = th["best_threshold_precise"]
        check(opt["best_threshold"].get("threshold") == bp and opt["best_threshold"].get("mean") == rows[bp]["precise"]["mean"],
              "reproduce optimum: best threshold is not the precise column's best")
        check(opt["learned"].get("mean") == j["learned"]["precise"]["mean"], "reproduce optimum: learned figure differs")
        ref = opt["primitive"].get("upper", 0)
        for part, seed in (("macro", 5 + 5000), ("primitive", 5 + 6000)):
            b = opt[part]
            keys(b, ["lower", "upper", "upper_fraction_of_primitive_upper", "seconds"], f"reproduce optimum {part}")
            summary_ok(b.get("lower", {}), f"reproduce optimum {part} lower")
            check(b["lower"].get("seed") == seed, f"reproduce optimum {part}: seed {b['lower'].get('seed')}, expected {seed}")
            check(is_num(b.get("upper")) and b["lower"].get("mean", 1e9) <= b["upper"],
                  f"reproduce optimum {part}: lower above upper: {b}")
            check(abs(b["lower"].get("fraction_of_primitive_upper", -1) - b["lower"]["mean"] / ref) < 1e-12,
                  f"reproduce optimum {part}: fraction is not mean / primitive upper")
        # each figure as an interval of the optimum: mean / primitive upper to mean / primitive lower
        plo = opt["primitive"]["lower"]["mean"]
        for name in ("best_threshold", "learned"):
            iv = opt[name].get("fraction_of_optimum") or [0, 0]
            m = opt[name]["mean"]
            check(abs(iv[0] - m / ref) < 1e-12 and abs(iv[1] - m / plo) < 1e-12 and iv[0] <= iv[1],
                  f"reproduce optimum {name}: interval {iv}")
        mi = opt["macro"].get("optimum_fraction_of_optimum") or [0, 0]
        check(abs(mi[0] - opt["macro"]["lower"]["mean"] / ref) < 1e-12
              and abs(mi[1] - min(1.0, opt["macro"]["upper"] / plo)) < 1e-12,
              f"reproduce optimum macro: the macro optimum's interval {mi}")
        s = ok_json("solve", "--actions", "macro", "--episodes", "100000", "--seed", str(5 + 5000))
        check(s.get("upper") == opt["macro"]["upper"] and s.get("lower", {}).get("mean") == opt["macro"]["lower"]["mean"],
              "reproduce optimum: macro bracket differs from solve --actions macro --seed S+5000")
    else:
        check(False, f"reproduce optimum not available: {opt}")
    # the table output, and the verdict as its last line
    out = ok("reproduce")
    check("Table 2" in out and "verdict: learned policy" in out.splitlines()[-1], "reproduce table: no Table 2 or verdict")
    check("Against the optimum" in out and "primitive optimum, lower bound" in out, "reproduce table: no optimum section")
    check(re.search(r"macro optimum lies in \[[0-9.]+, [0-9.]+\]: [0-9.]+ to [0-9.]+% of the optimum", out) is not None,
          "reproduce table: no interval of the macro optimum")


def group_solve():
    coarse = ["--time-step", "0.1", "--battery-step", "0.4", "--episodes", "2000"]
    for actions in ("macro", "primitive"):
        where = f"solve --actions {actions}"
        path = os.path.join(WORK, f"{actions}.pol")
        j = ok_json("solve", "--actions", actions, *coarse, "--out", path)
        keys(j, ["actions", "grid", "upper", "lower", "seconds", "memory_bytes"], where)
        check(j.get("actions") == actions, f"{where}: actions {j.get('actions')!r}")
        keys(j.get("grid", {}), ["time_step", "battery_step"], where + " grid")
        check(j.get("grid", {}).get("time_step") == 0.1 and j.get("grid", {}).get("battery_step") == 0.4,
              f"{where}: grid steps {j.get('grid')}")
        lo = j.get("lower", {})
        summary_ok(lo, where + " lower")
        keys(lo, ["episodes"], where + " lower")
        check(lo.get("episodes") == 2000, f"{where}: lower.episodes {lo.get('episodes')}")
        check(is_num(j.get("upper")) and j["upper"] >= lo["mean"] - 3 * lo["se"], f"{where}: upper below lower: {j}")
        check(is_num(j.get("seconds")) and j.get("memory_bytes", 0) > 0, f"{where}: seconds/memory_bytes: {j}")
        # the lower bound is the lookahead policy's, on the reserved seed, its pass no finer than the solve's cells
        la = j.get("lookahead") or {}
        check(lo.get("policy") == "lookahead" and lo.get("seed") == 2501, f"{where}: lower policy/seed {lo}")
        check(la.get("time_step", 0) >= 0.1 - 1e-12 and la.get("battery_step", 0) >= 0.4 - 1e-12
              and la.get("memory_bytes", 0) > 0, f"{where}: lookahead {la}")
        # the saved (stored-choice) policy is the solve's own: evaluate on the lower bound's episodes differs
        e = ok_json("evaluate", "--policy", path, "--episodes", "2000", "--seed", "2501")
        check(is_num(e.get("mean")) and e.get("mean") != lo.get("mean"), f"{where}: evaluate {e} vs lower {lo}")
        # thread count does not matter
        j1 = ok_json("solve", "--actions", actions, *coarse, "--threads", "1")
        j2 = ok_json("solve", "--actions", actions, *coarse, "--threads", "2")
        check(j1.get("upper") == j2.get("upper") == j.get("upper") and j1.get("lower") == j2.get("lower"),
              f"{where}: 1 and 2 threads differ: {j1.get('upper')} {j2.get('upper')}")
        c = ok_json("compare", "--a", path, "--b", "threshold:5", "--episodes", "500")
        check(is_num(c.get("difference")), f"{where}: compare with a solver policy: {c}")
        p = ok_json("policy", "show", path)
        check(p.get("kind") == "solver" and p.get("actions") == actions and p.get("upper") == j.get("upper"),
              f"{where}: policy show: {p}")
        check("solver policy" in ok("policy", "show", path), f"{where}: policy show table")
        s = ok_json("simulate", "--policy", path, "--seed", "1", "--episode", "0")
        e1 = ok_json("evaluate", "--policy", path, "--episodes", "1", "--seed", "1")
        check(s.get("total_reward") == e1.get("mean"), f"{where}: simulate total {s.get('total_reward')} != evaluate {e1.get('mean')}")
        if actions == "primitive":
            trace = s.get("steps_trace", [])
            check(len(trace) == s.get("steps") and trace and trace[0].get("action") in ("leave", "picture", "spectrometer", "wait"),
                  f"{where}: simulate trace {str(s)[:200]}")
        out = ok("solve", "--actions", actions, *coarse)
        check("upper bound" in out and "lower bound" in out, f"{where}: table output")
    # refusals
    for bad in ("0", "-1", "nan", "inf", "x"):
        fails(2, ["solve", "--time-step", bad], "--time-step")
        fails(2, ["solve", "--battery-step", bad], "--battery-step")
    fails(2, ["solve", "--actions", "both"], "--actions")
    fails(1, ["solve", "--time-step", "0.2"], "shortest action duration")
    fails(1, ["solve", "--time-step", "0.001", "--battery-step", "0.001"], "MB", "coarser")
    fails(1, ["solve", "--time-step", "0.1", "--battery-step", "0.4", "--memory-limit", "1"], "MB")
    fails(2, ["solve", "--memory-limit", "0"], "--memory-limit")
    # the export: a coarse grid's MDP, refused for the macro set and for a fine grid
    path = os.path.join(WORK, "mdp.txt")
    j = ok_json("solve", "--time-step", "0.1", "--battery-step", "5", "--episodes", "10", "--params",
                write("small.json", '{"day_length": 1, "storage_capacity": 1}'), "--export", path)
    with open(path) as f:
        head = [next(f) for _ in range(6)]
    check(head[1].startswith("format rover-mdp/optimistic-mdp 1") and j.get("export") == path, f"solve --export: {head}")
    fails(1, ["solve", "--actions", "macro", "--time-step", "0.1", "--battery-step", "5", "--export", path], "primitive")
    fails(1, ["solve", "--export", path], "coarser")



def is_sanitized():
    """ASan and TSan reserve terabytes of address space: no RLIMIT_AS runs."""
    try:
        with open(BIN, "rb") as f:
            data = f.read()
        lib = os.path.join(os.path.dirname(BIN), "..", "librover-mdp.so")
        if os.path.exists(lib):
            with open(lib, "rb") as f:
                data += f.read()
    except OSError:
        return False
    return b"__asan_init" in data or b"__tsan_init" in data


def run_limited(args, limit_bytes, stdout=subprocess.DEVNULL, timeout=120):
    """Runs the command under RLIMIT_AS; returns (returncode, stderr)."""
    import resource

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (limit_bytes, limit_bytes))

    r = subprocess.run([BIN, *args], stdout=stdout, stderr=subprocess.PIPE, cwd=WORK, preexec_fn=limit,
                       timeout=timeout)
    return r.returncode, r.stderr.decode("utf-8", "replace")


def no_raw_controls(text, where):
    bad = [c for c in text if (ord(c) < 0x20 and c not in "\n") or 0x7f <= ord(c) < 0xa0]
    check(not bad, f"{where}: raw control characters in the output: {text!r}")


def group_hardening():
    """docs/hardening.md, round two: one check per defect and per other place of the same class."""
    # --- 1. out of memory: an error, never an abort; the parse's memory bounded
    objs = os.path.join(WORK, "objs.json")
    with open(objs, "w") as f:
        f.write("[" + ",".join(["{}"] * (16 * 1024 * 1024 // 3 - 1)) + "]")
    pairs = os.path.join(WORK, "pairs.json")
    with open(pairs, "w") as f:
        f.write("[" + ",".join(["[0,0]"] * (16 * 1024 * 1024 // 6 - 1)) + "]")
    fails(1, ["params", "validate", objs], "more arrays and objects than values")
    if not is_sanitized():
        rc, err = run_limited(["params", "validate", objs], 300_000 * 1024)
        check(rc == 1 and "more arrays and objects" in err, f"params validate of 16 MiB of {{}} under 300 MB: {rc} {err!r}")
        # an accepted shape whose tree needs a few hundred MB: refused or out of memory at every limit, never killed
        for mb in (40, 160):
            rc, err = run_limited(["params", "validate", pairs], mb * 1024 * 1024)
            check(rc == 1 and err.startswith("rover-mdp: error: ") and ("out of memory" in err or "object" in err),
                  f"params validate of 16 MiB of pairs under {mb} MB: exit {rc}, {err!r}")
    # --- duplicate keys
    dup = write("dup.json", '{"day_length": 12, "day_length": 13}')
    fails(1, ["params", "validate", dup], 'duplicate key "day_length"')

    # --- 2. a device or FIFO is never replaced; every --out checks it before the work
    fifo = os.path.join(WORK, "fifo")
    if os.path.exists(fifo):
        os.unlink(fifo)
    os.mkfifo(fifo)
    fails(1, ["learn", "--out", fifo, "--episodes", "10"], "is a FIFO", "regular file")
    fails(1, ["calibrate", "--out", fifo, "--episodes", "10", "--iterations", "1"], "is a FIFO")
    check(os.path.exists(fifo) and not os.path.isfile(fifo), "the FIFO was replaced")
    link = os.path.join(WORK, "null-link")
    if os.path.lexists(link):
        os.unlink(link)
    os.symlink("/dev/null", link)
    fails(1, ["learn", "--out", link, "--episodes", "10"], "symlink to a character device")
    check(os.path.islink(link), "the symlink to /dev/null was replaced")
    check(os.path.exists("/dev/null") and not os.path.isfile("/dev/null"), "/dev/null damaged")
    fails(1, ["learn", "--out", WORK, "--episodes", "10"], "is a directory")

    # --- 5. the destination is checked before the work (fast even for 10^10 episodes)
    import time
    for args in (["learn", "--out", "/nonexistent/x", "--episodes", "1e10"],
                 ["calibrate", "--out", "/nonexistent/x", "--episodes", "1e9", "--iterations", "1000"]):
        t0 = time.monotonic()
        try:
            r = subprocess.run([BIN, *args], capture_output=True, text=True, cwd=WORK, timeout=60)
            check(r.returncode == 1 and "/nonexistent" in r.stderr and "nothing was run" in r.stderr,
                  f"rover-mdp {' '.join(args)}: exit {r.returncode}, {r.stderr!r}")
        except subprocess.TimeoutExpired:
            check(False, f"rover-mdp {' '.join(args)}: still working after 60 s: the check comes after the work")
        check(time.monotonic() - t0 < 20, f"rover-mdp {' '.join(args)}: the check came after the work")

    # --- 3. names are bytes: JSON output stays valid, messages escape them
    bad = os.path.join(WORK, "bad\xff\x1b.json").encode("utf-8", "surrogateescape") if False else \
        os.fsencode(WORK) + b"/bad\xff\x1b.json"
    r = subprocess.run([BIN, "learn", "--out", bad, "--episodes", "50", "--format", "json"], capture_output=True, cwd=WORK)
    check(r.returncode == 0, f"learn --out bad\\xff: exit {r.returncode} {r.stderr!r}")
    try:
        j = json.loads(r.stdout.decode("utf-8"))
        check(j.get("out", "").endswith("/bad\\xff\\x1b.json"), f"learn json: out is {j.get('out')!r}")
    except ValueError as e:
        check(False, f"learn --out bad\\xff --format json: invalid JSON or UTF-8 ({e})")
    for args in (["evaluate", "--policy", bad, "--episodes", "10"], ["policy", "show", bad],
                 ["simulate", "--policy", bad], ["compare", "--a", bad, "--b", "threshold:3", "--episodes", "10"]):
        for fmt in ("json", "table"):
            r = subprocess.run([BIN, *args, "--format", fmt], capture_output=True, cwd=WORK)
            name = " ".join(a if isinstance(a, str) else "BAD" for a in args) + " --format " + fmt
            check(r.returncode == 0, f"{name}: exit {r.returncode} {r.stderr!r}")
            try:
                text = r.stdout.decode("utf-8")
                no_raw_controls(text, name)
                shown = "bad\\\\xff\\\\x1b.json" if fmt == "json" else "bad\\xff\\x1b.json"
                check(shown in text, f"{name}: the name is not shown escaped")
                if fmt == "json":
                    json.loads(text)
            except ValueError as e:
                check(False, f"{name}: invalid JSON or UTF-8 ({e})")
    badparams = os.fsencode(WORK) + b"/params\xff\x1b.json"
    subprocess.run([BIN, "params", "show", "--format", "json"], stdout=open(badparams, "wb"), cwd=WORK)
    for args in (["thresholds", "--params", badparams, "--episodes", "20"], ["params", "show", badparams],
                 ["params", "validate", badparams]):
        for fmt in (["--format", "json"], []):
            if args[1] == "validate" and fmt:
                continue
            r = subprocess.run([BIN, *args, *fmt], capture_output=True, cwd=WORK)
            name = f"{args[0]} {args[1]} PARAMS\\xff {fmt}"
            check(r.returncode == 0, f"{name}: exit {r.returncode} {r.stderr!r}")
            try:
                text = r.stdout.decode("utf-8")
                no_raw_controls(text, name)
                if fmt:
                    json.loads(text)
            except ValueError as e:
                check(False, f"{name}: invalid JSON or UTF-8 ({e})")
    r = subprocess.run([BIN, "params", "validate", os.fsencode(WORK) + b"/missing\xff\x1b[31m.json"], capture_output=True)
    err = r.stderr.decode("utf-8", "replace")
    check(r.returncode == 1 and "missing\\xff\\x1b[31m.json" in err, f"missing file: {err!r}")
    no_raw_controls(err, "missing file message")

    # --- 4. long names: the temporary fits; no temporary left; "/tmp" is not a file
    long_name = os.path.join(WORK, "a" * 250)
    ok("learn", "--out", long_name, "--episodes", "10")
    check(os.path.isfile(long_name), "learn --out <250-byte name>: no file")
    left = [n for n in os.listdir(WORK) if n.startswith(".rover-tmp.")]
    check(not left, f"temporaries left behind: {left}")

    # --- 6. terminal escapes in input are escaped in every message
    esc = write("esc.json", '{"\\u001b]0;PWNED\\u0007": 1}')
    err = fails(1, ["params", "validate", esc], "\\x1b]0;PWNED\\x07")
    no_raw_controls(err, "params key message")
    pol = write("escpol.json", '{"format": "\\u001b[2J", "version": 1}')
    err = fails(1, ["policy", "show", pol], "\\x1b[2J")
    no_raw_controls(err, "policy format message")
    for args in (["learn", "--out", "x.json", "--episodes", "\x1b[31m"], ["evaluate", "--threshold", "3", "--format", "\x1b]0;x\x07"],
                 ["evaluate", "--threshold", "3", "--alpha\x1b[31m"], ["\x1b]0;x\x07"]):
        r = run(*args)
        check(r.returncode == 2, f"{args!r}: exit {r.returncode}")
        no_raw_controls(r.stderr, f"usage message of {args!r}")

    # --- 7. an extreme legal parameter set: simulate streams, memory stays small
    extreme = write("extreme.json", json.dumps({
        "day_length": 100, "picture_time_min": 0.001, "picture_time_max": 0.001, "spectrometer_time_min": 0.001,
        "spectrometer_time_max": 0.001, "wait_time": 0.001, "traverse_time_min": 0.001, "traverse_time_max": 0.001,
        "spectrometer_success_easy": 0, "spectrometer_success_medium": 0, "spectrometer_success_hard": 0}))
    if not is_sanitized():
        for fmt in ("json", "table"):
            rc, err = run_limited(["simulate", "--params", extreme, "--threshold", "0", "--primitive", "--format", fmt],
                                  120 * 1024 * 1024)
            check(rc == 0, f"simulate --primitive of the extreme set under 120 MB ({fmt}): exit {rc} {err!r}")
    out = os.path.join(WORK, "extreme-trace.json")
    r = run("simulate", "--params", extreme, "--threshold", "0", "--primitive", "--format", "json", stdout_path=out)
    check(r.returncode == 0, f"simulate extreme json: exit {r.returncode}")
    with open(out) as f:
        j = json.load(f)
    listed = sum(len(d.get("steps", [])) for d in j["decisions"])
    check(listed == j["steps"] and j["steps"] > 50000, f"simulate extreme: {listed} steps listed, {j['steps']} counted")
    os.unlink(out)

    # --- 8. threads that cannot be created: fewer threads, same result
    if not is_sanitized():
        ref = ok_json("evaluate", "--threshold", "3", "--episodes", "50000", "--threads", "1")
        r = subprocess.run([BIN, "evaluate", "--threshold", "3", "--threads", "256", "--episodes", "50000", "--format", "json"],
                           capture_output=True, text=True, cwd=WORK, preexec_fn=lambda: __import__("resource").setrlimit(
                               __import__("resource").RLIMIT_AS, (100_000 * 1024, 100_000 * 1024)))
        check(r.returncode == 0, f"evaluate --threads 256 under 100 MB: exit {r.returncode} {r.stderr!r}")
        if r.returncode == 0:
            check(json.loads(r.stdout).get("mean") == ref.get("mean"), "evaluate with fewer threads than asked: other result")

    # --- 10. messages that mislead
    ok("learn", "--out", os.path.join(WORK, "tiny-alpha.json"), "--episodes", "10", "--alpha", "1e-320")
    fails(2, ["learn", "--out", "x.json", "--alpha", "1e-400"], "outside the allowed range")
    fails(2, ["learn", "--out", "x.json", "--alpha", "1e400"], "not a finite number")
    ok("learn", "--out", os.path.join(WORK, "tiny-q.json"), "--episodes", "10", "--initial-q", "-4e-320")
    lf = learner_file("choices.json")
    with open(lf) as f:
        doc = json.load(f)
    doc["choices"][0] = 1 - doc["choices"][0]
    with open(lf, "w") as f:
        json.dump(doc, f)
    fails(1, ["policy", "show", lf], "disagrees with q")

    # --- 11. a reward-free model: degenerate tests reported, everything printed
    zero = write("zero.json", json.dumps({k: 0 for k in [
        "reward_pictures1_spectrometer0", "reward_pictures2_spectrometer0", "reward_pictures0_spectrometer1",
        "reward_pictures1_spectrometer1", "reward_pictures2_spectrometer1"]}))
    for welch in ([], ["--welch"]):
        j = ok_json("compare", "--params", zero, "--a", "threshold:3", "--b", "threshold:5", "--episodes", "100", *welch)
        check(j.get("t") is None and j.get("p_value") == 1 and "zero variance" in j.get("note", ""),
              f"compare {welch} on a reward-free model: {j}")
        out_t = ok("compare", "--params", zero, "--a", "threshold:3", "--b", "threshold:5", "--episodes", "100", *welch)
        check("zero variance" in out_t and "overflow" not in out_t, f"compare table {welch}: {out_t!r}")
    out_r = ok("reproduce", "--params", zero)
    check("Table 2" in out_r and "zero variance" in out_r and out_r.splitlines()[-1].startswith("verdict: "),
          f"reproduce on a reward-free model: {out_r[-400:]!r}")


def group_variants():
    """experiment variants (a smoke run) and the variants through thresholds."""
    # solve --belief-runs: the cap of the hidden difficulty's belief, in the JSON only when it applies
    hidden = write("hidden.json", json.dumps({"hidden_difficulty": 1}))
    coarse = ["solve", "--actions", "macro", "--time-step", "0.1", "--battery-step", "1", "--episodes", "50"]
    h1 = ok_json(*coarse, "--params", hidden, "--belief-runs", "1")
    h6 = ok_json(*coarse, "--params", hidden)
    check(h1.get("belief_runs") == 1 and h6.get("belief_runs") == 6 and h1.get("upper") != h6.get("upper"),
          f"solve --belief-runs: {h1.get('belief_runs')} {h6.get('belief_runs')} {h1.get('upper')} {h6.get('upper')}")
    check("belief_runs" not in ok_json(*coarse, "--belief-runs", "3"), "solve of the base model reports belief_runs")
    fails(2, [*coarse, "--belief-runs", "0"], "--belief-runs")
    # solve --precision: a preset grid per action set, the steps given override it
    fine = ok_json("solve", "--actions", "macro", "--precision", "fine", "--battery-step", "1", "--time-step", "0.1",
                   "--episodes", "50")
    check(fine.get("grid", {}).get("time_step") == 0.1 and fine.get("grid", {}).get("battery_step") == 1,
          f"solve --precision fine with steps: {fine.get('grid')}")
    fails(1, ["solve", "--actions", "macro", "--precision", "fine", "--memory-limit", "1"], "753 MB")
    fails(1, ["solve", "--actions", "macro", "--precision", "fine", "--battery-step", "1", "--memory-limit", "1"],
          "18 MB")
    fails(2, ["solve", "--precision", "finest"], "--precision")
    # a policy file that cannot fit is refused before the solve, and nothing is written
    too_big = os.path.join(WORK, "fine.pol")
    fails(1, ["solve", "--actions", "macro", "--precision", "fine", "--out", too_big], "policy file", "MB")
    check(not os.path.exists(too_big), "solve --out of a fine grid wrote a file")
    small = ["experiment", "variants", "--candidates", "1,2", "--episodes", "500", "--learn-episodes", "3000",
             "--time-step", "0.1", "--battery-step", "0.4"]
    j = ok_json(*small)
    keys(j, ["model_fingerprint", "cells", "value_of_choice", "value_of_information", "evaluation_seed"], "variants")
    cells = j.get("cells", [])
    check([(c.get("candidate_sites"), c.get("difficulty")) for c in cells]
          == [(1, "observed"), (1, "hidden"), (2, "observed"), (2, "hidden")], f"variants cells: {cells}")
    for c in cells:
        where = f"variants K={c.get('candidate_sites')} {c.get('difficulty')}"
        summary_ok(c.get("best_threshold", {}), where + " best_threshold")
        summary_ok(c.get("mc_learner", {}), where + " mc_learner")
        summary_ok(c.get("primitive_learner", {}), where + " primitive_learner")
        check(c.get("primitive_learner", {}).get("learner") == "mc-primitive(time=12,battery=4,difficulty=3,epsilon=0.1)",
              f"{where}: primitive_learner {c.get('primitive_learner')}")
        check(c.get("best_threshold", {}).get("threshold") in range(10), f"{where}: threshold")
        check(c.get("solver") is not None, f"{where}: solver {c.get('solver')}")
        sv = c.get("solver") or {"upper": math.inf, "lower": {"mean": 0, "se": 0}}
        check(sv["upper"] >= sv["lower"]["mean"] - 3 * sv["lower"]["se"], f"{where}: upper below lower: {sv}")
        for policy in ("best_threshold", "mc_learner"):
            s = c.get(policy, {})
            check(sv["upper"] >= s.get("mean", 0) - 4 * s.get("se", 0), f"{where}: {policy} above the upper bound")
            iv = s.get("fraction_of_optimum") or [0, 0]
            check(math.isclose(iv[0], s.get("mean", 0) / sv["upper"], rel_tol=1e-12) and iv[0] <= iv[1] <= 1 + 1e-12,
                  f"{where}: {policy} interval of the optimum {iv}")
        # the lower bound: the lookahead where it covers the cell (the base model), on the reserved seed
        base = c.get("candidate_sites") == 1 and c.get("difficulty") == "observed"
        check(sv["lower"].get("seed") == 2501 and sv["lower"].get("policy") == ("lookahead" if base else "stored-choice"),
              f"{where}: solver lower {sv['lower']}")
    # the differences are those of the best policies found in the cells
    def found(k, d):
        c = next(c for c in cells if c["candidate_sites"] == k and c["difficulty"] == d)
        vals = [c["best_threshold"]["mean"], c["mc_learner"]["mean"]] + ([c["solver"]["lower"]["mean"]] if c["solver"] else [])
        return max(vals)
    for v in j.get("value_of_information", []):
        k = v["candidate_sites"]
        check(math.isclose(v["difference"], found(k, "observed") - found(k, "hidden"), abs_tol=1e-9),
              f"value of information K={k}: {v}")
        check(v["lower_bound"] >= 0 and v["upper_bound"] is not None and v["upper_bound"] >= v["lower_bound"],
              f"value of information bounds: {v}")
    for v in j.get("value_of_choice", []):
        d = v["difficulty"]
        check(math.isclose(v["difference"], found(2, d) - found(1, d), abs_tol=1e-9), f"value of choice: {v}")
    # thread independence
    j2 = ok_json(*small, "--threads", "2")
    check(j2.get("cells") == cells, "experiment variants: 2 threads differ from the default")
    table = ok(*small, "--no-solver")
    check("value of choice" in table and "value of information" in table and "--no-solver" in table,
          f"experiment variants table: {table!r}")
    # a model the macro solver does not cover (a spectrometer run limit): the cell says why
    runs = write("runs.json", json.dumps({"investigate_max_spectrometer_runs": 2}))
    jr = ok_json("experiment", "variants", "--candidates", "2", "--episodes", "200", "--learn-episodes", "1000",
                 "--time-step", "0.1", "--battery-step", "0.4", "--params", runs)
    for c in jr.get("cells", []):
        check(c.get("solver") is None and "investigate_max_spectrometer_runs" in c.get("solver_refused", ""),
              f"variants with a run limit: {c}")
    # a correlated importance is covered
    rho = write("rho.json", json.dumps({"candidate_importance_correlation": 0.5}))
    jr = ok_json("experiment", "variants", "--candidates", "2", "--episodes", "200", "--learn-episodes", "1000",
                 "--time-step", "0.1", "--battery-step", "0.4", "--params", rho)
    for c in jr.get("cells", []):
        check(c.get("solver") is not None, f"variants with a correlation: {c}")
    # solve on the variants: more candidates cannot lower the bound, hiding the difficulty cannot raise it
    coarse = ["solve", "--actions", "macro", "--time-step", "0.1", "--battery-step", "0.4", "--episodes", "200"]
    ups = {}
    for name, params in (("base", {}), ("k2", {"candidate_sites": 2}), ("hidden", {"hidden_difficulty": 1})):
        ups[name] = ok_json(*coarse, "--params", write(name + ".json", json.dumps(params)))["upper"]
    check(ups["k2"] >= ups["base"] >= ups["hidden"], f"solve on the variants: uppers {ups}")
    fails(2, ["experiment", "variants", "--candidates", "9"], "--candidates")
    fails(2, ["experiment", "variants", "--candidates", "0,2"], "--candidates")
    fails(2, ["experiment"], "experiment")
    # thresholds on a variant model, and the fingerprint of a variant
    path = write("k4.json", json.dumps({"candidate_sites": 4, "hidden_difficulty": 1}))
    t = ok_json("thresholds", "--params", path, "--episodes", "500")
    d = ok_json("thresholds", "--episodes", "500")
    check(t.get("model_fingerprint") != d.get("model_fingerprint") and len(t.get("results", [])) == 10,
          f"thresholds on a variant: {str(t)[:300]}")
    best = lambda r: max(x["mean"] for x in r.get("results", [{"mean": 0}]))
    check(best(t) > best(d), "four candidate sites earn more than one")


GROUPS = {"help": group_help, "success": group_success, "json": group_json, "errors": group_errors,
          "files": group_files, "simulate": group_simulate, "reproduce": group_reproduce, "solve": group_solve,
          "hardening": group_hardening, "variants": group_variants}

if __name__ == "__main__":
    GROUPS[GROUP]()
    print(f"{GROUP}: {len(failures)} failure(s)")
    sys.exit(1 if failures else 0)
