#!/usr/bin/python3
"""A Gymnasium-style loop that uses only the environment contract
(reset/step/spaces/close), so the same code runs against gymnasium.make(...)
when gymnasium is installed.

    PYTHONPATH=bindings/python /usr/bin/python3 examples/python/gym_loop.py
"""

import sys

import rover_mdp as rm


def run(env, episodes, policy, seed):
    returns = []
    obs, info = env.reset(seed=seed)  # episode (seed, 0); later resets: (seed, 1), (seed, 2), ...
    for _ in range(episodes):
        total, terminated, truncated = 0.0, False, False
        while not (terminated or truncated):
            action = policy(obs)
            obs, reward, terminated, truncated, info = env.step(action)
            total += reward
        returns.append(total)
        obs, info = env.reset()
    return returns


def main(episodes=200):
    # Macro actions (leave / investigate) on the full observation: a threshold rule.
    env = rm.RoverEnv(actions="macro", render_mode="ansi")
    env.reset(seed=0)
    print(env.render())
    importance = rm.OBS_NAMES.index("importance")
    returns = run(env, episodes, lambda obs: int(obs[importance] >= 3), seed=42)
    print(f"macro env, threshold 3: mean return {sum(returns) / len(returns):.2f} over {episodes} episodes")
    env.close()

    # The same rule as a library policy gives exactly the same returns:
    # episode i of the env is episode (42, i) of an evaluation with seed 42.
    lib = rm.evaluate(None, rm.ThresholdPolicy(3), episodes, seed=42).returns
    assert list(lib) == returns, "env episodes and library evaluation differ"
    print("identical to rover_mdp.evaluate(..., seed=42)")

    # Primitive actions with a random agent and a step limit (truncation).
    env = rm.RoverEnv(actions="primitive", max_episode_steps=100)
    env.action_space.seed(1)
    returns = run(env, 20, lambda obs: env.action_space.sample(), seed=7)
    print(f"random agent, primitive actions: mean return {sum(returns) / len(returns):.2f}")
    env.close()

    # A vector of 64 environments stepped by one library call per step.
    venv = rm.RoverVectorEnv(64, actions="macro")
    obs, _ = venv.reset(seed=5)
    finished = []
    while len(finished) < 256:
        obs, rewards, terminated, truncated, info = venv.step((obs[:, importance] >= 3).astype("int32"))
        if terminated.any():
            finished.extend(info["episode_return"][info["_episode_return"]])
    print(f"vector env: {len(finished)} episodes, mean return {sum(finished) / len(finished):.2f}")
    venv.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(50 if "--quick" in sys.argv else 200))
