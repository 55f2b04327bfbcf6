#!/usr/bin/python3
"""Tests of `rover-mdp sweep` and rover-mdp-sweep-mpi (docs/sweep.md).

Usage: test_sweep.py ROVER_MDP SWEEP_MPI_OR_EMPTY MPIEXEC_OR_EMPTY WORKDIR GROUP
Groups: run (results, summary, status, resume, threads; the learners grid
of examples/sweeps with the solver's bracket), errors (bad sweep files
refused with their position), kill (SIGKILL and resume, torn line,
interrupted merge), mpi (mpirun -n 2 equals one process; kill a rank and
resume), harden (hostile sweep files and result folders: deep nesting,
duplicate keys, /dev/zero, 10^9 cells, symlinks and FIFOs planted in DIR, a
full file system).
"""
import csv
import json
import os
import re
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time

CLI, MPI, MPIEXEC, WORK, GROUP = sys.argv[1:6]
TIMING = {"seconds"}
EXAMPLES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "sweeps")
ALGORITHMS = ["mc", "mc-every", "q", "sarsa", "hierarchical"]

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def run(args, ok=True, env=None):
    r = subprocess.run(args, capture_output=True, text=True, env=env, timeout=600)
    if ok and r.returncode != 0:
        raise SystemExit(f"{args} failed ({r.returncode}): {r.stdout}{r.stderr}")
    return r


def write_spec(path, spec):
    with open(path, "w", encoding="utf-8") as f:
        json.dump(spec, f, indent=1)
    return path


def lines_of(folder, timing=False):
    """results.jsonl as a set of lines, timing fields aside; also checks its shape."""
    with open(os.path.join(folder, "results.jsonl"), "rb") as f:
        data = f.read()
    check(data == b"" or data.endswith(b"\n"), f"{folder}: results.jsonl ends with a newline")
    out = []
    for raw in data.decode().splitlines():
        j = json.loads(raw)
        if not timing:
            for k in TIMING:
                j.pop(k, None)
        out.append(json.dumps(j, sort_keys=True))
    check(len(out) == len(set(out)), f"{folder}: no duplicated line")
    cells = [json.loads(x)["cell"] for x in out]
    check(len(cells) == len(set(cells)), f"{folder}: each cell once")
    return set(out)


def fresh(name):
    d = os.path.join(WORK, name)
    shutil.rmtree(d, ignore_errors=True)
    return d


# A small grid: 2 x 2 parameter values, 3 policies (one learned), 3 seeds = 36 cells.
SMALL = {
    "format": "rover-mdp/sweep",
    "version": 1,
    "name": "test grid",
    "params": {"battery_capacity": [10, 12], "day_length": [10, 12]},
    "policies": ["threshold:3", {"threshold": 6}, {"learn": {"episodes": 2000, "time_bins": 3}}],
    "seeds": [1, 2, 3],
    "episodes": 400,
}


