#!/usr/bin/python3
"""Where the shape of Table 2 and the learner's edge come from.

    PYTHONPATH=bindings/python /usr/bin/python3 examples/python/model_anatomy.py [--params FILE]

Two measurements on a model (the built-in defaults unless --params is given):

1. resource use of each threshold policy: sites visited and investigated per
   day, on how many days storage runs out and how much time is left then,
   and the share of investigations made with no storage left (pictures
   skipped, spectrometer only);
2. the best policy among those whose threshold varies with the time of day
   (one threshold per 2-hour bin of the paper's abstraction), found by
   coordinate search from the best constant threshold, against that
   constant threshold: the room the Monte Carlo learner has to win in.

docs/reproduction.md quotes this script's output on the defaults.
"""

import argparse
import statistics
import sys

import rover_mdp as rm

TIME_BINS = 6


def resource_use(model, threshold, episodes, seed):
    sites = investigations = without_storage = days_out = 0
    time_left_when_out = []
    with rm.Simulator(model, seed=seed) as sim:
        for episode in range(episodes):
            sim.reset(seed=seed, episode=episode)
            ran_out = False
            while not sim.done:
                obs = sim.observe()
                if obs["storage"] == 0 and not ran_out:
                    ran_out = True
                    time_left_when_out.append(obs["time"])
                investigate = obs["importance"] >= threshold
                sites += 1
                if investigate:
                    investigations += 1
                    without_storage += obs["storage"] == 0
                sim.decide(rm.Choice.INVESTIGATE if investigate else rm.Choice.LEAVE)
            days_out += ran_out
    return {
        "sites": sites / episodes,
        "investigations": investigations / episodes,
        "days_out": days_out / episodes,
        "time_left": statistics.median(time_left_when_out) if time_left_when_out else float("nan"),
        "without_storage": without_storage / investigations if investigations else 0.0,
    }


def per_bin_policy(abstraction, thresholds):
    choices = [1 if i >= thresholds[t] else 0 for t in range(TIME_BINS) for i in range(10)]
    return rm.TabularPolicy(abstraction, choices)


def best_time_varying(model, start, start_value, episodes, seed):
    """Coordinate search over per-bin thresholds 0..9 from the constant
    threshold `start` (whose mean on these episodes is `start_value`); every
    candidate is evaluated on the same episodes (common random numbers)."""
    abstraction = rm.Abstraction(model, time_bins=TIME_BINS)

    def value(th):
        return rm.evaluate(model, per_bin_policy(abstraction, th), episodes, seed=seed, returns=False).mean

    best = [start] * TIME_BINS
    best_value = start_value  # the per-bin table of a constant threshold is that threshold
    improved = True
    while improved:
        improved = False
        for t in range(TIME_BINS):
            for k in range(10):
                if k == best[t]:
                    continue
                candidate = best[:t] + [k] + best[t + 1:]
                v = value(candidate)
                if v > best_value:
                    best, best_value, improved = candidate, v, True
    return best, best_value


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", help="model parameter file (JSON); default: the built-in defaults")
    ap.add_argument("--days", type=int, default=4000, help="days simulated per threshold for resource use")
    ap.add_argument("--episodes", type=int, default=40000, help="episodes per candidate of the search")
    ap.add_argument("--seed", type=int, default=777)
    ap.add_argument("--quick", action="store_true", help="tiny sizes (a smoke test, not a measurement)")
    a = ap.parse_args(argv)
    if a.quick:
        a.days, a.episodes = 50, 500
    model = rm.Model.from_file(a.params) if a.params else rm.Model()

    print(f"resource use per threshold ({a.days} days each, seed {a.seed})")
    print("threshold  sites/day  investigated/day  days storage runs out  median time left then (h)"
          "  investigations without storage")
    for k in range(10):
        r = resource_use(model, k, a.days, a.seed)
        print(f"{k:9d}  {r['sites']:9.1f}  {r['investigations']:16.2f}  {r['days_out']:21.2f}"
              f"  {r['time_left']:26.1f}  {r['without_storage']:30.2f}")

    constant = {k: rm.evaluate(model, rm.ThresholdPolicy(k), a.episodes, seed=a.seed, returns=False).mean
                for k in range(10)}
    start = max(constant, key=constant.get)
    thresholds, value = best_time_varying(model, start, constant[start], a.episodes, a.seed)
    print(f"\nbest constant threshold: {start}, mean {constant[start]:.2f} ({a.episodes} episodes, seed {a.seed})")
    print(f"best per-time-bin thresholds found: {' '.join(map(str, thresholds))}, mean {value:.2f}, "
          f"{value - constant[start]:+.2f} over the best constant threshold")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
