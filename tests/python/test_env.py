"""rover_mdp.RoverEnv: the Gymnasium contract (hand-written checker), seeding, options."""

import os

import numpy as np
import pytest

import rover_mdp as rm
from envcheck import check_env, rollout

try:
    import gymnasium
except ImportError:
    gymnasium = None

CONFIGS = [
    dict(actions="primitive", observation="full"),
    dict(actions="macro", observation="full"),
    dict(actions="primitive", observation="abstract"),
    dict(actions="macro", observation="abstract", time_bins=3),
]


def test_gymnasium_detection_is_as_expected():
    """The stand-in CTest run sets ROVER_EXPECT_GYMNASIUM=1, the plain run 0."""
    expected = os.environ.get("ROVER_EXPECT_GYMNASIUM")
    if expected is None:
        pytest.skip("ROVER_EXPECT_GYMNASIUM not set")
    assert rm.HAVE_GYMNASIUM == (expected == "1") == (gymnasium is not None)


@pytest.mark.parametrize("cfg", CONFIGS, ids=lambda c: f"{c['actions']}-{c['observation']}")
def test_env_contract(cfg):
    assert check_env(lambda: rm.RoverEnv(**cfg), gymnasium)


def test_spaces(model):
    env = rm.RoverEnv(model)
    assert env.action_space.n == 4
    assert env.observation_space.shape == (7,)
    assert env.observation_space.dtype == np.float64
    hi = [model.day_length, model.battery_capacity, model.storage_capacity, 2, 9, 2, 1]
    assert np.array_equal(env.observation_space.high, hi)
    assert np.array_equal(env.observation_space.low, np.zeros(7))
    assert rm.RoverEnv(actions="macro").action_space.n == 2
    a = rm.RoverEnv(observation="abstract", time_bins=4)
    assert a.observation_space.n == 40
    ab = rm.Abstraction(model, time_bins=2, difficulty_bins=3)
    b = rm.RoverEnv(model, observation="abstract", abstraction=ab)
    assert b.observation_space.n == ab.n_states
    ab.close()  # the env does not depend on the caller's abstraction
    b.reset(seed=1)
    b.step(0)
    if gymnasium is not None:
        assert isinstance(env.action_space, gymnasium.spaces.Discrete)
        assert isinstance(env.observation_space, gymnasium.spaces.Box)
        assert isinstance(env, gymnasium.Env)
    else:
        assert isinstance(env.action_space, rm.spaces.Discrete)
        assert isinstance(env.observation_space, rm.spaces.Box)


def test_model_and_params_arguments(model):
    env = rm.RoverEnv(params={"day_length": model.day_length / 2})
    obs, _ = env.reset(seed=1)
    assert obs[0] == model.day_length / 2
    assert env.observation_space.high[0] == model.day_length / 2
    env2 = rm.RoverEnv(model, params={"day_length": model.day_length / 3})
    assert env2.reset(seed=1)[0][0] == model.day_length / 3
    assert model.day_length == rm.Model().day_length  # the caller's model is untouched
    env3 = rm.RoverEnv({"day_length": 7.0})
    assert env3.reset(seed=1)[0][0] == 7.0
    with pytest.raises(rm.InvalidArgument):
        rm.RoverEnv(params={"day_length": -1})
    with pytest.raises(ValueError):
        rm.RoverEnv(actions="fancy")
    with pytest.raises(ValueError):
        rm.RoverEnv(observation="pixels")
    with pytest.raises(ValueError):
        rm.RoverEnv(render_mode="human")


def test_reset_seed_is_simulator_episode(model):
    env = rm.RoverEnv(model)
    sim = rm.Simulator(model)
    rng = np.random.default_rng(0)
    actions = [int(a) for a in rng.integers(4, size=500)]
    for seed in (0, 5, 2**64 - 1):
        obs, info = env.reset(seed=seed)
        assert info == {"seed": seed, "episode_index": 0}
        sim.reset(seed, 0)
        assert np.array_equal(obs, sim.observe_array())
        for a in actions:
            o, r, term, trunc, _ = env.step(a)
            r2, d2 = sim.step(a)
            assert np.array_equal(o, sim.observe_array()) and r == r2 and term == d2 and not trunc
            if term:
                break


