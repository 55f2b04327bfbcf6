"""rover_mdp.RoverVectorEnv over rover_batch_*: seeding, autoreset, equality with Simulators."""

import numpy as np
import pytest

import rover_mdp as rm

try:
    import gymnasium
except ImportError:
    gymnasium = None


def test_spaces_and_metadata(model):
    v = rm.RoverVectorEnv(5, model)
    assert v.num_envs == 5
    assert v.single_action_space.n == 4 and v.single_observation_space.shape == (7,)
    assert v.observation_space.shape == (5, 7)
    assert tuple(v.action_space.nvec) == (4,) * 5
    if gymnasium is not None:
        assert isinstance(v, gymnasium.vector.VectorEnv)
        assert v.metadata["autoreset_mode"] == gymnasium.vector.AutoresetMode.NEXT_STEP
    else:
        assert v.metadata["autoreset_mode"] == "next_step"
    assert rm.AUTORESET_NEXT_STEP == v.metadata["autoreset_mode"]
    m = rm.RoverVectorEnv(3, actions="macro", observation="abstract")
    assert m.single_action_space.n == 2 and m.single_observation_space.n == 60
    with pytest.raises(ValueError):
        rm.RoverVectorEnv(0)


def test_reset_gives_sub_env_i_seed_s_plus_i(model):
    v = rm.RoverVectorEnv(4, model)
    obs, info = v.reset(seed=100)
    assert obs.shape == (4, 7) and v.base_seed == 100
    # Gymnasium's vector info convention: one value per sub-environment and a "_key" mask.
    assert info["seed"].tolist() == [100, 101, 102, 103] and info["_seed"].all()
    assert info["episode_index"].tolist() == [0, 0, 0, 0] and info["_episode_index"].all()
    assert "episode" not in info and "_episode" not in info  # RecordEpisodeStatistics' key
    sim = rm.Simulator(model)
    for i in range(4):
        sim.reset(100 + i, 0)
        assert np.array_equal(obs[i], sim.observe_array())


def _sims(model, seed, n):
    sims = []
    for i in range(n):
        s = rm.Simulator(model)
        s.reset(seed + i, 0)
        sims.append(s)
    return sims


@pytest.mark.parametrize("actions", ["primitive", "macro"])
def test_steps_equal_single_simulators_with_next_step_autoreset(model, actions):
    n, seed = 6, 31
    v = rm.RoverVectorEnv(n, model, actions=actions)
    v.reset(seed=seed)
    sims = _sims(model, seed, n)
    pending = [False] * n
    rng = np.random.default_rng(1)
    k = 4 if actions == "primitive" else 2
    finished = 0
    for _ in range(1500 if actions == "primitive" else 300):
        act = rng.integers(k, size=n)
        obs, rew, term, trunc, info = v.step(act)
        assert obs.shape == (n, 7) and rew.dtype == np.float64 and term.dtype == np.bool_
        assert not trunc.any()
        for i, s in enumerate(sims):
            if pending[i]:  # next-step autoreset: action ignored, reward 0
                s.reset_next()
                r, d = 0.0, False
                pending[i] = False
            else:
                r, d = s.step(int(act[i])) if actions == "primitive" else s.decide(int(act[i]))
            assert rew[i] == r and term[i] == d
            assert np.array_equal(obs[i], s.observe_array())
            if d:
                pending[i] = True
                finished += 1
                assert info["_episode_return"][i] and info["episode_return"][i] == s.total_reward
    assert finished > n  # autoreset was exercised


def test_macro_vector_returns_equal_evaluate_streams(model):
    """Sub-env i's first episode under a threshold rule equals episode (seed+i, 0)."""
    n, seed = 16, 500
    v = rm.RoverVectorEnv(n, model, actions="macro")
    obs, _ = v.reset(seed=seed)
    returns = np.full(n, np.nan)
    while np.isnan(returns).any():
        act = (obs[:, 4] >= 3).astype(np.int32)
        obs, rew, term, _, info = v.step(act)
        if term.any():
            newly = info["_episode_return"] & np.isnan(returns)
            returns[newly] = info["episode_return"][newly]
        else:
            assert "episode_return" not in info
    for i in range(n):
        r = rm.evaluate(model, rm.ThresholdPolicy(3), 1, seed=seed + i).returns[0]
        assert returns[i] == r


def test_reproducible_and_unseeded_resets(model):
    def run(v, seed):
        out = [v.reset(seed=seed)[0]]
        rng = np.random.default_rng(2)
        for _ in range(200):
            out.append(v.step(rng.integers(4, size=v.num_envs))[0])
        return np.array(out)

    a, b = rm.RoverVectorEnv(3, model), rm.RoverVectorEnv(3, model)
    assert np.array_equal(run(a, 9), run(b, 9))
    assert not np.array_equal(run(a, 9), run(a, 10))
    a.reset(seed=9)
    _, info = a.reset()
    assert a.base_seed == 9 + 3 and info["seed"][0] == 9 + 3
    _, info = a.reset()
    assert a.base_seed == 9 + 6 and info["seed"][0] == 9 + 6
    c = rm.RoverVectorEnv(3, model)
    _, i1 = c.reset()
    d = rm.RoverVectorEnv(3, model)
    _, i2 = d.reset()
    assert c.base_seed != d.base_seed and (i1["seed"] != i2["seed"]).all()


def test_abstract_observations(model):
    v = rm.RoverVectorEnv(4, model, actions="macro", observation="abstract")
    obs, _ = v.reset(seed=3)
    assert obs.dtype == np.int64 and obs.shape == (4,)
    ab = rm.Abstraction(model)
    sims = _sims(model, 3, 4)
    assert list(obs) == [ab.index_sim(s) for s in sims]
    obs, *_ = v.step(np.ones(4, dtype=np.int32))
    for s in sims:
        s.decide(1)
    assert list(obs) == [ab.index_sim(s) for s in sims]


def test_actions_validation(model):
    v = rm.RoverVectorEnv(3, model)
    with pytest.raises(rm.StateError):
        v.step([0, 0, 0])  # never reset
    v.reset(seed=1)
    with pytest.raises(rm.InvalidArgument):
        v.step([0, 0])
    with pytest.raises(rm.InvalidArgument):
        v.step([0, 4, 0])
    with pytest.raises(rm.InvalidArgument):
        v.step(np.array([0, 2**33 + 1, 0]))
    with pytest.raises(rm.InvalidArgument):
        v.step(np.array([0.0, 1.0, 0.0]))
    v.step([0, 1, 2])
    v.step(np.array([3, 3, 3], dtype=np.uint8))
    buf = v.actions_buffer
    buf[:] = [1, 1, 1]
    v.step(buf)


def test_copy_false_reuses_buffers(model):
    v = rm.RoverVectorEnv(2, model, copy=False)
    o1, _ = v.reset(seed=1)
    o2, *_ = v.step([0, 0])
    assert o1 is o2
    w = rm.RoverVectorEnv(2, model)
    p1, _ = w.reset(seed=1)
    p2, *_ = w.step([0, 0])
    assert p1 is not p2 and not np.shares_memory(p1, p2)


def test_close_twice(model):
    v = rm.RoverVectorEnv(2, model)
    v.reset(seed=1)
    v.close()
    v.close()
    assert v.closed
    with pytest.raises(rm.ClosedError):
        v.step([0, 0])
    with pytest.raises(rm.ClosedError):
        v.reset(seed=1)
    with rm.RoverVectorEnv(2, model) as w:
        w.reset(seed=1)
