#!/usr/bin/python3
"""rover_mdp in five minutes: a model, a simulated day, threshold policies,
learning as in the paper, and a t-test.

    PYTHONPATH=bindings/python /usr/bin/python3 examples/python/quickstart.py
"""

import sys

import rover_mdp as rm


def main(learn_episodes=200_000, eval_episodes=20_000):
    print(f"rover-mdp {rm.version()} from {rm.library_path}")

    # The model: every parameter is an attribute (and a dict item).
    model = rm.Model()
    print(f"day length {model.day_length} h, battery {model.battery_capacity} Ah, "
          f"storage {model.storage_capacity:g} M ({len(model)} parameters)")

    # One day, by hand: investigate sites of importance >= 3, leave the others.
    with rm.Simulator(model, seed=1) as sim:
        sites = 0
        while not sim.done:
            obs = sim.observe()
            choice = rm.Choice.INVESTIGATE if obs["importance"] >= 3 else rm.Choice.LEAVE
            sim.decide(choice)
            sites += 1
        print(f"one day: {sites} sites, return {sim.total_reward:g}, {sim.step_count} primitive steps")

    # The threshold policies of the paper's Table 2, evaluated in C.
    results = {}
    for threshold in range(10):
        res = rm.evaluate(model, rm.ThresholdPolicy(threshold), eval_episodes, seed=2001)
        results[threshold] = res
        print(f"threshold {threshold}: mean {res.mean:7.2f}  sd {res.sd:6.2f}  se {res.se:5.2f}")
    best = max(results, key=lambda t: results[t].mean)
    print(f"best threshold: {best}")

    # First-visit Monte Carlo control with the paper's settings (alpha 0.01, epsilon 0.3).
    learner = rm.Learner(model, rm.Abstraction(model, time_bins=6), seed=7)
    learner.run(learn_episodes)
    policy = learner.policy()
    print(f"learned thresholds per time bin (start of day first): {policy.thresholds()}")

    # Compare learned and best threshold policy on independent episodes.
    test = rm.compare(model, policy, rm.ThresholdPolicy(best), eval_episodes, seed=99)
    print(f"learned {test.a.mean:.2f} vs threshold {test.b.mean:.2f}: difference {test.difference:+.2f} "
          f"[{test.ci_low:+.2f}, {test.ci_high:+.2f}], p = {test.p_value:.3g}")
    return 0


if __name__ == "__main__":
    quick = "--quick" in sys.argv
    sys.exit(main(20_000, 2_000) if quick else main())
