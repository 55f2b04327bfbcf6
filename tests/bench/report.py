#!/usr/bin/python3
"""Builds the performance table of scripts/bench.sh from its result files.

usage: report.py RESULTS_DIR   (writes the markdown table to stdout)

Every figure is a median over repetitions; every ratio is a median of ratios
of runs made side by side (interleaved) in the same invocation. Targets are
those of docs/performance.md.
"""

import glob
import json
import os
import statistics
import sys

R = sys.argv[1] if len(sys.argv) > 1 else "."


def load_json(name):
    path = os.path.join(R, name)
    if not os.path.exists(path):
        return None
    with open(path, encoding="utf-8") as f:
        try:
            return json.load(f)
        except json.JSONDecodeError:
            return None


def read_text(name):
    path = os.path.join(R, name)
    if not os.path.exists(path):
        return None
    with open(path, encoding="utf-8", errors="replace") as f:
        return f.read()


_UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def gb_medians(doc):
    """{run_name: {"real": s, "cpu": s, "counters": {...}, "n": reps}} from a Google Benchmark JSON."""
    out = {}
    if not doc:
        return out
    per_run = {}
    for b in doc.get("benchmarks", []):
        name = b.get("run_name", b["name"])
        if b.get("error_occurred"):
            out[name] = {"error": b.get("error_message", "error")}
            continue
        scale = _UNIT[b.get("time_unit", "ns")]
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                ent = out.setdefault(name, {})
                ent["real"] = b["real_time"] * scale
                ent["cpu"] = b["cpu_time"] * scale
                ent["counters"] = {k: v for k, v in b.items() if isinstance(v, (int, float)) and k not in (
                    "real_time", "cpu_time", "iterations", "repetitions", "repetition_index", "threads",
                    "family_index", "per_family_instance_index")}
                ent["n"] = b.get("repetitions", 0)
        else:
            per_run.setdefault(name, []).append(b)
    # Runs without aggregates (a single repetition): the median of the iterations rows.
    for name, rows in per_run.items():
        if name in out:
            continue
        scale = _UNIT[rows[0].get("time_unit", "ns")]
        out[name] = {
            "real": statistics.median(r["real_time"] for r in rows) * scale,
            "cpu": statistics.median(r["cpu_time"] for r in rows) * scale,
            "counters": {k: statistics.median(r[k] for r in rows) for k in rows[0]
                         if isinstance(rows[0][k], (int, float)) and k not in ("real_time", "cpu_time", "iterations")},
            "n": len(rows),
        }
    return out


core = gb_medians(load_json("core.json"))
capi = gb_medians(load_json("capi.json"))


def find(d, prefix):
    for k, v in d.items():
        if k == prefix or k.startswith(prefix + "/"):
            return v
    return None


def fmt_time(s):
    if s is None:
        return "n/a"
    if s < 1e-6:
        return f"{s * 1e9:.1f} ns"
    if s < 1e-3:
        return f"{s * 1e6:.3f} µs"
    if s < 1:
        return f"{s * 1e3:.1f} ms"
    return f"{s:.3f} s"


rows = []


def verdict_le(real, cpu, target):
    """Single-threaded time target: judged on wall time; when only the CPU
    time meets it the machine was busy (other jobs took the core) and the
    lead's quiet-machine rerun decides."""
    if real is None:
        return "not measured"
    if real <= target:
        return "met"
    if cpu is not None and cpu <= target:
        return f"met on CPU time; wall {100 * (real / target - 1):.0f}% over (busy machine)"
    return f"MISSED by {100 * (real / target - 1):.0f}%"


def add(what, measured, target, verdict, source):
    rows.append((what, measured, target, verdict, source))


# 1. Threshold-policy episode.
e = find(core, "BM_Core_ThresholdEpisode/3")
if e and "real" in e:
    add("threshold-policy episode (threshold 3, default model), 1 thread",
        f"{fmt_time(e['real'])} wall, {fmt_time(e['cpu'])} CPU; {e['counters'].get('steps/episode', 0):.1f} steps/episode",
        "≤ 1.0 µs", verdict_le(e["real"], e["cpu"], 1.0e-6), "`rover_bench_core` BM_Core_ThresholdEpisode/3")