def test_primitive_full_step_is_bit_identical_to_step_then_observe(model):
    """The primitive/full step is one fused library call (rover_sim_step_observe):
    over whole episodes it gives exactly the bits of Simulator.step + observe."""
    env = rm.RoverEnv(model)
    sim = rm.Simulator(model)
    rng = np.random.default_rng(3)
    env.reset(seed=11)
    sim.reset(11, 0)
    for episode in range(30):
        if episode:
            env.reset()
            sim.reset_next()
        first, _, _, _, _ = env.step(3)
        sim.step(3)
        kept = first.copy()
        term = False
        while not term:
            a = int(rng.integers(4))
            o, r, term, trunc, _ = env.step(a)
            r2, d2 = sim.step(a)
            assert o.tobytes() == sim.observe_array().tobytes()
            assert np.float64(r).tobytes() == np.float64(r2).tobytes()
            assert term is d2 and not trunc
        assert first.tobytes() == kept.tobytes()  # each step returns its own array
        assert env.total_reward == sim.total_reward
    with pytest.raises(rm.StateError):
        env.step(0)


def test_resets_without_seed_walk_the_episodes(model):
    env = rm.RoverEnv(model, actions="macro")
    sim = rm.Simulator(model)
    env.reset(seed=77)
    for e in range(1, 5):
        obs, info = env.reset()
        assert info == {"seed": 77, "episode_index": e}
        sim.reset(77, e)
        total = 0.0
        term = False
        while not term:
            _, r, term, _, _ = env.step(1)
            total += r
        total2 = 0.0
        while not sim.done:
            total2 += sim.decide(1)[0]
        assert total == total2 == env.total_reward


def test_first_reset_without_seed_draws_one():
    env = rm.RoverEnv()
    _, info1 = env.reset()
    env2 = rm.RoverEnv()
    _, info2 = env2.reset()
    assert info1["episode_index"] == info2["episode_index"] == 0
    assert info1["seed"] != info2["seed"]  # 64 random bits each
    assert env.seed_value == info1["seed"]


def test_options_episode(model):
    env = rm.RoverEnv(model)
    env.reset(seed=9)
    _, info = env.reset(options={"episode": 12})
    assert info == {"seed": 9, "episode_index": 12}
    _, info = env.reset(seed=3, options={"episode": 4})
    assert info == {"seed": 3, "episode_index": 4}
    _, info = env.reset()
    assert info == {"seed": 3, "episode_index": 5}
    with pytest.raises(ValueError):
        env.reset(options={"episdoe": 1})
    env.reset(options={})


def test_same_seed_same_steps_after_other_episodes():
    env = rm.RoverEnv()
    actions = [0, 1, 1, 2, 3, 0] * 80
    t1 = rollout(env, 1234, actions)
    env.reset(seed=1)
    env.reset()
    t2 = rollout(env, 1234, actions)
    assert len(t1) == len(t2)
    assert all(np.array_equal(a[0], b[0]) and a[1:] == b[1:] for a, b in zip(t1, t2))


def test_terminated_then_step_is_a_state_error():
    env = rm.RoverEnv(actions="macro")
    env.reset(seed=1)
    term = False
    while not term:
        _, _, term, trunc, _ = env.step(0)
    with pytest.raises(rm.StateError):
        env.step(0)
    env.reset()
    env.step(0)


