#!/usr/bin/python3
"""A Gymnasium vector-env training loop: batched tabular Q-learning over
``num_envs`` rover days stepped by one library call per step.

With gymnasium installed the env comes from
``gymnasium.make_vec("RoverMDPMacro-v0", num_envs=..., observation="abstract")``
(the registered vector entry point, rover_mdp.RoverVectorEnv); without it
RoverVectorEnv is built directly; the loop is the same. It follows the
vector API's next-step autoreset: the step after a sub-environment
terminates only resets it, so that transition is not learned from. Finished
episodes are read from the info's "episode_return" / "_episode_return" arrays.

    PYTHONPATH=bindings/python /usr/bin/python3 examples/python/vector_training.py [--quick]
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

import rover_mdp as rm


def make_env(num_envs: int) -> Any:
    """The vector env, through gymnasium when it is importable."""
    try:
        import gymnasium  # type: ignore[import]
    except ImportError:
        return rm.RoverVectorEnv(num_envs, actions="macro", observation="abstract")
    return gymnasium.make_vec("RoverMDPMacro-v0", num_envs=num_envs, observation="abstract")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a short run (the tests run this)")
    parser.add_argument("--num-envs", type=int, default=64)
    args = parser.parse_args()
    steps = 400 if args.quick else 20_000
    alpha, epsilon = 0.01, 0.3

    env = make_env(args.num_envs)
    n = env.num_envs
    n_states, n_actions = int(env.single_observation_space.n), int(env.single_action_space.n)
    q = np.zeros((n_states, n_actions))
    rng = np.random.default_rng(0)
    obs, info = env.reset(seed=0)
    resetting = np.zeros(n, dtype=bool)  # sub-envs whose next step is an autoreset
    finished: list[float] = []
    for _ in range(steps):
        greedy = n_actions - 1 - np.argmax(q[obs, ::-1], axis=1)  # ties go to investigate
        explore = rng.random(n) < epsilon
        actions = np.where(explore, rng.integers(n_actions, size=n), greedy)
        next_obs, rewards, terminated, truncated, info = env.step(actions)
        learn = ~resetting
        target = rewards + np.where(terminated, 0.0, q[next_obs].max(axis=1))
        s, a = obs[learn], actions[learn]
        # np.add.at applies repeated (s, a) pairs one after the other.
        np.add.at(q, (s, a), alpha * (target[learn] - q[s, a]))
        if "episode_return" in info:
            finished.extend(info["episode_return"][info["_episode_return"]].tolist())
        resetting = terminated | truncated
        obs = next_obs
    env.close()

    print(f"{n} sub-environments x {steps} steps: {len(finished)} episodes finished")
    print(f"mean return of the last 500 training episodes (epsilon = {epsilon}): {np.mean(finished[-500:]):.2f}")
    with rm.Model() as model, rm.Abstraction(model) as abstraction:
        policy = rm.TabularPolicy(abstraction, (q[:, 1] >= q[:, 0]).astype(np.int32))
        result = rm.evaluate(model, policy, 20_000, seed=99)
        print(f"greedy policy: thresholds {policy.thresholds()}, mean return {result.mean:.2f} over 20000 episodes")
        assert len(finished) > n, "no sub-environment finished an episode"


if __name__ == "__main__":
    main()