def group_run():
    os.makedirs(WORK, exist_ok=True)
    spec = write_spec(os.path.join(WORK, "small.json"), SMALL)
    d1 = fresh("run-1")
    r = run([CLI, "sweep", spec, "--out", d1, "--threads", "1"])
    check("36/36 cells done (36 this run)" in r.stdout, f"first run reports 36 cells: {r.stdout!r}")
    a = lines_of(d1)
    check(len(a) == 36, f"36 lines, got {len(a)}")
    first = json.loads(sorted(a)[0])
    for k in ("cell", "params", "policy", "seed", "mean", "sd", "se", "episodes"):
        check(k in first, f"line has {k}")
    # Cell index order (docs/sweep.md): seeds fastest, then policies, then the last parameter.
    by_cell = {json.loads(x)["cell"]: json.loads(x) for x in a}
    c = by_cell[3 * 3 * 1 + 3 * 2 + 1]  # combo 1 (battery 10, day 12), policy 2, seed index 1
    check(c["params"] == {"battery_capacity": 10, "day_length": 12}, f"cell 16 params: {c['params']}")
    check(c["policy_index"] == 2 and c["seed"] == 2, f"cell 16 policy/seed: {c['policy_index']} {c['seed']}")

    # Threads do not change any cell.
    d2 = fresh("run-2")
    run([CLI, "sweep", spec, "--out", d2, "--threads", "2"])
    check(lines_of(d2) == a, "--threads 2 gives the same lines as --threads 1")

    # A cell equals the same evaluation done by `rover-mdp evaluate`.
    t = [json.loads(x) for x in a if json.loads(x)["cell"] == 0][0]
    with open(os.path.join(WORK, "p0.json"), "w") as f:
        json.dump({"format": "rover-mdp/params", "version": 1, "battery_capacity": 10, "day_length": 10}, f)
    r = run([CLI, "evaluate", "--params", os.path.join(WORK, "p0.json"), "--threshold", "3",
             "--episodes", "400", "--seed", "1", "--format", "json"])
    ev = json.loads(r.stdout)
    mean = ev["mean"] if "mean" in ev else ev["summary"]["mean"]
    check(mean == t["mean"], f"cell 0 mean {t['mean']} equals `evaluate` {mean}")

    # Resume: nothing left to do, lines unchanged (timing included).
    before = lines_of(d1, timing=True)
    r = run([CLI, "sweep", spec, "--out", d1])
    check("(0 this run)" in r.stdout, f"second run does nothing: {r.stdout!r}")
    check(lines_of(d1, timing=True) == before, "resume keeps every line")

    r = run([CLI, "sweep", "--status", d1])
    check(r.stdout.strip() == "36/36 cells done", f"--status: {r.stdout!r}")

    # summary.csv: one row per combination and policy, seeds aggregated.
    with open(os.path.join(d1, "summary.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    check(len(rows) == 12, f"12 summary rows, got {len(rows)}")
    row = rows[0]
    check(row["seeds"] == "3", "3 seeds per row")
    seed_means = [json.loads(x)["mean"] for x in a if json.loads(x)["cell"] in (0, 1, 2)]
    m = sum(seed_means) / 3
    check(abs(float(row["mean"]) - m) < 1e-9, f"row 0 mean {row['mean']} is the mean of the seed means {m}")
    check(float(row["ci95_low"]) < m < float(row["ci95_high"]), "95% interval around the mean")
    sd = (sum((x - m) ** 2 for x in seed_means) / 2) ** 0.5
    half = 4.302652729911275 * sd / 3 ** 0.5  # t(0.975, 2)
    check(abs(float(row["ci95_high"]) - (m + half)) < 1e-6, f"interval uses Student t with 2 df: {row}")

    # A changed spec is refused, then accepted with --force (other cells set aside).
    changed = dict(SMALL, episodes=300)
    spec2 = write_spec(os.path.join(WORK, "small-changed.json"), changed)
    r = run([CLI, "sweep", spec2, "--out", d1], ok=False)
    check(r.returncode == 1 and "--force" in r.stderr, f"changed spec refused: {r.returncode} {r.stderr!r}")
    r = run([CLI, "sweep", spec2, "--out", d1, "--force", "--threads", "2"])
    check("(36 this run)" in r.stdout, f"--force reruns the changed cells: {r.stdout!r}")
    check(os.path.exists(os.path.join(d1, "results.stale.jsonl")), "old lines kept in results.stale.jsonl")
    check(all(json.loads(x)["episodes"] == 300 for x in lines_of(d1)), "only new cells in results.jsonl")

    group_learners_grid()
    group_learn_settings()

    # --plot writes one PNG per swept parameter.
    env = dict(os.environ, ROVER_MDP_SWEEP_PLOT=os.path.join(os.path.dirname(__file__), "..", "..", "scripts",
                                                             "sweep_plot.py"))
    r = run([CLI, "sweep", "--plot", d2], ok=False, env=env)
    check(r.returncode == 0, f"--plot: {r.stderr}")
    check("plot-battery_capacity.png (held fixed: day_length = 10)" in r.stdout
          and "plot-day_length.png (held fixed: battery_capacity = 10)" in r.stdout,
          f"each plot names the values held fixed: {r.stdout!r}")
    for p in ("battery_capacity", "day_length"):
        png = os.path.join(d2, f"plot-{p}.png")
        check(os.path.exists(png) and open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n", f"{png} is a PNG")


def check_bracket(lines):
    """Solve cells carry the solver's bracket; the others do not."""
    solves = [x for x in lines if isinstance(x["policy"], dict) and "solve" in x["policy"]]
    check(solves, "the grid has solve cells")
    for x in solves:
        check("upper" in x and "lower" in x, f"solve cell {x['cell']} has upper and lower")
        check(x["lower"] == x["mean"], f"solve cell {x['cell']}: lower is the evaluated mean")
        # The upper bound is certified: the policy's mean exceeds it only by noise.
        check(x["upper"] >= x["mean"] - 5 * x["se"], f"solve cell {x['cell']}: upper {x['upper']} >= lower {x['mean']}")
    for x in lines:
        if x not in solves:
            check("upper" not in x and "lower" not in x, f"cell {x['cell']} (not a solve) has no bracket")
    # Every seed of one combination has the same upper bound (it does not depend on the seed).
    by_combo = {}
    for x in solves:
        by_combo.setdefault(json.dumps(x["params"], sort_keys=True), set()).add(x["upper"])
    check(all(len(v) == 1 for v in by_combo.values()), f"one upper bound per combination: {by_combo}")


def group_learners_grid():
    """examples/sweeps/learners-smoke.json: 5 learners x 2 action sets and a solve, 2 combos, 2 seeds."""
    spec = os.path.join(EXAMPLES, "learners-smoke.json")
    d = fresh("learners")
    r = run([CLI, "sweep", spec, "--out", d, "--cells-at-once", "2"])
    check("44/44 cells done (44 this run)" in r.stdout, f"learners grid: {r.stdout!r}")
    lines = [json.loads(x) for x in lines_of(d)]
    seen = {(x["policy"]["learn"]["algorithm"], x["policy"]["learn"]["actions"]) for x in lines
            if "learn" in x["policy"]}
    check(seen == {(a, s) for a in ALGORITHMS for s in ("macro", "primitive")}, f"every learner x action set: {seen}")
    check_bracket(lines)
    # A learned cell equals `rover-mdp learn` + `evaluate` with the same settings and seeds.
    q = [x for x in lines if x["policy"] == {"learn": {"episodes": 3000, "algorithm": "q", "actions": "primitive"}}
         and x["params"] == {"battery_capacity": 10} and x["seed"] == 1][0]
    params = os.path.join(WORK, "learners-p.json")
    with open(params, "w") as f:
        json.dump({"format": "rover-mdp/params", "version": 1, "battery_capacity": 10}, f)
    learner = os.path.join(WORK, "learners-q.json")
    run([CLI, "learn", "--params", params, "--algorithm", "q", "--actions", "primitive", "--episodes", "3000",
         "--seed", str(q["learn_seed"]), "--out", learner])
    ev = json.loads(run([CLI, "evaluate", "--params", params, "--policy", learner, "--episodes", "500", "--seed", "1",
                         "--format", "json"]).stdout)
    mean = ev["mean"] if "mean" in ev else ev["summary"]["mean"]
    check(mean == q["mean"], f"q primitive cell {q['mean']} equals learn + evaluate {mean}")
    # A solve cell's bracket is `rover-mdp solve`'s for its model, episodes and seed.
    sv = [x for x in lines if "solve" in x["policy"] and x["params"] == {"battery_capacity": 10} and x["seed"] == 1][0]
    js = json.loads(run([CLI, "solve", "--params", params, "--actions", "macro", "--time-step", "0.1",
                         "--battery-step", "0.5", "--episodes", "500", "--seed", "1", "--quiet",
                         "--format", "json"]).stdout)
    check(js["upper"] == sv["upper"] and js["lower"]["mean"] == sv["lower"],
          f"solve cell [{sv['lower']}, {sv['upper']}] equals solve's [{js['lower']['mean']}, {js['upper']}]")
    # "precision" as `solve --precision`, a step given overriding the preset's.
    fine = dict(SMALL, params={}, seeds=[1], episodes=100,
                policies=[{"solve": {"actions": "macro", "precision": "fine", "time_step": 0.1}}])
    d3 = fresh("solve-precision")
    run([CLI, "sweep", write_spec(os.path.join(WORK, "solve-precision.json"), fine), "--out", d3])
    cell = [json.loads(x) for x in lines_of(d3)][0]
    jf = json.loads(run([CLI, "solve", "--actions", "macro", "--precision", "fine", "--time-step", "0.1",
                         "--episodes", "100", "--seed", "1", "--quiet", "--format", "json"]).stdout)
    check(jf["grid"]["battery_step"] == 0.025 and jf["upper"] == cell["upper"],
          f"precision fine in a solve cell: {cell.get('upper')} against solve's {jf['upper']} ({jf['grid']})")
    with open(os.path.join(d, "summary.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    check(len(rows) == 22, f"22 summary rows, got {len(rows)}")
    for row in rows:
        solve = row["policy"].startswith("solve:")
        check(bool(row["upper"]) == solve and bool(row["lower"]) == solve, f"bracket columns only for solve: {row}")
        if solve:
            check(row["lower"] == row["mean"] and float(row["upper"]) > float(row["mean"]) - 5,
                  f"summary bracket: {row}")
    # The planned size (docs/sweep.md): its shape, and its settings run at a
    # tiny size (the same policies with 10 episodes, coarse solver grids).
    with open(os.path.join(EXAMPLES, "learners.json")) as f:
        plan = json.load(f)
    learn = [p["learn"] for p in plan["policies"] if "learn" in p]
    check(len(learn) == 40 and len({(p["algorithm"], p["actions"], p["abstraction"]) for p in learn}) == 40,
          "the planned grid has 5 learners x 2 action sets x 4 abstractions")
    check(all(p["episodes"] == 10 ** 7 for p in learn) and len(plan["seeds"]) == 10 and plan["episodes"] == 10 ** 5,
          "the planned grid: 10^7 learning episodes, 10 seeds, 10^5 evaluation episodes")
    tiny = dict(plan, seeds=[1], episodes=10, policies=[
        {"learn": dict(p["learn"], episodes=10)} if "learn" in p else
        {"solve": dict(p["solve"], time_step=0.1, battery_step=0.5)} for p in plan["policies"]])
    d2 = fresh("learners-plan-tiny")
    r = run([CLI, "sweep", write_spec(os.path.join(WORK, "plan-tiny.json"), tiny), "--out", d2, "--cells-at-once", "2"])
    check("42/42 cells done" in r.stdout, f"the planned grid's settings run: {r.stdout!r}")


def group_learn_settings():
    """Every setting of `rover-mdp learn` runs in a cell, and gives what `learn` gives."""
    macro = os.path.join(WORK, "settings-macro.json")
    run([CLI, "learn", "--episodes", "2000", "--seed", "5", "--out", macro])
    solved = os.path.join(WORK, "settings-solver.pol")
    run([CLI, "solve", "--actions", "macro", "--time-step", "0.1", "--battery-step", "0.5", "--episodes", "10",
         "--out", solved])
    shaped = {"episodes": 2000, "warm_start_policy": "threshold:3", "warm_start_episodes": 1000,
              "shaping": "solver", "shaping_time_step": 0.1, "shaping_battery_step": 0.5}
    policies = [
        {"learn": {"episodes": 2000, "algorithm": "sarsa", "actions": "primitive", "lambda": 0.5,
                   "abstraction": "time=3,battery=2", "alpha": 0.05, "epsilon": 0.2, "initial_q": 1}},
        {"learn": shaped},
        {"learn": {"episodes": 2000, "actions": "primitive", "warm_start": os.path.basename(macro),
                   "potential": os.path.basename(solved)}},
        {"learn": {"episodes": 2000, "algorithm": "hierarchical", "warm_start_policy": os.path.basename(macro),
                   "warm_start_seed": 9, "storage_bins": 2, "difficulty_bins": 3}},
    ]
    spec = write_spec(os.path.join(WORK, "settings.json"),
                      dict(SMALL, params={}, policies=policies, seeds=[1, 2], episodes=300))
    d = fresh("settings")
    r = run([CLI, "sweep", spec, "--out", d, "--cells-at-once", "2"])
    check("8/8 cells done" in r.stdout, f"every learn setting runs: {r.stdout!r}")
    lines = {(json.loads(x)["policy_index"], json.loads(x)["seed"]): json.loads(x) for x in lines_of(d)}
    for k, (policy, args) in enumerate([
            (0, ["--algorithm", "sarsa", "--actions", "primitive", "--lambda", "0.5", "--abstraction", "time=3,battery=2",
                 "--alpha", "0.05", "--epsilon", "0.2", "--initial-q", "1"]),
            (1, ["--warm-start-policy", "threshold:3", "--warm-start-episodes", "1000", "--shaping", "solver",
                 "--shaping-time-step", "0.1", "--shaping-battery-step", "0.5"]),
            (2, ["--actions", "primitive", "--warm-start", macro, "--potential", solved]),
            (3, ["--algorithm", "hierarchical", "--warm-start-policy", macro, "--warm-start-seed", "9",
                 "--abstraction", "storage=2,difficulty=3"])]):
        cell = lines[(policy, 2)]
        out = os.path.join(WORK, f"settings-{k}.json")
        run([CLI, "learn", "--episodes", "2000", "--seed", str(cell["learn_seed"]), "--out", out] + args)
        ev = json.loads(run([CLI, "evaluate", "--policy", out, "--episodes", "300", "--seed", "2",
                             "--format", "json"]).stdout)
        mean = ev["mean"] if "mean" in ev else ev["summary"]["mean"]
        check(mean == cell["mean"], f"policy {policy}: the cell {cell['mean']} equals `learn {' '.join(args)}` "
              f"+ `evaluate` {mean}")
    # A changed file the spec names is a changed sweep (its bytes are in the hash).
    run([CLI, "learn", "--episodes", "2001", "--seed", "5", "--out", macro])
    r = run([CLI, "sweep", spec, "--out", d], ok=False)
    check(r.returncode == 1 and "--force" in r.stderr, f"a changed warm_start file is a changed sweep: {r.stderr!r}")


BAD = [
    ("{\"format\": \"rover-mdp/sweep\",\n \"version\": 1,,}", "at byte 45 (line 2, column 15"),
    ({"format": "rover-mdp/sweeps", "version": 1}, "at /format"),
    (dict(SMALL, version=2), "at /version"),
    (dict(SMALL, params={"battery_capacity": [10, 12, -1]}), "at /params/battery_capacity/2"),
    (dict(SMALL, params={"battery_capacity": [10, 8]}), "at /params/battery_capacity/1"),
    (dict(SMALL, params={"battery_capacity": [10, "ten"]}), "at /params/battery_capacity/1"),
    (dict(SMALL, params={"no_such": [1]}), "at /params/no_such: unknown model parameter"),
    (dict(SMALL, params={"battery_capacity": [10, 10]}), "at /params/battery_capacity/1: value repeats"),
    (dict(SMALL, policies=["threshold:3", {"plan": {}}]),
     "at /policies/1/plan: unknown policy kind 'plan' (known: file, learn, solve, threshold)"),
    (dict(SMALL, policies=[{"learn": {"episodes": 10, "algorithm": "dqn"}}]), "at /policies/0/learn/algorithm"),
    (dict(SMALL, policies=[{"learn": {"episodes": 10, "actions": "both"}}]), "at /policies/0/learn/actions"),
    (dict(SMALL, policies=[{"learn": {"episodes": 10, "lambda": 0.5}}]),
     "at /policies/0/learn/lambda: \"lambda\" is the trace decay of \"algorithm\": \"sarsa\" only"),
    (dict(SMALL, policies=[{"learn": {"episodes": 10, "abstraction": "time=3", "time_bins": 4}}]),
     "at /policies/0/learn/time_bins"),
    (dict(SMALL, policies=[{"learn": {"episodes": 10, "abstraction": "time=3,colour=2"}}]),
     "at /policies/0/learn/abstraction: unknown key 'colour'"),
    (dict(SMALL, policies=[{"learn": {"episodes": 10, "warm_start": "x.json"}}]), "at /policies/0/learn/warm_start"),
    (dict(SMALL, policies=[{"learn": {"episodes": 10, "warm_start_policy": "threshold:3", "actions": "primitive",
                                      "warm_start": "x.json"}}]), "at /policies/0/learn/warm_start"),
    (dict(SMALL, policies=[{"learn": {"episodes": 10, "warm_start_episodes": 5}}]),
     "at /policies/0/learn/warm_start_episodes"),
    (dict(SMALL, policies=[{"learn": {"episodes": 10, "potential": "no-such.pol"}}]), "at /policies/0/learn"),
    (dict(SMALL, policies=[{"learn": {"episodes": 10, "shaping": "oracle"}}]), "at /policies/0/learn/shaping"),
    (dict(SMALL, policies=[{"solve": {"time_step": -1}}]), "at /policies/0/solve/time_step"),
    (dict(SMALL, policies=[{"solve": {"actions": "macro", "step": 1}}]),
     "at /policies/0/solve/step: unknown solver setting"),
    (dict(SMALL, policies=[{"solve": {"time_step": 1e-7, "memory_limit": 1}}]), "at /policies/0/solve"),
    (dict(SMALL, policies=["threshold:11"]), "at /policies/0"),
    (dict(SMALL, policies=[{"learn": {"episodes": 10, "alpha": 2}}]), "at /policies/0/learn"),
    (dict(SMALL, policies=[{"learn": {"episode": 10}}]), "at /policies/0/learn/episode: unknown learner setting"),
    (dict(SMALL, policies=["no-such-file.json"]), "at /policies/0"),
    (dict(SMALL, seeds=[1, -2]), "at /seeds/1"),
    (dict(SMALL, episodes=0), "at /episodes"),
    (dict(SMALL, extra=1), "at /extra: unknown member"),
]


def group_errors():
    os.makedirs(WORK, exist_ok=True)
    for i, (spec, where) in enumerate(BAD):
        path = os.path.join(WORK, f"bad-{i}.json")
        if isinstance(spec, str):
            with open(path, "w") as f:
                f.write(spec)
        else:
            write_spec(path, spec)
        d = fresh(f"bad-{i}")
        for args in ([CLI, "sweep", path, "--out", d],) + (
                ([MPIEXEC, "-n", "1", MPI, path, "--out", d],) if MPI and i % 5 == 0 else ()):
            r = run(args, ok=False)
            check(r.returncode != 0 and where in r.stderr, f"{os.path.basename(args[0])} bad-{i}: expected "
                  f"{where!r} in {r.stderr!r}")
        check(not os.path.exists(os.path.join(d, "results.jsonl")), f"bad-{i}: nothing written")
    r = run([CLI, "sweep", "--status", os.path.join(WORK, "no-such-dir")], ok=False)
    check(r.returncode == 1 and "not a sweep result folder" in r.stderr, f"--status of no folder: {r.stderr!r}")
    r = run([CLI, "sweep", os.path.join(WORK, "bad-0.json")], ok=False)
    check(r.returncode == 2, f"SPEC without --out is a usage error: {r.returncode}")


# Slow enough to be killed in the middle: 24 learned cells.
SLOW = dict(SMALL, policies=[{"learn": {"episodes": 300000}}, "threshold:4",
                             {"learn": {"episodes": 100000, "algorithm": "q", "actions": "primitive"}},
                             {"solve": {"actions": "macro", "time_step": 0.1, "battery_step": 0.25}}],
            seeds=[1, 2, 3], episodes=2000)


def wait_lines(path, n, proc, limit=300):
    t0 = time.time()
    while time.time() - t0 < limit:
        if os.path.exists(path):
            with open(path, "rb") as f:
                if f.read().count(b"\n") >= n:
                    return True
        if proc.poll() is not None:
            return False
        time.sleep(0.05)
    return False


def group_kill():
    os.makedirs(WORK, exist_ok=True)
    spec = write_spec(os.path.join(WORK, "slow.json"), SLOW)
    ref = fresh("kill-ref")
    run([CLI, "sweep", spec, "--out", ref, "--threads", "2"])
    want = lines_of(ref)

    d = fresh("kill")
    p = subprocess.Popen([CLI, "sweep", spec, "--out", d, "--threads", "2"], stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    res = os.path.join(d, "results.jsonl")
    started = wait_lines(res, 3, p)
    second = run([CLI, "sweep", spec, "--out", d], ok=False)
    p.send_signal(signal.SIGKILL)
    p.wait()
    check(started, "the run was killed after a few cells")
    check(second.returncode == 1 and "in use by another sweep" in second.stderr,
          f"a second run on the same folder is refused: {second.stderr!r}")
    part = lines_of(d)
    check(0 < len(part) < len(want), f"killed in the middle: {len(part)} of {len(want)}")
    check(part <= want, "every line written before the kill is a correct line")
    r = run([CLI, "sweep", "--status", d])
    check(r.stdout.strip() == f"{len(part)}/{len(want)} cells done", f"--status after the kill: {r.stdout!r}")
    # A torn last line, as a crash of the machine could leave.
    with open(res, "ab") as f:
        f.write(b'{"cell": 5, "params": {"batt')
    r = run([CLI, "sweep", spec, "--out", d, "--threads", "2"])
    check(f"({len(want) - len(part)} this run)" in r.stdout, f"resume does only the rest: {r.stdout!r}")
    check(lines_of(d) == want, "killed + resumed equals uninterrupted")

    # An interrupted merge of MPI parts: a part whose lines are partly in
    # results.jsonl already, and a torn tail. Nothing is lost or duplicated.
    d3 = fresh("merge")
    shutil.copytree(ref, d3, dirs_exist_ok=True)
    with open(os.path.join(d3, "results.jsonl"), "rb") as f:
        all_lines = f.read().splitlines(keepends=True)
    with open(os.path.join(d3, "results.jsonl"), "wb") as f:
        f.writelines(all_lines[:10])
    with open(os.path.join(d3, "results.rank-1.jsonl"), "wb") as f:
        f.writelines(all_lines[5:15])
        f.write(all_lines[15][:20])
    with open(os.path.join(d3, "results.rank-0.jsonl"), "wb") as f:
        f.writelines(all_lines[15:20])
    r = run([CLI, "sweep", "--status", d3])
    check(r.stdout.strip() == f"20/{len(want)} cells done", f"--status counts parts: {r.stdout!r}")
    r = run([CLI, "sweep", spec, "--out", d3, "--threads", "2"])
    check(f"({len(want) - 20} this run)" in r.stdout, f"merge then the rest: {r.stdout!r}")
    check(lines_of(d3) == want, "merge + resume equals uninterrupted")
    check(not [n for n in os.listdir(d3) if n.startswith("results.rank-")], "parts removed after the merge")


def help_texts():
    out = [run([CLI, "sweep", "--help"]).stdout]
    if MPI:
        out.append(run([MPI, "--help"]).stdout)
    return out


def peak_rss_kb(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def rank_of(pid, mpirun_pid):
    """Is /proc/PID the runner started by that mpirun?"""
    try:
        cmd = open(f"/proc/{pid}/cmdline", "rb").read().split(b"\0")
        ppid = int(open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()[1])
    except (OSError, IndexError, ValueError):
        return False
    return bool(cmd) and os.path.basename(cmd[0].decode(errors="replace")) == os.path.basename(MPI) and \
        ppid == mpirun_pid


def group_harden():
    os.makedirs(WORK, exist_ok=True)
    runners = [("sweep", lambda spec, d: [CLI, "sweep", spec, "--out", d])]
    if MPI:
        runners.append(("mpi", lambda spec, d: [MPIEXEC, "-n", "1", MPI, spec, "--out", d]))

    # Deep nesting: refused by the one reader (depth 32) before any tree is
    # built, by both runners (it was a stack overflow: 10^6 levels for sweep,
    # 10^5 for the MPI runner).
    for levels in (10 ** 5, 10 ** 6):
        path = os.path.join(WORK, f"deep-{levels}.json")
        with open(path, "w") as f:
            f.write('{"format": "rover-mdp/sweep", "version": 1, "policies": ' + "[" * levels + "]" * levels + "}")
        for name, cmd in runners:
            r = run(cmd(path, fresh(f"deep-{name}")), ok=False)
            check(r.returncode == 1 and "nesting deeper than 32 levels" in r.stderr,
                  f"{name}: {levels} levels refused with the depth limit: {r.returncode} {r.stderr[-300:]!r}")

    # Duplicate keys: refused like every other reader.
    path = os.path.join(WORK, "dup.json")
    with open(path, "w") as f:
        f.write('{"format": "rover-mdp/sweep", "version": 1, "policies": ["threshold:3"], "seeds": [1],'
                ' "episodes": 10, "episodes": 20}')
    for name, cmd in runners:
        r = run(cmd(path, fresh(f"dup-{name}")), ok=False)
        check(r.returncode == 1 and 'duplicate key "episodes"' in r.stderr, f"{name}: duplicate key: {r.stderr!r}")

    # /dev/zero: refused at the size limit, at once and without growing.
    t0 = time.time()
    p = subprocess.Popen([CLI, "sweep", "/dev/zero", "--out", fresh("zero")], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    peak = 0
    while p.poll() is None and time.time() - t0 < 60:
        peak = max(peak, peak_rss_kb(p.pid))
        time.sleep(0.01)
    if p.poll() is None:
        p.kill()
    err = p.communicate()[1]
    check(p.returncode == 1 and "larger than the limit of 16777216 bytes" in err, f"/dev/zero refused: {err!r}")
    check(time.time() - t0 < 30, f"/dev/zero refused fast: {time.time() - t0:.1f} s")
    check(peak < 200 * 1024, f"/dev/zero: peak RSS {peak} kB under 200 MB")

    # A missing sweep file gives the OS reason.
    r = run([CLI, "sweep", os.path.join(WORK, "no-such.json"), "--out", fresh("missing")], ok=False)
    check(r.returncode == 1 and "No such file or directory" in r.stderr, f"missing file: {r.stderr!r}")

    # 10^9 cells: the first cell runs at once, in memory proportional to the
    # work in flight (a pending list was 16 bytes per cell: 16 GB).
    big = {"format": "rover-mdp/sweep", "version": 1, "policies": ["threshold:3"] * 10000,
           "seeds": list(range(100000)), "episodes": 1}
    spec = write_spec(os.path.join(WORK, "big.json"), big)
    d = fresh("big")
    p = subprocess.Popen([CLI, "sweep", spec, "--out", d, "--cells-at-once", "1"], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE)
    res = os.path.join(d, "results.jsonl")
    started = wait_lines(res, 5, p, limit=120)
    peak = peak_rss_kb(p.pid)
    p.kill()
    p.wait()
    check(started, "a sweep of 10^9 cells starts running cells")
    check(0 < peak < 300 * 1024, f"10^9 cells: peak RSS {peak} kB under 300 MB")
    r = run([CLI, "sweep", "--status", d])
    check(r.stdout.strip().endswith("/1000000000 cells done"), f"--status of 10^9 cells: {r.stdout!r}")
    if MPI:
        # The MPI runner: rank 0 sends the done cells (none), not a pending list.
        d = fresh("big-mpi")
        p = subprocess.Popen([MPIEXEC, "-n", "1", MPI, spec, "--out", d], stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, start_new_session=True)
        started = wait_lines(os.path.join(d, "results.rank-0.jsonl"), 5, p, limit=120)
        ranks = [pid for pid in os.listdir("/proc") if pid.isdigit() and rank_of(pid, p.pid)]
        peak = max([peak_rss_kb(pid) for pid in ranks] or [0])
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        check(started, "MPI runner: a sweep of 10^9 cells starts running cells")
        check(0 < peak < 300 * 1024, f"MPI runner, 10^9 cells: the rank's peak RSS {peak} kB under 300 MB")

    # Files planted in DIR: symlinks are never followed, FIFOs never waited on.
    spec = write_spec(os.path.join(WORK, "small.json"), dict(SMALL, policies=["threshold:3"], seeds=[1]))
    victim = os.path.join(WORK, "victim.txt")
    for planted in ("summary.csv.tmp", "summary.csv", "spec.json.tmp", "sweep.json"):
        with open(victim, "w") as f:
            f.write("precious\n")
        d = fresh("plant")
        os.makedirs(d)
        os.symlink(victim, os.path.join(d, planted))
        r = run([CLI, "sweep", spec, "--out", d], ok=False)
        with open(victim) as f:
            check(f.read() == "precious\n", f"a symlink at {planted}: its target is not written ({r.stderr!r})")
        if planted.endswith(".tmp") or planted == "summary.csv":
            check(r.returncode == 0, f"a symlink at {planted} does not stop the sweep: {r.stderr!r}")
            out = os.path.join(d, planted[:-4] if planted.endswith(".tmp") else planted)
            check(os.path.isfile(out) and not os.path.islink(out), f"{out} is a regular file")
    for planted in ("results.jsonl", "sweep.lock", "results.rank-0.jsonl"):
        with open(victim, "w") as f:
            f.write("precious\n")
        d = fresh("plant")
        os.makedirs(d)
        os.symlink(victim, os.path.join(d, planted))
        r = run([CLI, "sweep", spec, "--out", d], ok=False)
        with open(victim) as f:
            check(f.read() == "precious\n", f"a symlink at {planted}: its target is not written")
        check(r.returncode == 1 and "symlink" in r.stderr, f"a symlink at {planted} is refused: {r.stderr!r}")
    for planted in ("results.jsonl", "summary.csv", "sweep.json", "spec.json", "sweep.lock", "results.rank-1.jsonl"):
        d = fresh("fifo")
        os.makedirs(d)
        os.mkfifo(os.path.join(d, planted))
        try:
            r = subprocess.run([CLI, "sweep", spec, "--out", d], capture_output=True, text=True, timeout=60)
            check(r.returncode == 1 and "FIFO" in r.stderr, f"a FIFO at {planted} is refused: {r.stderr!r}")
        except subprocess.TimeoutExpired:
            check(False, f"a FIFO at {planted}: the sweep waits on it")

    # A full file system says so (not a stale errno after a short write).
    mnt = tempfile.mkdtemp(prefix="sweep-full-", dir=WORK)
    mounted = os.geteuid() == 0 and subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", mnt],
                                                    capture_output=True).returncode == 0
    if not mounted:
        print("full file system: skipped (mounting a small tmpfs needs root)")
    else:
        try:
            many = dict(SMALL, params={}, policies=["threshold:%d" % k for k in range(11)],
                        seeds=list(range(1, 201)), episodes=1)
            spec = write_spec(os.path.join(WORK, "many.json"), many)
            if MPI:
                d = os.path.join(mnt, "out-mpi")
                r = run([MPIEXEC, "-n", "1", MPI, spec, "--out", d], ok=False)
                check(r.returncode != 0 and "No space left on device" in r.stderr,
                      f"MPI runner, full disk: the real reason: {r.stderr[-400:]!r}")
                shutil.rmtree(d)
            d = os.path.join(mnt, "out")
            r = run([CLI, "sweep", spec, "--out", d, "--cells-at-once", "1"], ok=False)
            check(r.returncode == 1 and "No space left on device" in r.stderr
                  and "Inappropriate ioctl" not in r.stderr, f"full disk: the real reason: {r.stderr!r}")
            # Room again: the sweep resumes, the torn line of the full disk dropped.
            if subprocess.run(["mount", "-o", "remount,size=4m", mnt], capture_output=True).returncode == 0:
                r = run([CLI, "sweep", spec, "--out", d, "--cells-at-once", "1"], ok=False)
                check(r.returncode == 0, f"full disk, then room: the sweep resumes: {r.stderr!r}")
                check(len(lines_of(d)) == 11 * 200, "full disk, then room: every cell once")
        finally:
            subprocess.run(["umount", mnt])
            os.rmdir(mnt)

    # Help and names.
    for text in help_texts():
        check("SPEC SPEC" not in text, f"help shows SPEC once: {text[:200]!r}")
    check("--cells-at-once" in help_texts()[0], "sweep --help names --cells-at-once")
    if MPI:
        check("--threads-per-rank" in help_texts()[1], "rover-mdp-sweep-mpi --help names --threads-per-rank")


def mpirun(n, *args):
    return [MPIEXEC, "-n", str(n), "--oversubscribe", *args]


def group_mpi():
    os.makedirs(WORK, exist_ok=True)
    spec = write_spec(os.path.join(WORK, "small.json"), SMALL)
    one = fresh("mpi-one")
    run([CLI, "sweep", spec, "--out", one, "--threads", "1"])
    want = lines_of(one)
    two = fresh("mpi-two")
    r = run(mpirun(2, MPI, spec, "--out", two))
    check("36/36 cells done (36 this run on 2 ranks)" in r.stdout, f"mpi run: {r.stdout!r}")
    check(lines_of(two) == want, "mpirun -n 2 gives the same lines as rover-mdp sweep")
    r = run(mpirun(1, MPI, spec, "--out", fresh("mpi-one-rank")))
    check("(36 this run on 1 rank)" in r.stdout, f"one rank is 'rank', not 'ranks': {r.stdout!r}")
    # The learners grid with the solver's bracket: the same lines on 2 ranks.
    learners = os.path.join(EXAMPLES, "learners-smoke.json")
    one_l = fresh("mpi-learners-one")
    run([CLI, "sweep", learners, "--out", one_l, "--cells-at-once", "2"])
    two_l = fresh("mpi-learners-two")
    run(mpirun(2, MPI, learners, "--out", two_l))
    check(lines_of(two_l) == lines_of(one_l), "learners grid: mpirun -n 2 gives the same lines as rover-mdp sweep")
    check_bracket([json.loads(x) for x in lines_of(two_l)])
    check(not [n for n in os.listdir(two) if n.startswith("results.rank-")], "parts merged")
    r = run([CLI, "sweep", "--status", two])
    check(r.stdout.strip() == "36/36 cells done", f"--status of an MPI folder: {r.stdout!r}")
    # Rank 0's progress line: quiet without a terminal, plain lines of the
    # cells done across the ranks with --progress, nothing with --quiet.
    check(r.stderr == "", f"--status: {r.stderr!r}")
    three = fresh("mpi-progress")
    r = run(mpirun(2, MPI, spec, "--out", three, "--progress"))
    check(re.search(r"sweep on 2 ranks: \d+ / 36 cells \(\d+%\), \d+:\d\d elapsed, ETA", r.stderr)
          and "36 / 36 cells (100%)" in r.stderr, f"mpi --progress: {r.stderr!r}")
    check(lines_of(three) == want, "mpirun --progress gives the same lines")
    r = run(mpirun(2, MPI, spec, "--out", fresh("mpi-quiet"), "--quiet"))
    check("cells (" not in r.stderr, f"mpi --quiet shows progress: {r.stderr!r}")

    # Kill one rank in the middle, resume with another rank count.
    spec = write_spec(os.path.join(WORK, "slow.json"), SLOW)
    ref = fresh("mpi-kill-ref")
    run([CLI, "sweep", spec, "--out", ref, "--threads", "2"])
    want = lines_of(ref)
    d = fresh("mpi-kill")
    p = subprocess.Popen(mpirun(2, MPI, spec, "--out", d), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         start_new_session=True)
    killed = False
    t0 = time.time()
    while time.time() - t0 < 300 and p.poll() is None:
        parts = [os.path.join(d, n) for n in os.listdir(d)] if os.path.isdir(d) else []
        parts = [x for x in parts if os.path.basename(x).startswith("results.rank-")]
        if sum(open(x, "rb").read().count(b"\n") for x in parts) >= 3:
            # SIGKILL one rank (a child of mpirun running the runner).
            for pid in os.listdir("/proc"):
                if not pid.isdigit():
                    continue
                try:
                    cmd = open(f"/proc/{pid}/cmdline", "rb").read().split(b"\0")
                    ppid = int(open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()[1])
                except (OSError, IndexError, ValueError):
                    continue
                if cmd and os.path.basename(cmd[0].decode()) == os.path.basename(MPI) and ppid == p.pid:
                    os.kill(int(pid), signal.SIGKILL)
                    killed = True
                    break
            if killed:
                break
        time.sleep(0.05)
    try:
        p.wait(timeout=120)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
    check(killed, "a rank was SIGKILLed in the middle of the run")
    check(p.returncode != 0, f"mpirun reports the killed rank: {p.returncode}")
    r = run([CLI, "sweep", "--status", d])
    done = int(r.stdout.split("/")[0])
    check(0 < done < len(want), f"killed in the middle: {r.stdout!r}")
    run(mpirun(2, MPI, spec, "--out", d))
    check(lines_of(d) == want, "MPI killed + resumed equals uninterrupted")


{"run": group_run, "errors": group_errors, "kill": group_kill, "mpi": group_mpi, "harden": group_harden}[GROUP]()
if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("ok")