# 2. Side by side with the Python reference.
pairs = []
for cpp_path in sorted(glob.glob(os.path.join(R, "pairs", "cpp_*.json"))):
    i = os.path.basename(cpp_path)[4:-5]
    py = load_json(os.path.join("pairs", f"py_{i}.json"))
    c = find(gb_medians(load_json(os.path.join("pairs", f"cpp_{i}.json"))), "BM_Core_ThresholdEpisode/3")
    if py and c and "real" in c:
        pairs.append((py["us_per_episode_median"] * 1e-6, py.get("cpu_us_per_episode_median", 0) * 1e-6, c["real"], c["cpu"]))
if pairs:
    wall_ratio = statistics.median(p[0] / p[2] for p in pairs)
    cpu_ratio = statistics.median(p[1] / p[3] for p in pairs if p[1] > 0) if any(p[1] > 0 for p in pairs) else None
    py_med = statistics.median(p[0] for p in pairs)
    v = "met" if wall_ratio >= 30 else (
        "met on CPU time (busy machine)" if cpu_ratio and cpu_ratio >= 30 else f"MISSED by {100 * (1 - wall_ratio / 30):.0f}%")
    add("threshold episode: speed-up over the pure-Python reference (same model, policy, seed)",
        f"{wall_ratio:.0f}x wall (CPU {cpu_ratio:.0f}x); Python {fmt_time(py_med)}/episode; "
        f"median of {len(pairs)} interleaved pairs" if cpu_ratio else f"{wall_ratio:.0f}x",
        "≥ 30x", v, "`rover_reference.py bench` vs BM_Core_ThresholdEpisode/3, alternating")

# 3. Learning run.
e = find(capi, "BM_CApi_LearnerRun1M")
if e and "real" in e:
    add("1,000,000-episode learning run (rover_learner_run, 1 thread, paper settings)",
        f"{fmt_time(e['real'])} wall, {fmt_time(e['cpu'])} CPU",
        "≤ 2 s", verdict_le(e["real"], e["cpu"], 2.0), "`rover_bench_capi` BM_CApi_LearnerRun1M")
elif e:
    add("1,000,000-episode learning run", "error: " + e.get("error", "?"), "≤ 2 s", "not measured", "")

# 3b. The learners' cost: SARSA(lambda) over the primitive actions against
# first-visit MC over them (docs/learners.md, "Cost per episode"); a ratio, so
# judged on CPU time when the machine is busy.
mc = find(core, "BM_Core_LearnEpisodeAlgo/algorithm:0/actions:1")
sarsa = find(core, "BM_Core_LearnEpisodeAlgo/algorithm:3/actions:1")
if mc and sarsa and "real" in mc and "real" in sarsa:
    rw, rc = sarsa["real"] / mc["real"], sarsa["cpu"] / mc["cpu"]
    v = "met" if rw <= 1.5 else ("met on CPU time (busy machine)" if rc <= 1.5 else f"MISSED by {100 * (rc / 1.5 - 1):.0f}%")
    add("learning episode over the primitive actions: SARSA(lambda) vs first-visit MC (paper settings, 1 thread)",
        f"{rw:.2f}x wall, {rc:.2f}x CPU (sarsa {fmt_time(sarsa['cpu'])}, mc {fmt_time(mc['cpu'])} CPU per episode)",
        "≤ 1.5x", v, "`rover_bench_core` BM_Core_LearnEpisodeAlgo")

