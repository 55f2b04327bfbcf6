#!/usr/bin/python3
"""Pure-Python reference implementation of the rover-mdp model.

A straightforward transcription of the C++ simulator (src/sim/simulator.hpp,
src/sim/model.cpp, src/sim/rng.hpp) and of the threshold-policy evaluation
(src/eval/evaluate.hpp), standard library only. It draws the same random
numbers in the same order from the same PCG32 streams and does the same IEEE
double arithmetic in the same order, so episode (seed, e) gives a return
bit-identical to the library's. Its two uses:

  * a test oracle (``check``): per-episode returns compared exactly with the
    library for thresholds 0..9, and Table 2 means compared statistically on
    independent seeds;
  * the baseline of the speed comparison (``bench``): episodes per second of
    the threshold-3 policy.

Model parameters come from a JSON file in the format of rover_model_to_json()
(src/model/params_json.cpp), so the reference follows recalibration: the
library itself dumps its defaults (see reference_helper.c).

Usage:
  rover_reference.py returns --params P --threshold T --episodes N --seed S
  rover_reference.py table   --params P --episodes N --seed S
  rover_reference.py bench   --params P [--threshold 3] [--episodes N] [--repetitions R]
  rover_reference.py check   --helper PATH [--episodes 2000] [--seed 1]
  rover_reference.py selftest
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

# ---------------------------------------------------------------------------
# Random numbers: src/sim/rng.hpp and pcg_random.hpp's pcg32
# (setseq_xsh_rr_64_32: specific stream, output from the previous state).

MASK64 = (1 << 64) - 1
MASK32 = (1 << 32) - 1
PCG_MULTIPLIER = 6364136223846793005

STREAM_ENVIRONMENT = 0
STREAM_EXPLORATION = 1


def splitmix64(x):
    x = (x + 0x9E3779B97F4A7C15) & MASK64
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & MASK64
    return x ^ (x >> 31)


class Rng:
    """PCG32 keyed by (seed, episode, stream), as rover::Rng."""

    __slots__ = ("state", "inc")

    def __init__(self):
        self.state = 0
        self.inc = 1

    def seed(self, seed, episode, stream):
        k = splitmix64(splitmix64(seed & MASK64) ^ stream)
        state = splitmix64(k ^ (episode & MASK64))
        sequence = splitmix64(state ^ 0xD1B54A32D192ED03)
        # pcg32(state, sequence): inc = (sequence << 1) | 1; the constructor's
        # state_ = bump(state + inc), which is the C pcg32_srandom_r sequence
        # "state = 0; step; state += seed; step".
        self.inc = ((sequence << 1) | 1) & MASK64
        self.state = ((state + self.inc) * PCG_MULTIPLIER + self.inc) & MASK64

    def next(self):
        old = self.state
        self.state = (old * PCG_MULTIPLIER + self.inc) & MASK64
        # XSH-RR 64/32: xorshift by 18, take bits 27..58, rotate right by the top 5 bits.
        x = ((old ^ (old >> 18)) >> 27) & MASK32
        rot = old >> 59
        return ((x >> rot) | (x << ((-rot) & 31))) & MASK32

    def uniform(self):
        """Uniform on [0, 1): the output times 2^-32."""
        return self.next() * (1.0 / 4294967296.0)

    def below(self, n):
        """Uniform integer in [0, n): floor(output * n / 2^32)."""
        return (self.next() * n) >> 32


# ---------------------------------------------------------------------------
# Parameters and the derived model: src/model/params.cpp, src/sim/model.cpp.

PARAMETER_NAMES = (
    "day_length", "battery_capacity", "battery_initial", "storage_capacity",
    "picture_time_min", "picture_time_max", "picture_energy", "picture_storage_probability",
    "spectrometer_time_min", "spectrometer_time_max", "spectrometer_energy",
    "spectrometer_success_easy", "spectrometer_success_medium", "spectrometer_success_hard",
    "wait_time", "wait_recharge_rate",
    "traverse_time_min", "traverse_time_max", "traverse_energy_rate",
    "reward_pictures0_spectrometer0", "reward_pictures1_spectrometer0", "reward_pictures2_spectrometer0",
    "reward_pictures0_spectrometer1", "reward_pictures1_spectrometer1", "reward_pictures2_spectrometer1",
    "start_importance", "start_difficulty", "investigate_max_spectrometer_runs",
    "candidate_sites", "candidate_importance_correlation", "hidden_difficulty", "difficulty_indication_accuracy",
)


# The parameters added after release 1.1, with their defaults from
# docs/model.md: a written parameter file leaves them out when they are at
# their default (docs/formats.md, "Written form").
LATER_PARAMETER_DEFAULTS = {
    "candidate_sites": 1, "candidate_importance_correlation": 0.0, "hidden_difficulty": 0,
    "difficulty_indication_accuracy": 0.6,
}


def load_params(path):
    """Reads a parameter file as written by rover_model_to_json().

    The file must name every parameter of release 1.1 this reference knows:
    the reference has no defaults of its own for those, so that it can never
    silently run a model other than the library's. A later parameter that
    is absent takes its documented default, as in the library.
    """
    with open(path, "r", encoding="utf-8") as f:
        doc = json.load(f)
    if doc.get("format", "rover-mdp/params") != "rover-mdp/params":
        raise ValueError(f"{path}: not a rover-mdp/params document")
    if doc.get("version", 1) != 1:
        raise ValueError(f"{path}: version {doc.get('version')} is not 1")
    params = {k: v for k, v in doc.items() if k not in ("format", "version")}
    for k, v in LATER_PARAMETER_DEFAULTS.items():
        params.setdefault(k, v)
    missing = [n for n in PARAMETER_NAMES if n not in params]
    unknown = [n for n in params if n not in PARAMETER_NAMES]
    if missing or unknown:
        raise ValueError(f"{path}: missing parameters {missing}, unknown parameters {unknown} "
                         "(the model changed: update tests/reference/rover_reference.py)")
    return params


class Model:
    """The immutable model with its derived quantities (rover::Model)."""

    def __init__(self, p):
        g = lambda name: float(p[name])  # every parameter is a double in the library
        self.day_length = g("day_length")
        self.window_low = self.day_length / 3.0
        self.window_high = 2.0 * self.day_length / 3.0
        self.battery_capacity = g("battery_capacity")
        self.battery_initial = g("battery_initial")
        self.storage_capacity = int(g("storage_capacity"))
        self.picture_time_min = g("picture_time_min")
        self.picture_time_span = g("picture_time_max") - self.picture_time_min
        self.picture_energy = g("picture_energy")
        self.picture_storage_probability = g("picture_storage_probability")
        self.spectrometer_time_min = g("spectrometer_time_min")
        self.spectrometer_time_span = g("spectrometer_time_max") - self.spectrometer_time_min
        self.spectrometer_energy = g("spectrometer_energy")
        self.spectrometer_success = (g("spectrometer_success_easy"), g("spectrometer_success_medium"),
                                     g("spectrometer_success_hard"))
        self.wait_time = g("wait_time")
        self.wait_recharge_rate = g("wait_recharge_rate")
        self.traverse_time_min = g("traverse_time_min")
        self.traverse_time_span = g("traverse_time_max") - self.traverse_time_min
        self.traverse_energy_rate = g("traverse_energy_rate")
        self.traverse_energy_max = self.traverse_energy_rate * g("traverse_time_max")
        # reward[pictures][spectrometer]
        self.reward = ((g("reward_pictures0_spectrometer0"), g("reward_pictures0_spectrometer1")),
                       (g("reward_pictures1_spectrometer0"), g("reward_pictures1_spectrometer1")),
                       (g("reward_pictures2_spectrometer0"), g("reward_pictures2_spectrometer1")))
        self.start_importance = int(g("start_importance"))
        self.start_difficulty = int(g("start_difficulty"))
        self.max_spectrometer_runs = int(g("investigate_max_spectrometer_runs"))
        # The variants (docs/model.md, "Variants").
        self.candidate_sites = int(g("candidate_sites"))
        self.candidate_importance_correlation = g("candidate_importance_correlation")
        self.hidden_difficulty = int(g("hidden_difficulty"))
        self.difficulty_indication_accuracy = g("difficulty_indication_accuracy")


# ---------------------------------------------------------------------------
# The simulator: src/sim/simulator.hpp, rule for rule.

LEAVE, PICTURE, SPECTROMETER, WAIT = 0, 1, 2, 3
CHOICE_LEAVE, CHOICE_INVESTIGATE = 0, 1


def _clamp(v, lo, hi):  # std::clamp
    return lo if v < lo else (hi if hi < v else v)


class Simulator:
    def __init__(self, model, seed=0):
        self.m = model
        self.rng = Rng()
        self.reset(seed, 0)

    def reset(self, seed, episode):
        m = self.m
        self.rng.seed(seed, episode, STREAM_ENVIRONMENT)
        self.time = m.day_length
        self.battery = m.battery_initial
        self.storage = m.storage_capacity
        self.difficulty = m.start_difficulty
        self.importance = m.start_importance
        self.pictures = 0
        self.spectrometer = False
        self.at_site = True
        self.site_difficulty = m.start_difficulty  # self.difficulty is what the rover sees
        self.failed_runs = 0
        self.good_runs = 0
        self.start_site = True
        self.candidates = []
        self.total = 0.0
        self.steps = 0
        self.done = False

    def in_window(self):
        return self.m.window_low <= self.time <= self.m.window_high

    def affordable(self, energy):
        return self.in_window() or self.battery >= energy

    def site_value(self):
        if not self.at_site:
            return 0.0
        return self.importance * self.m.reward[self.pictures][1 if self.spectrometer else 0]

    def advance(self, tau, energy, recharge):
        """Moves the clock by tau hours; returns False if the day ended first."""
        m = self.m
        t0 = self.time
        t1 = t0 - tau if t0 > tau else 0.0
        net = recharge - energy / tau
        cap = m.battery_capacity
        b = self.battery
        if t0 > m.window_high:  # morning part
            length = t0 - (m.window_high if t1 < m.window_high else t1)
            b = _clamp(b + net * length, 0.0, cap)
        if t0 >= m.window_low and t1 <= m.window_high:  # touches the window
            b = cap
        if t1 < m.window_low:  # afternoon part
            length = (m.window_low if m.window_low < t0 else t0) - t1
            b = _clamp(b + net * length, 0.0, cap)
        self.battery = b
        self.time = t1
        if t0 <= tau:
            self.done = True
            return False
        return True

    def wait(self):
        self.advance(self.m.wait_time, 0.0, self.m.wait_recharge_rate)

    def step(self, action):
        m = self.m
        rng = self.rng
        self.steps += 1
        r = 0.0
        if action == LEAVE:
            if not self.affordable(m.traverse_energy_max):
                self.wait()
            else:
                self.draw_candidates()
                r = self.drive(self.default_candidate())
        elif action == PICTURE:
            if self.storage == 0 or not self.affordable(m.picture_energy):
                self.wait()
            else:
                tau = m.picture_time_min + m.picture_time_span * rng.uniform()
                fills = rng.uniform() < m.picture_storage_probability
                if self.advance(tau, m.picture_energy, 0.0):
                    self.pictures = min(self.pictures + 1, 2)
                    if fills:
                        self.storage -= 1
        elif action == SPECTROMETER:
            if not self.affordable(m.spectrometer_energy):
                self.wait()
            else:
                tau = m.spectrometer_time_min + m.spectrometer_time_span * rng.uniform()
                success = rng.uniform() < m.spectrometer_success[self.site_difficulty]
                if self.advance(tau, m.spectrometer_energy, 0.0):
                    if success:
                        self.spectrometer = True
                    if m.hidden_difficulty:
                        if success:
                            self.good_runs += 1
                        else:
                            self.failed_runs += 1
        elif action == WAIT:
            self.wait()
        else:
            raise ValueError(f"action {action} is not a primitive action")
        return self.finish(r)

    def finish(self, r):
        if self.done:
            # The data of the site the rover is at when the day ends count.
            r += self.site_value()
            self.at_site = False
        self.total += r
        return r

    # The variants: docs/model.md, "Candidate sites" and "Hidden difficulty".

    def draw_candidates(self):
        m, rng = self.m, self.rng
        self.candidates = []
        for _ in range(m.candidate_sites):
            tau = m.traverse_time_min + m.traverse_time_span * rng.uniform()
            importance = rng.below(10)
            difficulty = rng.below(3)
            rho = m.candidate_importance_correlation
            if rho > 0.0 and rng.uniform() < rho:
                importance = self.importance
            self.candidates.append((tau, importance, difficulty))

    def default_candidate(self):
        best = 0
        for c in range(1, len(self.candidates)):
            if self.candidates[c][1] > self.candidates[best][1]:
                best = c
        return best

    def drive(self, c):
        m = self.m
        tau, importance, difficulty = self.candidates[c]
        seen = difficulty
        if m.hidden_difficulty:
            q = m.difficulty_indication_accuracy
            u = self.rng.uniform()
            if u < q:
                seen = difficulty
            elif u < q + (1.0 - q) / 2.0:
                seen = (difficulty + 1) % 3
            else:
                seen = (difficulty + 2) % 3
        r = self.site_value()
        self.at_site = False
        if self.advance(tau, m.traverse_energy_rate * tau, 0.0):
            self.at_site = True
            self.importance = importance
            self.difficulty = seen
            self.site_difficulty = difficulty
            self.pictures = 0
            self.spectrometer = False
            self.failed_runs = 0
            self.good_runs = 0
            self.start_site = False
        return r

    def depart(self):
        """rover_sim_depart: (departed, reward)."""
        if not self.affordable(self.m.traverse_energy_max):
            return False, self.step(LEAVE)
        self.draw_candidates()
        return True, 0.0

    def leave_to(self, c):
        self.steps += 1
        return self.finish(self.drive(c))

    def belief(self):
        if self.start_site:
            w = [0.0, 0.0, 0.0]
            w[self.site_difficulty] = 1.0
            return w
        q = self.m.difficulty_indication_accuracy
        o = (1.0 - q) / 2.0
        s = self.m.spectrometer_success

        def normalise(w):
            t = (w[0] + w[1]) + w[2]
            return [x / t for x in w]

        w = normalise([q if d == self.difficulty else o for d in range(3)])
        for _ in range(self.failed_runs):
            w = normalise([w[d] * (1.0 - s[d]) for d in range(3)])
        for _ in range(self.good_runs):
            w = normalise([w[d] * s[d] for d in range(3)])
        return w

    def investigate(self):
        r = 0.0
        while not self.done and self.pictures < 2 and self.storage > 0:
            r += self.step(PICTURE)
        runs = 0
        max_runs = self.m.max_spectrometer_runs
        while not self.done and not self.spectrometer and (max_runs == 0 or runs < max_runs):
            if self.affordable(self.m.spectrometer_energy):
                runs += 1
            r += self.step(SPECTROMETER)
        return r

    def leave(self):
        r = 0.0
        while not self.done:
            drives = self.affordable(self.m.traverse_energy_max)
            r += self.step(LEAVE)
            if drives:
                break
        return r

    def decide(self, choice):
        r = 0.0
        if choice == CHOICE_INVESTIGATE:
            r += self.investigate()
        r += self.leave()
        return r


def run_episode(sim, threshold, seed, episode):
    """One episode of the threshold policy (rover::run_episode)."""
    sim.reset(seed, episode)
    while not sim.done:
        sim.decide(CHOICE_INVESTIGATE if sim.importance >= threshold else CHOICE_LEAVE)
    return sim.total


def episode_trace(sim, threshold, seed, episode):
    """One threshold-policy episode as the helper's "trace" prints it: the
    time and battery at every decision and at the end, the return, the steps."""
    sim.reset(seed, episode)
    points = []
    while True:
        points.append(f"{sim.time.hex()},{sim.battery.hex()};")
        if sim.done:
            break
        sim.decide(CHOICE_INVESTIGATE if sim.importance >= threshold else CHOICE_LEAVE)
    return "".join(points) + f" {sim.total.hex()} {sim.steps}"


def episode_choose(sim, threshold, seed, episode):
    """One episode as the helper's "choose" prints it (the variants through
    rover_sim_depart / rover_sim_candidates / rover_sim_leave_to / rover_sim_belief)."""
    m = sim.m
    sim.reset(seed, episode)
    out = []
    h = lambda x: float(x).hex()
    while True:
        out += [h(sim.time), h(sim.battery), str(sim.difficulty), str(sim.importance)]
        if m.hidden_difficulty:
            out += [h(x) for x in sim.belief()]
        if sim.done:
            break
        if sim.importance >= threshold:
            steps0 = sim.steps
            sim.investigate()
            out += ["I", str(sim.steps - steps0)]
            if m.hidden_difficulty:
                out += [h(x) for x in sim.belief()]
            if sim.done:
                continue
        if m.candidate_sites > 1:
            while True:
                departed, _ = sim.depart()
                out += ["D", "1" if departed else "0"]
                if departed or sim.done:
                    break
            if sim.done:
                continue
            pick = 0
            for c, (tau, importance, difficulty) in enumerate(sim.candidates):
                out += [str(importance), str(-1 if m.hidden_difficulty else difficulty), h(tau)]
                if tau < sim.candidates[pick][0]:
                    pick = c
            r = sim.leave_to(pick)
            out += ["L", str(pick), h(r)]
        else:
            r = sim.decide(CHOICE_LEAVE)
            out += ["L", h(r)]
    out += [h(sim.total), str(sim.steps)]
    return " ".join(out)


def canonical_tokens(line):
    """Hexadecimal doubles through float.fromhex (C's %a and Python's hex() differ in form)."""
    return " ".join(float.fromhex(t).hex() if "p" in t else t for t in line.split())


# Variant models checked exactly (docs/model.md, "Variants"), each on top of
# the model under test.
VARIANTS = {
    "candidates 4": {"candidate_sites": 4},
    "candidates 3, correlation 0.5, hidden": {"candidate_sites": 3, "candidate_importance_correlation": 0.5,
                                              "hidden_difficulty": 1, "difficulty_indication_accuracy": 0.7},
    "hidden, accuracy 0.5": {"hidden_difficulty": 1, "difficulty_indication_accuracy": 0.5},
    "candidates 8, correlation 1": {"candidate_sites": 8, "candidate_importance_correlation": 1.0},
}


def _canonical_trace_line(line):
    """The helper prints C99 %a; normalise every number through float.fromhex."""
    states, ret, steps = line.rsplit(" ", 2)
    pts = []
    for p in states.split(";"):
        if p:
            t, b = p.split(",")
            pts.append(f"{float.fromhex(t).hex()},{float.fromhex(b).hex()};")
    return "".join(pts) + f" {float.fromhex(ret).hex()} {int(steps)}"


def episode_returns(model, threshold, episodes, seed, start=0):
    sim = Simulator(model, seed)
    return [run_episode(sim, threshold, seed, e) for e in range(start, start + episodes)]


def summary(values):
    n = len(values)
    mean = math.fsum(values) / n
    sd = statistics.stdev(values) if n > 1 else 0.0
    return mean, sd, sd / math.sqrt(n)


# ---------------------------------------------------------------------------
# Command line.

def cmd_returns(a):
    model = Model(load_params(a.params))
    for g in episode_returns(model, a.threshold, a.episodes, a.seed, a.start):
        print(g.hex())
    return 0


def cmd_table(a):
    model = Model(load_params(a.params))
    print("threshold mean sd se")
    for t in range(10):
        mean, sd, se = summary(episode_returns(model, t, a.episodes, a.seed))
        print(f"{t} {mean:.4f} {sd:.4f} {se:.4f}")
    return 0


def cmd_bench(a):
    """Episodes per second of the threshold policy, median of repetitions."""
    model = Model(load_params(a.params))
    sim = Simulator(model, a.seed)
    rates = []
    cpu_us = []
    checksum = 0.0
    for _ in range(a.repetitions):
        t0 = time.perf_counter()
        c0 = time.process_time()
        for e in range(a.episodes):
            checksum += run_episode(sim, a.threshold, a.seed, e)
        dt = time.perf_counter() - t0
        cpu_us.append(1e6 * (time.process_time() - c0) / a.episodes)
        rates.append(a.episodes / dt)
    med = statistics.median(rates)
    out = {
        "implementation": "pure-python reference",
        "python": sys.version.split()[0],
        "executable": sys.executable,
        "threshold": a.threshold,
        "episodes_per_repetition": a.episodes,
        "repetitions": a.repetitions,
        "episodes_per_second_median": med,
        "us_per_episode_median": 1e6 / med,
        "cpu_us_per_episode_median": statistics.median(cpu_us),
        "episodes_per_second_all": rates,
        "checksum": checksum,
    }
    print(json.dumps(out, indent=2))
    return 0


# A valid but resource-starved model (see cmd_check).
STRESS_OVERRIDES = {
    "battery_capacity": 2.0,
    "battery_initial": 1.0,
    "storage_capacity": 2,
    "picture_energy": 0.9,
    "picture_storage_probability": 0.6,
    "spectrometer_energy": 1.5,
    "wait_recharge_rate": 0.3,
    "traverse_energy_rate": 4.0,
    "start_importance": 7,
    "start_difficulty": 2,
    "investigate_max_spectrometer_runs": 3,
}


def _helper(helper, *args):
    res = subprocess.run([helper, *map(str, args)], capture_output=True, text=True)
    if res.returncode != 0:
        raise SystemExit(f"reference check: {helper} {' '.join(map(str, args))} failed "
                         f"(status {res.returncode}): {res.stderr.strip()}")
    return res.stdout


def cmd_check(a):
    """Compares the reference with the library through the C helper program."""
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        params_path = a.params
        if not params_path:
            params_path = os.path.join(tmp, "params.json")
            with open(params_path, "w", encoding="utf-8") as f:
                f.write(_helper(a.helper, "params"))
        params = load_params(params_path)
        model = Model(params)
        print(f"model: {params_path}")

        def exact(label, model, params_path, episodes, seed, means=None):
            nonlocal failures
            print(f"exact ({label}): {episodes} episodes of seed {seed} for thresholds 0..9")
            for t in range(10):
                out = _helper(a.helper, "returns", t, episodes, seed, params_path)
                lib = [float.fromhex(x) for x in out.split()]
                ref = episode_returns(model, t, episodes, seed)
                if len(lib) != len(ref):
                    print(f"  threshold {t}: library gave {len(lib)} returns, expected {len(ref)}")
                    failures += 1
                    continue
                bad = [e for e in range(len(ref)) if lib[e] != ref[e]]
                if bad:
                    e = bad[0]
                    print(f"  threshold {t}: {len(bad)} of {len(ref)} episodes differ; first: episode {e}: "
                          f"library {lib[e]!r} ({lib[e].hex()}), reference {ref[e]!r} ({ref[e].hex()})")
                    failures += 1
                else:
                    print(f"  threshold {t}: all {len(ref)} returns bit-identical (mean {summary(ref)[0]:.3f})")
                if means is not None:
                    means[t] = summary(lib)

        # (a) Exact: per-episode returns of the same (seed, episode).
        lib_means = {}
        exact("model under test", model, params_path, a.episodes, a.seed, lib_means)

        # (a'') Exact continuous state: time and battery at every decision.
        # Returns are sums of importance x f(pictures, spectrometer), so an
        # arithmetic difference (for example FMA contraction) could hide
        # behind identical returns; the state at each decision cannot.
        n_trace = max(100, a.episodes // 10)
        print(f"exact state (model under test): time and battery at every decision, {n_trace} episodes "
              f"of seed {a.seed} for thresholds 0..9")
        for t in range(10):
            lib = [_canonical_trace_line(x) for x in
                   _helper(a.helper, "trace", t, n_trace, a.seed, params_path).splitlines()]
            sim = Simulator(model, a.seed)
            ref = [episode_trace(sim, t, a.seed, e) for e in range(n_trace)]
            bad = [e for e in range(min(len(lib), len(ref))) if lib[e] != ref[e]]
            if bad or len(lib) != len(ref):
                e = bad[0] if bad else min(len(lib), len(ref))
                print(f"  threshold {t}: {len(bad)} of {len(ref)} episodes differ; first: episode {e}")
                if bad:
                    for k, (x, y) in enumerate(zip(lib[e].split(";"), ref[e].split(";"))):
                        if x != y:
                            print(f"    decision {k}: library {x} reference {y}")
                            break
                failures += 1
            else:
                points = sum(x.count(";") for x in ref)
                print(f"  threshold {t}: {points} states bit-identical")

        # (a') Exact on a resource-starved variant of the same model, which
        # exercises the rules the default model rarely reaches: waiting for
        # the battery, storage running out, the spectrometer run limit, a
        # non-zero start site. The library loads the file, so the JSON
        # round trip is checked too.
        stress = dict(params)
        stress.update(STRESS_OVERRIDES)
        # Keep the variant valid whatever the recalibrated traversal times
        # are: the longest drive must fit in the (small) battery.
        stress["traverse_energy_rate"] = min(STRESS_OVERRIDES["traverse_energy_rate"],
                                             0.9 * stress["battery_capacity"] / float(stress["traverse_time_max"]))
        stress_path = os.path.join(tmp, "stress.json")
        with open(stress_path, "w", encoding="utf-8") as f:
            json.dump({"format": "rover-mdp/params", "version": 1, **stress}, f, indent=2)
        exact("resource-starved variant", Model(stress), stress_path, max(200, a.episodes // 4), a.seed + 7)

        # (c) Exact on the model variants: the threshold policy's returns
        # (the default candidate), and the experimental calls (a chosen
        # candidate, the belief) through the helper's "choose" trace.
        for label, overrides in VARIANTS.items():
            variant = dict(params)
            variant.update(overrides)
            vpath = os.path.join(tmp, "variant.json")
            with open(vpath, "w", encoding="utf-8") as f:
                json.dump({"format": "rover-mdp/params", "version": 1, **variant}, f, indent=2)
            vmodel = Model(variant)
            exact("variant: " + label, vmodel, vpath, max(200, a.episodes // 4), a.seed + 11)
            n_choose = max(50, a.episodes // 20)
            for t in (0, 5):
                lib = [canonical_tokens(x) for x in _helper(a.helper, "choose", t, n_choose, a.seed, vpath).splitlines()]
                sim = Simulator(vmodel, a.seed)
                ref = [canonical_tokens(episode_choose(sim, t, a.seed, e)) for e in range(n_choose)]
                bad = [e for e in range(min(len(lib), len(ref))) if lib[e] != ref[e]]
                if bad or len(lib) != len(ref):
                    e = bad[0] if bad else min(len(lib), len(ref))
                    print(f"  variant {label}, choose trace, threshold {t}: {len(bad)} of {len(ref)} episodes differ; "
                          f"first: episode {e}")
                    if bad:
                        x, y = lib[e].split(), ref[e].split()
                        k = next((i for i in range(min(len(x), len(y))) if x[i] != y[i]), min(len(x), len(y)))
                        print(f"    token {k}: library {' '.join(x[max(0, k - 4):k + 4])} | "
                              f"reference {' '.join(y[max(0, k - 4):k + 4])}")
                    failures += 1
                else:
                    print(f"  variant {label}, choose trace, threshold {t}: {len(ref)} episodes, "
                          f"{sum(len(x.split()) for x in ref)} tokens bit-identical")

        # (b) Statistical: Table 2 means of the reference on another seed
        # against the library's, within 4 combined standard errors. With
        # independent streams this is a real test of the distribution, not a
        # consequence of (a).
        other = a.seed + 1000003
        print(f"statistical: reference on seed {other} vs library on seed {a.seed}, "
              f"|difference| <= 4 combined standard errors")
        print("  threshold  library mean (se)   reference mean (se)   z")
        for t in range(10):
            if t not in lib_means:
                continue
            lm, _, lse = lib_means[t]
            rm, _, rse = summary(episode_returns(model, t, a.episodes, other))
            se = math.hypot(lse, rse)
            z = (rm - lm) / se if se > 0 else (0.0 if rm == lm else math.inf)
            ok = abs(z) <= 4.0
            failures += 0 if ok else 1
            print(f"  {t:9d}  {lm:8.3f} ({lse:5.3f})    {rm:8.3f} ({rse:5.3f})      {z:+.2f}{'' if ok else '  FAIL'}")
    print("reference check: " + ("PASS" if failures == 0 else f"FAIL ({failures} problems)"))
    return 0 if failures == 0 else 1


def cmd_selftest(_a):
    """Known answers of the generator, independent of the library."""
    # pcg32 reference vector (pcg-c-basic, pcg32-demo: seed 42, stream 54).
    r = Rng()
    r.inc = ((54 << 1) | 1) & MASK64
    r.state = ((42 + r.inc) * PCG_MULTIPLIER + r.inc) & MASK64
    got = [r.next() for _ in range(6)]
    want = [0xa15c02b7, 0x7b47f409, 0xba1d3330, 0x83d2f293, 0xbfa4784b, 0xcbed606e]
    ok = got == want
    print("pcg32(42, 54): " + " ".join(f"0x{x:08x}" for x in got) + ("  OK" if ok else "  WANT " + str(want)))
    return 0 if ok else 1


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)

    p = sub.add_parser("returns", help="print per-episode returns (float.hex) of a threshold policy")
    p.add_argument("--params", required=True)
    p.add_argument("--threshold", type=int, default=3)
    p.add_argument("--episodes", type=int, default=10)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--start", type=int, default=0)
    p.set_defaults(fn=cmd_returns)

    p = sub.add_parser("table", help="Table 2: mean, sd and se of thresholds 0..9")
    p.add_argument("--params", required=True)
    p.add_argument("--episodes", type=int, default=500)
    p.add_argument("--seed", type=int, default=1)
    p.set_defaults(fn=cmd_table)

    p = sub.add_parser("bench", help="episodes per second of a threshold policy (JSON)")
    p.add_argument("--params", required=True)
    p.add_argument("--threshold", type=int, default=3)
    p.add_argument("--episodes", type=int, default=20000)
    p.add_argument("--repetitions", type=int, default=5)
    p.add_argument("--seed", type=int, default=1)
    p.set_defaults(fn=cmd_bench)

    p = sub.add_parser("check", help="compare with the library (exact and statistical)")
    p.add_argument("--helper", required=True, help="path of the rover_reference_helper program")
    p.add_argument("--params", default=None, help="parameter file (default: the library's defaults)")
    p.add_argument("--episodes", type=int, default=2000)
    p.add_argument("--seed", type=int, default=1)
    p.set_defaults(fn=cmd_check)

    p = sub.add_parser("selftest", help="known-answer test of the PCG32 generator")
    p.set_defaults(fn=cmd_selftest)

    a = ap.parse_args(argv)
    return a.fn(a)


if __name__ == "__main__":
    sys.exit(main())
