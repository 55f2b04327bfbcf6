"""A hand-written environment checker in the spirit of
gymnasium.utils.env_checker.check_env (which needs the real gymnasium).

It checks what check_env checks for this kind of environment: subclassing
gymnasium.Env when gymnasium is importable, reset/step signatures and return
types, observations inside observation_space, reset(seed=...) determinism of
the first observation and of the step results under the same actions,
reset(options={}) accepted, np_random seeded by reset(seed=...), close()
twice. Every check raises AssertionError with a message on failure.
"""

import numpy as np


def _same(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(np.asarray(a), np.asarray(b))
    return a == b


def rollout(env, seed, actions):
    """Trajectory of env from reset(seed=seed) under a list of actions
    (stops at termination)."""
    obs, info = env.reset(seed=seed)
    traj = [(obs, None, None, None)]
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        traj.append((obs, reward, terminated, truncated))
        if terminated or truncated:
            break
    return traj


def check_env(env_factory, gymnasium_module=None, steps=400):
    env = env_factory()
    if gymnasium_module is not None:
        assert isinstance(env, gymnasium_module.Env), "the environment must subclass gymnasium.Env"
    assert hasattr(env, "observation_space") and hasattr(env, "action_space")
    assert "render_modes" in env.metadata

    # reset signature and return types
    result = env.reset(seed=123)
    assert isinstance(result, tuple) and len(result) == 2, "reset must return (obs, info)"
    obs, info = result
    assert isinstance(info, dict), "info must be a dict"
    assert env.observation_space.contains(obs), f"reset observation {obs!r} is outside {env.observation_space}"
    if gymnasium_module is not None:
        assert env.unwrapped._np_random is not None, "reset(seed=...) must seed np_random (call super().reset)"

    # options={} accepted, seed=None accepted
    obs, info = env.reset(options={})
    assert env.observation_space.contains(obs)
    obs, info = env.reset(seed=None, options=None)
    assert env.observation_space.contains(obs)

    # step signature, types, observations in space until termination
    env.action_space.seed(7)
    env.reset(seed=5)
    terminated = truncated = False
    n = 0
    while not (terminated or truncated):
        action = env.action_space.sample()
        out = env.step(action)
        assert isinstance(out, tuple) and len(out) == 5, "step must return a 5-tuple"
        obs, reward, terminated, truncated, info = out
        assert env.observation_space.contains(obs), f"step observation {obs!r} is outside {env.observation_space}"
        assert isinstance(reward, float) and np.isfinite(reward), f"reward {reward!r} must be a finite float"
        assert isinstance(terminated, bool) and isinstance(truncated, bool), "terminated/truncated must be bool"
        assert isinstance(info, dict)
        n += 1
        assert n < 100000, "the episode never ended"

    # determinism: same seed, same actions -> same first obs and same step results
    rng = np.random.default_rng(0)
    actions = [int(a) for a in rng.integers(env.action_space.n, size=steps)]
    t1 = rollout(env, 42, actions)
    t2 = rollout(env, 42, actions)
    assert len(t1) == len(t2), "same seed and actions gave episodes of different lengths"
    for (o1, r1, d1, u1), (o2, r2, d2, u2) in zip(t1, t2):
        assert _same(o1, o2) and r1 == r2 and d1 == d2 and u1 == u2, "same seed and actions gave different steps"
    t3 = rollout(env, 43, actions)
    assert len(t1) != len(t3) or any(not _same(a[0], b[0]) or a[1] != b[1] for a, b in zip(t1, t3)), (
        "seeds 42 and 43 gave the same trajectory"
    )

    env.close()
    env.close()  # twice is safe
    return True
