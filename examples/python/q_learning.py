#!/usr/bin/python3
"""A tabular Q-learning agent on RoverEnv, written against the Gymnasium
contract only (reset / step / spaces), then checked by the library.

The environment is the paper's learning setting: the two-action view
(actions="macro": 0 leave, 1 investigate then leave) over the abstract state
(observation="abstract": 6 time bins x 10 importance values = 60 states).
Q-learning (one-step, undiscounted, epsilon-greedy) learns a table; its greedy
policy becomes a rover_mdp.TabularPolicy and rover_mdp.evaluate() measures it
on fresh episodes, next to the best constant threshold.

    PYTHONPATH=bindings/python /usr/bin/python3 examples/python/q_learning.py [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np

import rover_mdp as rm


def q_learning(env: rm.RoverEnv, episodes: int, alpha: float, epsilon: float, seed: int) -> np.ndarray:
    """Q[s, a] after ``episodes`` episodes of one-step Q-learning (gamma = 1)."""
    n_states, n_actions = int(env.observation_space.n), int(env.action_space.n)
    q = np.zeros((n_states, n_actions))
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    for _ in range(episodes):
        s, done = int(obs), False
        while not done:
            if rng.random() < epsilon:
                a = int(rng.integers(n_actions))
            else:  # ties go to investigate, as the library's learner does
                a = int(np.flatnonzero(q[s] == q[s].max())[-1])
            obs, reward, terminated, truncated, _ = env.step(a)
            s2 = int(obs)
            target = reward if terminated else reward + q[s2].max()
            q[s, a] += alpha * (target - q[s, a])
            s, done = s2, terminated or truncated
        obs, _ = env.reset()
    return q


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a few thousand episodes (the tests run this)")
    parser.add_argument("--episodes", type=int, default=None)
    args = parser.parse_args()
    episodes = args.episodes or (3_000 if args.quick else 200_000)
    eval_episodes = 20_000 if args.quick else 200_000

    env = rm.RoverEnv(actions="macro", observation="abstract")
    q = q_learning(env, episodes, alpha=0.01, epsilon=0.3, seed=1)
    choices = (q[:, 1] >= q[:, 0]).astype(np.int32)
    assert env.abstraction is not None
    learned = rm.TabularPolicy(env.abstraction, choices)
    print(f"Q-learning, {episodes} episodes: thresholds per time bin {learned.thresholds()}")

    result = rm.evaluate(env.model, learned, eval_episodes, seed=1000)
    lo, hi = result.ci()
    print(f"greedy policy: mean return {result.mean:.3f} (95% CI {lo:.3f} .. {hi:.3f}) over {eval_episodes} episodes")
    best = max(range(11), key=lambda t: rm.evaluate(env.model, rm.ThresholdPolicy(t), eval_episodes, seed=1000).mean)
    ref = rm.evaluate(env.model, rm.ThresholdPolicy(best), eval_episodes, seed=1000)
    print(f"best constant threshold ({best}): mean return {ref.mean:.3f}")
    test = rm.ttest(result, ref)
    print(f"difference {test.difference:+.3f}, p = {test.p_value:.3g}")
    # Sanity checks the tests rely on: the agent learned something (it beats
    # never investigating by far) and its table has one choice per state.
    never = rm.evaluate(env.model, rm.ThresholdPolicy(10), eval_episodes, seed=1000)
    assert result.mean > never.mean + 1.0, (result.mean, never.mean)
    assert len(choices) == env.observation_space.n == 60
    env.close()


if __name__ == "__main__":
    main()
