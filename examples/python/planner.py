#!/usr/bin/python3
"""A Monte Carlo rollout planner that branches from the simulator's state.

At every decision of a real day (on arrival at a site: leave, or investigate
then leave), the planner saves the real simulator (Simulator.save_state) and,
for each choice, runs ``rollouts`` simulated futures from that exact state:
restore the state into a planning simulator, reseed it with a fresh random
stream (Simulator.reseed: so the planner samples futures instead of knowing
the real one; rollout k of both choices gets the same stream, so they are
compared on equal luck), take the choice, then follow a base policy (a
constant threshold) to the end of the day. It takes the choice with the best
mean simulated return: the rollout algorithm, which improves on its base
policy. Its days are compared with the base policy's own days on the same
episodes.

Two properties of the copyable state are checked along the way: a restored
state without reseeding replays the real future exactly (the same reward and
observation as the real decision), and a clone continues as the original.

    PYTHONPATH=bindings/python /usr/bin/python3 examples/python/planner.py [--quick] [--threshold T]
"""

from __future__ import annotations

import argparse

import numpy as np

import rover_mdp as rm

C = rm.Choice
IMPORTANCE = rm.OBS_NAMES.index("importance")


def base_choice(sim: rm.Simulator, threshold: int) -> int:
    """The base policy the rollouts follow: investigate sites of importance >= threshold."""
    return int(C.INVESTIGATE) if sim.observe_array()[IMPORTANCE] >= threshold else int(C.LEAVE)


def rollout_return(sim: rm.Simulator, first: int, threshold: int) -> float:
    """Reward of the decision ``first``, then of the base policy until the day ends."""
    total, done = sim.decide(first)
    while not done:
        r, done = sim.decide(base_choice(sim, threshold))
        total += r
    return total


def plan(real: rm.Simulator, planner: rm.Simulator, rollouts: int, stream: int, threshold: int) -> int:
    """The choice with the best mean return over ``rollouts`` sampled futures."""
    root = real.save_state()
    values = {}
    for choice in C:
        returns = []
        for k in range(rollouts):
            planner.restore_state(root)
            # A fresh future per rollout, the same k-th stream for both choices
            # (common random numbers: the choices are compared on equal luck).
            planner.reseed(stream, k)
            returns.append(rollout_return(planner, int(choice), threshold))
        values[int(choice)] = float(np.mean(returns))
    return max(values, key=lambda c: (values[c], c))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="three days, 8 rollouts (the tests run this)")
    parser.add_argument("--days", type=int, default=None)
    parser.add_argument("--rollouts", type=int, default=None)
    parser.add_argument("--threshold", type=int, default=3, help="base policy: investigate importance >= this (3: the best constant)")
    args = parser.parse_args()
    days = args.days or (3 if args.quick else 40)
    rollouts = args.rollouts or (8 if args.quick else 32)
    seed = 2024

    model = rm.Model()
    real = rm.Simulator(model, seed)
    planner = rm.Simulator(model)
    planned, baseline = [], []
    for day in range(days):
        real.reset(seed, day)
        decisions, done = 0, False
        while not done:
            choice = plan(real, planner, rollouts, 1_000_000 * (day + 1) + decisions, args.threshold)
            # Without reseeding, a restored state replays the real future:
            # the planning simulator's decision is the real one, bit for bit.
            planner.restore_state(real.save_state())
            replay = planner.decide(choice), planner.observe_array()
            reward, done = real.decide(choice)
            assert replay[0] == (reward, done) and np.array_equal(replay[1], real.observe_array())
            decisions += 1
        planned.append(real.total_reward)

        # The base policy alone on the same episode; a clone taken midway
        # continues exactly as the original.
        base = rm.Simulator(model, seed)
        base.reset(seed, day)
        twin, done = None, False
        while not done:
            if twin is None and base.step_count > 10:
                twin = base.clone()
            _, done = base.decide(base_choice(base, args.threshold))
        baseline.append(base.total_reward)
        if twin is not None:
            done = twin.done
            while not done:
                _, done = twin.decide(base_choice(twin, args.threshold))
            assert twin.total_reward == base.total_reward
        print(f"day {day}: planner {planned[-1]:7.2f} ({decisions} decisions)   base policy {baseline[-1]:7.2f}")

    print(
        f"mean over {days} days, {rollouts} rollouts per choice: planner {np.mean(planned):.2f}, "
        f"base policy (threshold {args.threshold}) {np.mean(baseline):.2f}"
    )


if __name__ == "__main__":
    main()
