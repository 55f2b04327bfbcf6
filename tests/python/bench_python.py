#!/usr/bin/env python3
"""Speed of the Python binding: prints a table of medians.

    ROVER_MDP_LIBRARY=build-py/src/librover-mdp.so.1 PYTHONPATH=bindings/python \\
        /usr/bin/python3 tests/python/bench_python.py [--c-bench PATH] [--repeats 7]

Measures
  1. rover_mdp.evaluate() of 1,000,000 threshold-policy episodes against the
     same rover_evaluate() call made from C (the program built from
     tests/python/bench_evaluate.c, target rover-mdp-bench-evaluate) and made
     directly through ctypes: the binding's per-call overhead should vanish;
  2. RoverEnv.step in microseconds per step (resets at episode ends included);
  3. RoverVectorEnv with 256 environments in microseconds per environment-step.

Every figure is the median of --repeats runs. Timings on a machine shared
with other jobs are noisy: rerun on a quiet machine for reference numbers.
"""

import argparse
import ctypes
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import rover_mdp as rm
from rover_mdp import _lib


def median_time(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), times


def find_c_bench(explicit):
    if explicit:
        return explicit
    env = os.environ.get("ROVER_BENCH_EVALUATE")
    if env:
        return env
    lib = Path(os.path.realpath(rm.library_path))
    candidate = lib.parents[1] / "tests" / "python" / "rover-mdp-bench-evaluate"
    return str(candidate) if candidate.exists() else None


def bench_evaluate(episodes, threads, repeats, c_bench):
    """The three ways of making the same call, interleaved run by run so that
    a change of machine load affects them alike."""
    model = rm.Model()
    policy = rm.ThresholdPolicy(3)
    out = _lib.Summary_c()
    buf = np.empty(episodes)
    ptr = buf.ctypes.data_as(_lib.P_D)

    def py():
        rm.evaluate(model, policy, episodes, seed=1, threads=threads)

    def raw():
        _lib.lib.rover_evaluate(model._h, policy._h, episodes, 1, threads, ctypes.byref(out), ptr, episodes)

    times = {"python rover_mdp.evaluate": [], "ctypes rover_evaluate (no wrapper)": [], "C rover_evaluate": []}
    means = set()
    for _ in range(repeats):
        times["python rover_mdp.evaluate"].append(median_time(py, 1)[0])
        times["ctypes rover_evaluate (no wrapper)"].append(median_time(raw, 1)[0])
        if c_bench:
            # two calls per process, the second one timed: warm, like the Python calls
            r = subprocess.run([c_bench, str(episodes), "3", str(threads), "2", "1"], capture_output=True,
                               text=True, check=True)
            t, mean = r.stdout.strip().splitlines()[-1].split()
            times["C rover_evaluate"].append(float(t))
            means.add(float(mean))
    rows = {k: statistics.median(v) for k, v in times.items() if v}
    if c_bench:
        py_mean = rm.evaluate(model, policy, episodes, seed=1, threads=threads, returns=False).mean
        rows["_same_mean"] = means == {py_mean}
    return rows


def bench_env(steps, repeats, **cfg):
    env = rm.RoverEnv(**cfg)
    n = env.action_space.n
    rng = np.random.default_rng(0)
    actions = [int(a) for a in rng.integers(n, size=steps)]

    def run():
        env.reset(seed=1)
        step, reset = env.step, env.reset
        for a in actions:
            if step(a)[2]:
                reset()

    t, _ = median_time(run, repeats)
    env.close()
    return t / steps * 1e6


def bench_sim(steps, repeats):
    sim = rm.Simulator(rm.Model(), 1)
    rng = np.random.default_rng(0)
    actions = [int(a) for a in rng.integers(4, size=steps)]

    def run():
        sim.reset(1, 0)
        step = sim.step
        for a in actions:
            if step(a)[1]:
                sim.reset_next()

    t, _ = median_time(run, repeats)
    return t / steps * 1e6


def bench_vector(num_envs, steps, repeats, **cfg):
    venv = rm.RoverVectorEnv(num_envs, **cfg)
    n = venv.single_action_space.n
    rng = np.random.default_rng(0)
    acts = [rng.integers(n, size=num_envs).astype(np.int32) for _ in range(64)]

    def run():
        venv.reset(seed=1)
        step = venv.step
        for i in range(steps):
            step(acts[i & 63])

    t, _ = median_time(run, repeats)
    venv.close()
    return t / (steps * num_envs) * 1e6


