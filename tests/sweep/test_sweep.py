#!/usr/bin/python3
"""Tests of `rover-mdp sweep` and rover-mdp-sweep-mpi (docs/sweep.md).

Usage: test_sweep.py ROVER_MDP SWEEP_MPI_OR_EMPTY MPIEXEC_OR_EMPTY WORKDIR GROUP
Groups: run (results, summary, status, resume, threads), errors (bad sweep
files refused with their position), kill (SIGKILL and resume, torn line,
interrupted merge), mpi (mpirun -n 2 equals one process; kill a rank and
resume).
"""
import csv
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

CLI, MPI, MPIEXEC, WORK, GROUP = sys.argv[1:6]
TIMING = {"seconds"}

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

    # --plot writes one PNG per swept parameter.
    env = dict(os.environ, ROVER_MDP_SWEEP_PLOT=os.path.join(os.path.dirname(__file__), "..", "..", "scripts",
                                                             "sweep_plot.py"))
    r = run([CLI, "sweep", "--plot", d2], ok=False, env=env)
    check(r.returncode == 0, f"--plot: {r.stderr}")
    for p in ("battery_capacity", "day_length"):
        png = os.path.join(d2, f"plot-{p}.png")
        check(os.path.exists(png) and open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n", f"{png} is a PNG")


BAD = [
    ("{\"format\": \"rover-mdp/sweep\",\n \"version\": 1,,}", "at byte 45 (line 2, column 15"),
    ({"format": "rover-mdp/sweeps", "version": 1}, "at /format"),
    (dict(SMALL, version=2), "at /version"),
    (dict(SMALL, params={"battery_capacity": [10, 12, -1]}), "at /params/battery_capacity/2"),
    (dict(SMALL, params={"battery_capacity": [10, 8]}), "at /params/battery_capacity/1"),
    (dict(SMALL, params={"battery_capacity": [10, "ten"]}), "at /params/battery_capacity/1"),
    (dict(SMALL, params={"no_such": [1]}), "at /params/no_such: unknown model parameter"),
    (dict(SMALL, params={"battery_capacity": [10, 10]}), "at /params/battery_capacity/1: value repeats"),
    (dict(SMALL, policies=["threshold:3", {"solve": {}}]), "at /policies/1/solve: unknown policy kind 'solve'"),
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
SLOW = dict(SMALL, policies=[{"learn": {"episodes": 300000}}, "threshold:4"], seeds=[1, 2, 3],
            episodes=2000)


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


{"run": group_run, "errors": group_errors, "kill": group_kill, "mpi": group_mpi}[GROUP]()
if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("ok")
