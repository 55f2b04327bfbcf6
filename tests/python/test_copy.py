"""Copyable state from Python: Simulator.clone / save_state / restore_state
(rover_sim_clone and friends), copy.deepcopy and pickle of RoverEnv, and the
Gymnasium conventions that do not need gymnasium (seeds of NumPy types, the
binding's own error for a wrong action type, the same episode statistics in
the single and the vector env, the time-limited vector env)."""

import copy
import pickle

import numpy as np
import pytest

import rover_mdp as rm


def trajectory(step, actions):
    out = []
    for a in actions:
        r = step(a)
        out.append(r)
        if r[1]:
            break
    return out


def sim_traj(sim, actions):
    def step(a):
        r, d = sim.step(a)
        return (r, d, sim.observe_array().tobytes())

    return trajectory(step, actions)


ACTIONS = [int(a) for a in np.random.default_rng(3).integers(4, size=500)]


def test_simulator_clone_and_copies_continue_exactly(model):
    sim = rm.Simulator(model, 7)
    sim.reset(7, 2)
    sim_traj(sim, ACTIONS[:13])
    copies = [sim.clone(), copy.copy(sim), copy.deepcopy(sim), pickle.loads(pickle.dumps(sim))]
    ref = sim_traj(sim, ACTIONS[13:])
    for c in copies:
        assert (c.seed, c.episode) == (7, 2)
        assert sim_traj(c, ACTIONS[13:]) == ref
        c.reset_next()
        assert c.episode == 3
    sim.reset_next()
    for c in copies:
        assert sim_traj(c, ACTIONS) == sim_traj(sim.clone(), ACTIONS)


def test_save_and_restore_state(model):
    sim = rm.Simulator(model, 1)
    sim_traj(sim, ACTIONS[:9])
    state = sim.save_state()
    ref = sim_traj(sim, ACTIONS[9:])
    sim.restore_state(state)
    assert sim_traj(sim, ACTIONS[9:]) == ref
    other = rm.Simulator(model, 555)
    other.restore_state(pickle.loads(pickle.dumps(state)))
    assert (other.seed, other.episode) == (1, 0)
    assert sim_traj(other, ACTIONS[9:]) == ref
    assert state == copy.deepcopy(state) and len(state.to_bytes()) == 128


def test_reseed_changes_the_future_not_the_state(model):
    sim = rm.Simulator(model, 1)
    sim_traj(sim, ACTIONS[:9])
    state = sim.save_state()
    obs = sim.observe_array().copy()
    sim.reseed(50, 2)
    assert np.array_equal(sim.observe_array(), obs) and (sim.seed, sim.episode) == (50, 2)
    a = sim_traj(sim, [0] * 40)
    sim.restore_state(state)
    sim.reseed(50, 2)
    assert sim_traj(sim, [0] * 40) == a
    sim.restore_state(state)
    sim.reseed(51, 2)
    assert sim_traj(sim, [0] * 40) != a


def test_restore_refuses_other_models_and_altered_states(model):
    sim = rm.Simulator(model, 1)
    state = sim.save_state()
    with rm.Model(day_length=9) as m9:
        with pytest.raises(rm.MismatchError, match="fingerprint"):
            rm.Simulator(m9).restore_state(state)
    data = bytearray(state.to_bytes())
    data[17] ^= 4
    with pytest.raises(rm.InvalidArgument, match="not a saved simulator state"):
        sim.restore_state(rm.SimulatorState(bytes(data), 1, 0))
    with pytest.raises(TypeError):
        sim.restore_state(data)
    with pytest.raises(ValueError):
        rm.SimulatorState(b"short", 0, 0)


@pytest.mark.parametrize("kwargs", [{}, {"actions": "macro"}, {"observation": "abstract", "time_bins": 4}])
def test_env_deepcopy_and_pickle_continue_exactly(kwargs):
    env = rm.RoverEnv(max_episode_steps=40, **kwargs)
    env.reset(seed=11)
    n = env.action_space.n
    acts = [a % n for a in ACTIONS]
    for a in acts[:5]:
        env.step(a)
    copies = [copy.deepcopy(env), pickle.loads(pickle.dumps(env)), copy.copy(env)]

    def run(e):
        out = []
        for a in acts[5:60]:
            obs, r, term, trunc, info = e.step(a)
            out.append((np.asarray(obs).tobytes(), r, term, trunc, sorted(info.items())))
            if term or trunc:
                obs, info = e.reset()
                out.append((np.asarray(obs).tobytes(), info["seed"], info["episode_index"]))
        return out

    ref = run(env)
    for c in copies:
        assert c.observation_space == env.observation_space
        assert run(c) == ref
        c.close()
    # a copy before the first reset must be reset first, as the original
    fresh = copy.deepcopy(rm.RoverEnv())
    with pytest.raises(rm.StateError):
        fresh.step(0)
    env.close()
    with pytest.raises(rm.ClosedError):
        copy.deepcopy(env)