def bench_vector_raw(num_envs, steps, repeats, actions="primitive"):
    """rover_batch_step called through ctypes with everything preallocated:
    the floor under RoverVectorEnv.step."""
    venv = rm.RoverVectorEnv(num_envs, copy=False, actions=actions)
    n = venv.single_action_space.n
    rng = np.random.default_rng(0)
    acts = [rng.integers(n, size=num_envs).astype(np.int32) for _ in range(64)]  # as in bench_vector
    ptrs = [a.ctypes.data_as(_lib.P_I32) for a in acts]
    fn = _lib.lib.rover_batch_step
    h, obs, rew, term, ret = venv._h, venv._obs_p, venv._rew_p, venv._term_p, venv._ret_p

    def run():
        venv.reset(seed=1)
        for i in range(steps):
            fn(h, ptrs[i & 63], num_envs, obs, None, rew, term, ret)

    t, _ = median_time(run, repeats)
    venv.close()
    return t / (steps * num_envs) * 1e6


def main(argv=None):
    ap = argparse.ArgumentParser(description="rover_mdp Python binding benchmarks")
    ap.add_argument("--c-bench", help="path of rover-mdp-bench-evaluate (default: next to the library's build tree)")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--episodes", type=int, default=1_000_000)
    ap.add_argument("--threads", type=int, default=1, help="threads of the evaluation benchmark (0: one per core)")
    ap.add_argument("--env-steps", type=int, default=200_000)
    ap.add_argument("--vector-steps", type=int, default=2_000)
    ap.add_argument("--num-envs", type=int, default=256)
    ap.add_argument("--json", help="also write the results to this JSON file")
    ap.add_argument("--quick", action="store_true", help="tiny sizes (a smoke test, not a measurement)")
    args = ap.parse_args(argv)
    if args.quick:
        args.repeats, args.episodes, args.env_steps, args.vector_steps = 2, 20_000, 5_000, 100

    c_bench = find_c_bench(args.c_bench)
    load = os.getloadavg()
    print(f"rover-mdp {rm.version()} ({rm.library_path}); Python {sys.version.split()[0]}, NumPy {np.__version__}; "
          f"gymnasium {'yes' if rm.HAVE_GYMNASIUM else 'no'}")
    print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on {os.cpu_count()} cores; "
          f"medians of {args.repeats} runs")
    results = {}

    ev = bench_evaluate(args.episodes, args.threads, args.repeats, c_bench)
    print()
    print(f"| evaluate {args.episodes:,} episodes, threshold 3, threads={args.threads} | seconds | vs C |")
    print("|---|---:|---:|")
    c = ev.get("C rover_evaluate")
    for name in ("C rover_evaluate", "ctypes rover_evaluate (no wrapper)", "python rover_mdp.evaluate"):
        if name in ev:
            ratio = f"{ev[name] / c:.3f}" if c else "n/a"
            print(f"| {name} | {ev[name]:.4f} | {ratio} |")
    if c is None:
        print("(C timing program not found: build target rover-mdp-bench-evaluate or pass --c-bench)")
    elif not ev["_same_mean"]:
        print("WARNING: the C and Python evaluations gave different means")
    results["evaluate"] = {k: v for k, v in ev.items() if not k.startswith("_")}

    print()
    print(f"| RoverEnv.step ({args.env_steps:,} steps, resets included) | µs per step |")
    print("|---|---:|")
    envs = {}
    for actions in ("primitive", "macro"):
        for observation in ("full", "abstract"):
            us = bench_env(args.env_steps, args.repeats, actions=actions, observation=observation)
            envs[f"{actions}/{observation}"] = us
            print(f"| actions={actions}, observation={observation} | {us:.2f} |")
    us = bench_sim(args.env_steps, args.repeats)
    envs["Simulator.step"] = us
    print(f"| (reference) Simulator.step, primitive | {us:.2f} |")
    results["env_step_us"] = envs

    print()
    print(f"| RoverVectorEnv, {args.num_envs} envs, {args.vector_steps:,} steps | µs per env-step |")
    print("|---|---:|")
    vec = {}
    for actions in ("primitive", "macro"):
        for copy in (True, False):
            us = bench_vector(args.num_envs, args.vector_steps, args.repeats, actions=actions, copy=copy)
            vec[f"{actions}/copy={copy}"] = us
            print(f"| actions={actions}, observation=full, copy={copy} | {us:.3f} |")
    for actions in ("primitive", "macro"):
        us = bench_vector_raw(args.num_envs, args.vector_steps, args.repeats, actions)
        vec[f"raw rover_batch_step {actions}"] = us
        print(f"| (reference) rover_batch_step through ctypes, actions={actions}, no wrapper | {us:.3f} |")
    results["vector_env_step_us"] = vec

    if args.json:
        with open(args.json, "w") as f:
            json.dump({"load_average": load, "repeats": args.repeats, **results}, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