def test_step_before_reset_and_invalid_actions():
    env = rm.RoverEnv()
    with pytest.raises(rm.StateError):
        env.step(0)
    env.reset(seed=1)
    for bad in (4, -1, 2**40):
        with pytest.raises(rm.InvalidArgument):
            env.step(bad)
    env.step(np.int64(3))
    macro = rm.RoverEnv(actions="macro")
    macro.reset(seed=1)
    with pytest.raises(rm.InvalidArgument):
        macro.step(2)


def test_max_episode_steps_truncates():
    env = rm.RoverEnv(max_episode_steps=5)
    env.reset(seed=1)
    steps = [env.step(3) for _ in range(5)]
    assert [s[3] for s in steps] == [False] * 4 + [True]
    # as under gymnasium's TimeLimit: a truncated step adds nothing to info
    assert [s[4] for s in steps] == [{}] * 5
    env.reset()
    assert env.step(3)[3] is False
    with pytest.raises(ValueError):
        rm.RoverEnv(max_episode_steps=0)


def test_abstract_observation_is_the_abstraction_index(model):
    env = rm.RoverEnv(model, observation="abstract", actions="macro")
    ab = rm.Abstraction(model)
    sim = rm.Simulator(model)
    obs, _ = env.reset(seed=8)
    sim.reset(8, 0)
    assert obs == ab.index_sim(sim) and isinstance(obs, int)
    term = False
    while not term:
        obs, r, term, _, _ = env.step(1)
        sim.decide(1)
        assert obs == ab.index_sim(sim)


def test_render_ansi():
    env = rm.RoverEnv(render_mode="ansi")
    env.reset(seed=2)
    text = env.render()
    assert isinstance(text, str) and "battery" in text and "\n" not in text
    while not env.step(0)[2]:
        pass
    assert "day over" in env.render()
    assert rm.RoverEnv().render() is None
    assert "ansi" in rm.RoverEnv.metadata["render_modes"]


def test_close_twice_and_after_close():
    env = rm.RoverEnv()
    env.reset(seed=1)
    env.close()
    env.close()
    with pytest.raises(rm.ClosedError):
        env.step(0)
    with pytest.raises(rm.ClosedError):
        env.reset()
    with rm.RoverEnv() as e:
        e.reset(seed=1)


def test_own_spaces_without_gymnasium():
    sp = rm.spaces
    d = sp.Discrete(4, seed=1)
    assert d.n == 4 and d.shape == () and 3 in d and 4 not in d and -1 not in d and "a" not in d
    assert all(d.contains(d.sample()) for _ in range(50))
    d.seed(5)
    s1 = [d.sample() for _ in range(10)]
    d.seed(5)
    assert s1 == [d.sample() for _ in range(10)]
    b = sp.Box([0, 0], [1, 2], seed=3)
    assert b.shape == (2,) and b.dtype == np.float64
    assert b.contains(np.array([0.5, 2.0])) and not b.contains(np.array([0.5, 2.1])) and not b.contains([1.0])
    assert all(b.contains(b.sample()) for _ in range(50))
    m = sp.MultiDiscrete([2, 3])
    assert m.contains([1, 2]) and not m.contains([2, 0]) and m.contains(m.sample())


@pytest.mark.skipif(gymnasium is None, reason="needs gymnasium (or the stand-in)")
def test_registered_with_gymnasium():
    env = gymnasium.make("RoverMDP-v0")
    assert env.unwrapped.actions == "primitive"
    env.reset(seed=1)
    env.close()
    macro = gymnasium.make("RoverMDPMacro-v0", observation="abstract")
    assert macro.unwrapped.actions == "macro" and macro.observation_space.n == 60
    if hasattr(gymnasium, "make_vec"):
        venv = gymnasium.make_vec("RoverMDPMacro-v0", num_envs=3, vectorization_mode="vector_entry_point")
        obs, _ = venv.reset(seed=1)
        assert obs.shape == (3, 7)
        venv.close()
    # importing twice does not register twice
    import importlib

    importlib.reload(rm)
    assert "RoverMDP-v0" in gymnasium.registry