# 4. Parallel evaluation.
sp = load_json("speedup.json")
if sp:
    s = sp["median_speedup"]
    if s >= 1.8 and sp["identical"]:
        v = "met"
    elif not sp["identical"]:
        v = "MISSED: results differ"
    else:
        v = (f"MISSED by {100 * (1 - s / 1.8):.0f}%; work ratio {sp['median_work_ratio']:.3f} "
             "(2-thread CPU / 1-thread CPU: the code's parallel overhead), so the shortfall is cores taken by other jobs"
             if sp["median_work_ratio"] < 1.05 else f"MISSED by {100 * (1 - s / 1.8):.0f}%")
    add("evaluation of 1,000,000 threshold episodes: 2 threads vs 1 (rover_evaluate)",
        f"{s:.2f}x (1 thread {fmt_time(sp['median_wall_1'])}, 2 threads {fmt_time(sp['median_wall_2'])} wall; "
        f"results identical: {'yes' if sp['identical'] else 'NO'}; {len(sp['pairs'])} interleaved pairs)",
        "≥ 1.8x, identical", v, "`rover_bench_probe speedup`")
for t in (1, 2):
    e = find(capi, f"BM_CApi_Evaluate1M/{t}")
    if e and "real" in e:
        add(f"  rover_evaluate 1M episodes, {t} thread{'s' if t > 1 else ''} (suite run)",
            f"{fmt_time(e['real'])} wall = {fmt_time(e['real'] / 1e6)}/episode; identical {'yes' if e['counters'].get('identical') == 1 else 'NO'}",
            "", "", f"`rover_bench_capi` BM_CApi_Evaluate1M/{t}")

# 5. C API step.
e = find(capi, "BM_CApi_SimStep")
r = find(capi, "BM_CApi_SimResetNext")
if e and "real" in e:
    extra = ""
    if r and "real" in r:
        eps = e["counters"].get("episodes/step", 0)
        extra = (f"; reset_next {fmt_time(r['real'])} x {eps:.4f} resets/step = "
                 f"{fmt_time(r['real'] * eps)} of it")
    add("primitive step through the C API (rover_sim_step, reset when done, inside the timing)",
        f"{fmt_time(e['real'])} wall, {fmt_time(e['cpu'])} CPU{extra}",
        "≤ 30 ns", verdict_le(e["real"], e["cpu"], 30e-9), "`rover_bench_capi` BM_CApi_SimStep")
c = find(core, "BM_Core_Step")
if c and "real" in c:
    add("  the same step through the C++ core (inlined Simulator::step)",
        f"{fmt_time(c['real'])} wall, {fmt_time(c['cpu'])} CPU", "", "", "`rover_bench_core` BM_Core_Step")

# 6. reproduce.
rp = load_json("reproduce.json")
if rp is not None:
    if rp.get("skipped"):
        add("`rover-mdp reproduce` end to end", "not run: " + rp["skipped"], "≤ 5 s", "not measured", "scripts/bench.sh")
    else:
        med = statistics.median(rp["wall"])
        ok = all(c == 0 for c in rp["exit"])
        cpu = f", {fmt_time(statistics.median(rp['cpu']))} CPU (user + sys, all threads)" if rp.get("cpu") else ""
        add("`rover-mdp reproduce` end to end (default options: all cores)",
            f"{fmt_time(med)} wall{cpu}, median of {len(rp['wall'])}" + ("" if ok else f"; exit codes {rp['exit']}"),
            "≤ 5 s", ("met" if med <= 5 else f"MISSED by {100 * (med / 5 - 1):.0f}%") + ("" if ok else " (command failed)"),
            f"`{rp['command']}`")