def test_vector_env_refuses_copies():
    v = rm.RoverVectorEnv(2)
    with pytest.raises(TypeError, match="RoverEnv can"):
        copy.deepcopy(v)
    v.close()


def test_numpy_seeds_behave_as_python_ints():
    env = rm.RoverEnv()
    a = env.reset(seed=np.int64(3))
    b = env.reset(seed=3)
    assert np.array_equal(a[0], b[0]) and a[1] == b[1] and type(a[1]["seed"]) is int
    assert np.array_equal(env.reset(seed=np.uint32(3))[0], b[0])
    for bad in (3.0, "3", True):
        with pytest.raises(TypeError):
            env.reset(seed=bad)
    v = rm.RoverVectorEnv(2)
    v.reset(seed=np.int64(3))
    assert v.base_seed == 3


def test_wrong_action_types_get_the_binding_error():
    for kwargs in ({}, {"actions": "macro"}, {"observation": "abstract"}):
        env = rm.RoverEnv(**kwargs)
        env.reset(seed=1)
        for bad in (1.5, "1", [1], None, np.array([1]), np.float64(1.0)):
            with pytest.raises(rm.InvalidArgument, match="action"):
                env.step(bad)
        for bad in (-1, 4 if not kwargs.get("actions") else 2, 2**40):
            with pytest.raises(rm.InvalidArgument, match="outside the action space"):
                env.step(bad)
        for good in (np.int64(1), np.uint8(0), np.array(1), True):
            env.step(good)


def test_single_and_vector_envs_report_the_same_statistics():
    env = rm.RoverEnv()
    v = rm.RoverVectorEnv(1)
    env.reset(seed=5)
    v.reset(seed=5)
    for t in range(10_000):
        a = ACTIONS[t % len(ACTIONS)]
        _, r1, term1, _, info1 = env.step(a)
        _, r2, term2, _, info2 = v.step(np.array([a]))
        assert r1 == r2[0] and term1 == term2[0]
        if term1:
            break
    keys = {k for k in info2 if not k.startswith("_")}
    assert set(info1) == keys == {"episode_return", "episode_length"}
    assert info1["episode_return"] == info2["episode_return"][0]
    assert info1["episode_length"] == info2["episode_length"][0] == t + 1


@pytest.mark.parametrize("actions", ["primitive", "macro"])
def test_time_limited_vector_env_matches_the_batch(actions):
    """With a limit never reached, the time-limited vector env gives the unlimited one's episodes."""
    a = rm.RoverVectorEnv(3, actions=actions)
    b = rm.RoverVectorEnv(3, actions=actions, max_episode_steps=10**9)
    oa, _ = a.reset(seed=21)
    ob, _ = b.reset(seed=21)
    assert np.array_equal(oa, ob)
    rng = np.random.default_rng(0)
    n = a.single_action_space.n
    for _ in range(600):
        act = rng.integers(n, size=3)
        ra, rb = a.step(act), b.step(act)
        for x, y in zip(ra[:4], rb[:4]):
            assert np.array_equal(x, y)
        assert ra[4].keys() == rb[4].keys()
        for k in ra[4]:
            if k.startswith("_"):
                assert np.array_equal(ra[4][k], rb[4][k])
            else:  # only the entries under the mask are defined
                m = ra[4]["_" + k]
                assert np.array_equal(ra[4][k][m], rb[4][k][m])


def test_time_limited_vector_env_truncates_and_autoresets():
    v = rm.RoverVectorEnv(2, max_episode_steps=3, observation="abstract")
    v.reset(seed=0)
    for t in range(3):
        _, _, term, trunc, info = v.step([3, 3])
    # truncated, with nothing in info (the episode statistics are the day's end's)
    assert trunc.all() and not term.any() and info == {}
    _, rew, term, trunc, info = v.step([1, 1])
    assert not trunc.any() and rew.tolist() == [0.0, 0.0] and info == {}
    _, _, _, trunc, _ = v.step([3, 3])
    assert not trunc.any()
