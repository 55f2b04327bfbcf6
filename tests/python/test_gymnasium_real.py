"""Gymnasium's own checks against the binding: check_env, make_vec with a
time limit, and the vector info wrappers (DictInfoToList,
RecordEpisodeStatistics). Runs wherever the real gymnasium is importable (the
CTest test python-gymnasium puts the copy of Gymnasium 1.4.0 in
../shared/third_party/gymnasium on PYTHONPATH); skipped, saying why, otherwise."""

import copy
import pickle
import warnings

import numpy as np
import pytest

import rover_mdp as rm

try:
    import gymnasium
    from gymnasium.utils.env_checker import check_env
    from gymnasium.wrappers.vector import DictInfoToList, RecordEpisodeStatistics
except ImportError as exc:  # the test-only stand-in has no env_checker
    pytest.skip(f"the real gymnasium is not importable ({exc})", allow_module_level=True)


@pytest.mark.parametrize(
    "kwargs",
    [{}, {"actions": "macro"}, {"observation": "abstract"}, {"max_episode_steps": 5}]
    + [
        dict(v, **m)
        for v in ({"candidate_sites": 4}, {"hidden_difficulty": True}, {"candidate_sites": 4, "hidden_difficulty": True})
        for m in ({}, {"actions": "macro"}, {"observation": "abstract"}, {"max_episode_steps": 5})
    ],
)
def test_check_env_passes_without_warnings(kwargs):
    env = rm.RoverEnv(**kwargs)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # check_env reports most problems as warnings
        check_env(env, skip_render_check=True)
    env.close()


def test_registered_envs_pass_check_env():
    for env_id in ("RoverMDP-v0", "RoverMDPMacro-v0"):
        env = gymnasium.make(env_id)
        check_env(env.unwrapped, skip_render_check=True)
        env.close()


def test_make_vec_with_a_time_limit():
    v = gymnasium.make_vec("RoverMDP-v0", num_envs=3, max_episode_steps=10)
    assert isinstance(v, rm.RoverVectorEnv) and v.num_envs == 3 and v.max_episode_steps == 10
    obs, info = v.reset(seed=4)
    assert obs.shape == (3, 7) and info["seed"].tolist() == [4, 5, 6]
    for t in range(10):
        obs, rew, term, trunc, info = v.step(np.full(3, int(rm.Action.WAIT)))
    # ten waits never end a day of the default model: every sub-env is truncated
    assert not term.any() and trunc.all()
    assert info == {}  # as SyncVectorEnv over TimeLimit reports it
    assert v._sims is None  # the time limit runs on the C batch path
    # next-step autoreset: the following step starts episode (seed + i, 1)
    obs, rew, term, trunc, info = v.step(np.zeros(3, dtype=int))
    assert not trunc.any() and rew.tolist() == [0.0, 0.0, 0.0]
    ref = rm.Simulator(seed=5)
    ref.reset(5, 1)
    assert np.array_equal(obs[1], ref.observe_array())
    v.close()


def test_dict_info_to_list_on_reset_and_step():
    for kwargs in ({}, {"max_episode_steps": 7}):
        v = DictInfoToList(gymnasium.make_vec("RoverMDP-v0", num_envs=3, **kwargs))
        _, infos = v.reset(seed=1)
        assert infos == [{"seed": 1, "episode_index": 0}, {"seed": 2, "episode_index": 0}, {"seed": 3, "episode_index": 0}]
        ended = 0
        v.action_space.seed(0)
        for _ in range(400):
            _, _, term, trunc, infos = v.step(v.action_space.sample())
            assert isinstance(infos, list) and len(infos) == 3
            for i in range(3):
                if term[i]:
                    assert set(infos[i]) == {"episode_return", "episode_length"}
                else:  # a truncated step too, as SyncVectorEnv over TimeLimit reports it
                    assert infos[i] == {}
                ended += int(term[i] or trunc[i])
        assert ended > 3
        v.close()


def test_record_episode_statistics_counts_the_same_episodes():
    v = RecordEpisodeStatistics(gymnasium.make_vec("RoverMDP-v0", num_envs=2))
    v.reset(seed=8)
    v.action_space.seed(1)
    for _ in range(300):
        _, _, term, _, info = v.step(v.action_space.sample())
        if term.any():
            i = int(np.flatnonzero(term)[0])
            assert info["episode"]["r"][i] == pytest.approx(info["episode_return"][i])
            assert info["episode"]["l"][i] == info["episode_length"][i]
            break
    else:  # pragma: no cover
        pytest.fail("no episode ended")
    v.close()


def test_wrapped_env_deepcopy_and_pickle():
    env = gymnasium.make("RoverMDP-v0")
    env.reset(seed=np.int64(3))
    for _ in range(4):
        env.step(1)
    for other in (copy.deepcopy(env), pickle.loads(pickle.dumps(env))):
        for a in [0, 2, 3, 1, 0, 0, 1]:
            assert env.unwrapped.spec.id == other.unwrapped.spec.id
            x, y = env.step(a), other.step(a)
            assert np.array_equal(x[0], y[0]) and x[1:] == y[1:]
        env.reset(seed=3)
        for _ in range(4):
            env.step(1)