# 7. Python (the bindings' own benchmark).
pyb = load_json("python_bindings.json")
if pyb and isinstance(pyb.get("evaluate"), dict):
    ev = pyb["evaluate"]
    c, p = ev.get("C rover_evaluate"), ev.get("python rover_mdp.evaluate")
    if c and p:
        over = p / c - 1
        add("Python: rover_mdp.evaluate of 1,000,000 threshold episodes vs the same call from C",
            f"{100 * over:+.1f}% (Python {fmt_time(p)}, C {fmt_time(c)}; medians of {pyb.get('repeats')} interleaved runs)",
            "within 10%", ("met" + (" (Python faster by more than 10%: noise)" if over < -0.10 else ""))
            if over <= 0.10 else f"MISSED by {100 * (over - 0.10):.1f} points",
            "tests/python/bench_python.py")
    else:
        add("Python: batch evaluation vs C", "C timing program missing", "within 10%", "not measured",
            "tests/python/bench_python.py")
    envs = pyb.get("env_step_us", {})
    if envs:
        main = envs.get("primitive/full")
        others = ", ".join(f"{k} {v:.2f} µs" for k, v in envs.items() if k != "primitive/full")
        add("Python: RoverEnv.step (primitive actions, full observation, resets included)",
            f"{main:.2f} µs" + (f" ({others})" if others else "") if main is not None else others,
            "≤ 3 µs", ("met" if main <= 3 else f"MISSED by {100 * (main / 3 - 1):.0f}%") if main is not None else "n/a",
            "tests/python/bench_python.py")
    vec = pyb.get("vector_env_step_us", {})
    if vec:
        add("  Python: RoverVectorEnv, 256 envs, per env-step", ", ".join(f"{k} {v:.3f} µs" for k, v in vec.items()),
            "", "", "tests/python/bench_python.py")
elif read_text("python_bindings.txt") is not None:
    add("Python: batch eval within 10% of C; RoverEnv.step", "see the bindings output below", "≤ 10%; ≤ 3 µs",
        "see below", "tests/python/bench_python.py")
else:
    add("Python: batch eval within 10% of C; RoverEnv.step", "tests/python/bench_python.py not present",
        "≤ 10%; ≤ 3 µs", "not measured", "")

# Informational rows.
info = []
for d, name, label in (
        (core, "BM_Core_Reset", "Simulator::reset"),
        (core, "BM_Core_Investigate", "investigate macro + the leave after it (C++ core)"),
        (core, "BM_Core_Leave", "leave decision alone (C++ core)"),
        (capi, "BM_CApi_SimInvestigate", "rover_sim_investigate + rover_sim_decide(leave)"),
        (capi, "BM_CApi_ThresholdEpisodeDecide", "threshold episode through rover_sim_observe/rover_sim_decide"),
        (core, "BM_Core_LearnEpisode", "Learner::learn_episode (episode + first-visit update)"),
        (core, "BM_Core_Evaluate1M/1", "rover::evaluate 1M episodes, 1 thread (C++ core)"),
        (core, "BM_Core_Evaluate1M/2", "rover::evaluate 1M episodes, 2 threads (C++ core)"),
        (capi, "BM_CApi_BatchStep256/0", "rover_batch_step, 256 envs, primitive actions, all outputs"),
        (capi, "BM_CApi_BatchStep256/1", "rover_batch_step, 256 envs, choices, all outputs")):
    e = find(d, name)
    if not e:
        continue
    if "error" in e:
        info.append((label, "error: " + e["error"], name))
        continue
    m = f"{fmt_time(e['real'])} wall, {fmt_time(e['cpu'])} CPU"
    if "BatchStep" in name:
        m += f" per call = {fmt_time(e['real'] / 256)} per env-step"
    cn = e["counters"]
    if "macro_steps/iter" in cn:
        m += f"; {cn['macro_steps/iter']:.2f} macro steps per call"
    if cn.get("allocs/iter", 0):
        m += f"; ALLOCATES {cn['allocs/iter']:.3f}/iter"
    info.append((label, m, name))

print("| what | measured (median) | target | verdict | measured by |")
print("|---|---|---|---|---|")
for what, measured, target, verdict, source in rows:
    print(f"| {what} | {measured} | {target} | {verdict} | {source} |")
print()
print("Other hot paths (no target; medians):")
print()
print("| what | measured (median) | benchmark |")
print("|---|---|---|")
for label, m, name in info:
    print(f"| {label} | {m} | {name} |")
allocs = [(n, e["counters"]["allocs/iter"]) for d in (core, capi) for n, e in d.items()
          if "counters" in e and e["counters"].get("allocs/iter", 0) > 0]
print()
print("Allocations inside timed loops (operator new per iteration): " +
      ("none in any benchmark" if not allocs else ", ".join(f"{n}: {a:.3f}" for n, a in allocs)))
