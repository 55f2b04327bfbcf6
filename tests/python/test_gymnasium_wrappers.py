"""The registered envs inside Gymnasium 1.4's own vector envs and wrappers, as
outside training scripts (CleanRL, Stable-Baselines-style loops) use them:
RecordEpisodeStatistics per sub-environment and around the vector env, in
SyncVectorEnv and AsyncVectorEnv, in both autoreset modes, with TimeLimit
and gymnasium.make_vec. Every step is checked against returns tracked here
from the rewards: every info["episode"] is Gymnasium's statistics dict and
every "_episode" mask names exactly the sub-environments that ended.
Runs where the real gymnasium is importable (the CTest test
python-gymnasium puts ../shared/third_party/gymnasium on PYTHONPATH)."""

import warnings

import numpy as np
import pytest

import rover_mdp as rm

try:
    import gymnasium
    from gymnasium.vector import AsyncVectorEnv, AutoresetMode, SyncVectorEnv
    from gymnasium.wrappers import RecordEpisodeStatistics, TimeLimit
    from gymnasium.wrappers.vector import RecordEpisodeStatistics as VectorRecordEpisodeStatistics
except ImportError as exc:
    pytest.skip(f"the real gymnasium is not importable ({exc})", allow_module_level=True)

ENV_IDS = ["rover_mdp:RoverMDP-v0", "rover_mdp:RoverMDPMacro-v0"]
MODES = [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP]

# Keys Gymnasium 1.4's wrappers and vector envs write into info (audited in
# gymnasium/wrappers and gymnasium/vector): the binding must write none.
GYMNASIUM_KEYS = {"episode", "_episode", "final_obs", "_final_obs", "final_info", "_final_info", "TimeLimit.truncated"}


class Tracker:
    """Each sub-environment's return and length, from the rewards alone."""

    def __init__(self, n, mode):
        self.mode = mode
        self.ret = np.zeros(n)
        self.len = np.zeros(n, dtype=np.int64)
        self.restarting = np.zeros(n, dtype=bool)  # next-step autoreset: this step resets

    def step(self, rew, done):
        if self.mode == AutoresetMode.NEXT_STEP:
            moved = ~self.restarting
            self.ret[self.restarting] = 0.0
            self.len[self.restarting] = 0
            self.ret[moved] += rew[moved]
            self.len[moved] += 1
        else:
            self.ret += rew
            self.len += 1
        ended = (self.ret.copy(), self.len.copy())
        if self.mode == AutoresetMode.NEXT_STEP:
            self.restarting = done.copy()
        else:
            self.ret[done] = 0.0
            self.len[done] = 0
        return ended


def check_run(vec, steps, mode, per_env_stats, seed=11, step_reset_info=True):
    """Steps vec with random actions; returns (episodes ended, steps in which
    one sub-environment reset while another ended). step_reset_info: the
    vector env merges its sub-envs' reset infos into the step's (Gymnasium's
    Sync and AsyncVectorEnv; RoverVectorEnv reports them at reset only)."""
    n = vec.num_envs
    vec.action_space.seed(seed)
    _, info = vec.reset(seed=seed)
    assert not GYMNASIUM_KEYS & set(info), sorted(info)
    assert info["episode_index"].tolist() == [0] * n and info["_episode_index"].all()
    track = Tracker(n, mode)
    ended = both = 0
    for _ in range(steps):
        restarting = track.restarting.copy()
        _, rew, term, trunc, info = vec.step(vec.action_space.sample())
        done = term | trunc
        ret, length = track.step(rew, done)
        # With next-step autoreset the reset info of a restarting sub-env
        # joins the step's info; with same-step, that of an ended one.
        resets = restarting if mode == AutoresetMode.NEXT_STEP else done
        if resets.any() and step_reset_info:
            assert np.array_equal(info["_episode_index"], resets)
        else:
            assert "episode_index" not in info
        stats = info
        if per_env_stats and mode == AutoresetMode.SAME_STEP:
            stats = info.get("final_info", {})  # the ended episode's info
        if done.any():
            ep, mask = stats["episode"], stats["_episode"]
            assert isinstance(ep, dict), ep
            # the vector wrapper's dict, or the per-env dicts merged with their masks
            assert set(ep) in ({"r", "l", "t"}, {"r", "l", "t", "_r", "_l", "_t"}), sorted(ep)
            for k in ("_r", "_l", "_t"):
                assert k not in ep or np.array_equal(ep[k], done)
            assert mask.dtype == np.bool_ and np.array_equal(mask, done)
            assert np.allclose(ep["r"][done], ret[done], rtol=0, atol=1e-9)
            assert np.array_equal(ep["l"][done], length[done])
            ended += int(done.sum())
            # steps where a reset's info and an end's statistics meet in one info dict
            if mode == AutoresetMode.NEXT_STEP and restarting.any():
                both += 1
            if mode == AutoresetMode.SAME_STEP and done.sum() >= 2:
                both += 1
        else:
            assert "episode" not in stats and "_episode" not in stats
        if "episode" in info:
            assert isinstance(info["episode"], dict)
        if term.any():  # the binding's own statistics sit under their own keys
            src = info.get("final_info", {}) if mode == AutoresetMode.SAME_STEP else info
            assert np.array_equal(src["_episode_return"], term)
            assert np.allclose(src["episode_return"][term], ret[term], rtol=0, atol=1e-9)
        assert not (restarting & done).any()  # a restarting sub-environment does not end
    return ended, both


def make_vector(kind, env_id, n, mode, per_env_stats, limits=None):
    """Sub-env i is gymnasium.make(env_id), with max_episode_steps=limits[i] if given."""

    def thunk(i):
        env = gymnasium.make(env_id, max_episode_steps=None if limits is None else limits[i])
        return RecordEpisodeStatistics(env) if per_env_stats else env

    cls = SyncVectorEnv if kind == "sync" else AsyncVectorEnv
    vec = cls([lambda i=i: thunk(i) for i in range(n)], autoreset_mode=mode)
    return vec if per_env_stats else VectorRecordEpisodeStatistics(vec)


@pytest.mark.parametrize("per_env_stats", [True, False], ids=["per-env-stats", "vector-stats"])
@pytest.mark.parametrize("mode", MODES, ids=lambda m: m.value)
@pytest.mark.parametrize("kind", ["sync", "async"])
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_record_episode_statistics_in_vector_envs(env_id, kind, mode, per_env_stats):
    steps = 2000 if kind == "sync" else 600
    vec = make_vector(kind, env_id, 6, mode, per_env_stats)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ended, both = check_run(vec, steps, mode, per_env_stats)
    vec.close()
    assert ended > 40
    assert both > 0, "no step had one sub-env resetting while another ended"


@pytest.mark.parametrize("mode", MODES, ids=lambda m: m.value)
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_time_limit_inside_vector_envs(env_id, mode):
    for per_env_stats in (True, False):
        # limits of 5 to 8 steps: truncations in some sub-envs while others reset
        vec = make_vector("sync", env_id, 4, mode, per_env_stats, limits=[5, 6, 7, 8])
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            ended, both = check_run(vec, 300, mode, per_env_stats)
        vec.close()
        assert ended >= 300 // 9 * 4 and both > 0


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_make_vec_sync_with_record_episode_statistics(env_id):
    vec = gymnasium.make_vec(env_id, num_envs=5, vectorization_mode="sync", wrappers=[RecordEpisodeStatistics])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ended, both = check_run(vec, 1500, AutoresetMode.NEXT_STEP, per_env_stats=True)
    vec.close()
    assert ended > 30 and both > 0


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_make_vec_vector_entry_point_with_record_episode_statistics(env_id):
    vec = VectorRecordEpisodeStatistics(gymnasium.make_vec(env_id, num_envs=5))
    assert isinstance(vec.unwrapped, rm.RoverVectorEnv) and vec.unwrapped._sims is None
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ended, both = check_run(vec, 1500, AutoresetMode.NEXT_STEP, per_env_stats=False, step_reset_info=False)
    vec.close()
    assert ended > 30 and both > 0


@pytest.mark.parametrize("actions", ["primitive", "macro"])
def test_one_time_limit_behaviour(actions):
    """RoverEnv(max_episode_steps=N), gymnasium.make(..., max_episode_steps=N)
    (TimeLimit) and TimeLimit(RoverEnv(), N) give the same steps and infos."""
    env_id = "rover_mdp:RoverMDP-v0" if actions == "primitive" else "rover_mdp:RoverMDPMacro-v0"
    envs = [
        rm.RoverEnv(actions=actions, max_episode_steps=6),
        gymnasium.make(env_id, max_episode_steps=6),
        TimeLimit(rm.RoverEnv(actions=actions), 6),
    ]
    assert isinstance(envs[1], TimeLimit) and envs[1].spec.max_episode_steps == 6
    rng = np.random.default_rng(3)
    runs = [[] for _ in envs]
    acts = rng.integers(envs[0].action_space.n, size=400)
    for run, env in zip(runs, envs):
        obs, info = env.reset(seed=4)
        run.append((obs.tobytes(), sorted(info.items())))
        for a in acts:
            obs, r, term, trunc, info = env.step(int(a))
            run.append((obs.tobytes(), r, term, trunc, sorted(info.items())))
            if term or trunc:
                obs, info = env.reset()
                run.append((obs.tobytes(), sorted(info.items())))
    assert runs[0] == runs[1] == runs[2]
    assert any(step[3] for step in runs[0] if len(step) == 5)  # some steps truncated
    for env in envs:
        env.close()


@pytest.mark.parametrize("actions", ["primitive", "macro"])
def test_vector_time_limit_matches_sync_vector_env(actions):
    """The vector entry point's time limit (on the C batch) steps exactly as
    SyncVectorEnv over gymnasium.make's TimeLimit: the same observations,
    rewards, flags and statistics."""
    env_id = "rover_mdp:RoverMDP-v0" if actions == "primitive" else "rover_mdp:RoverMDPMacro-v0"
    a = gymnasium.make_vec(env_id, num_envs=4, max_episode_steps=5)
    b = gymnasium.make_vec(env_id, num_envs=4, vectorization_mode="sync", max_episode_steps=5)
    assert isinstance(a, rm.RoverVectorEnv) and a._sims is None and isinstance(b, SyncVectorEnv)
    oa, _ = a.reset(seed=9)
    ob, _ = b.reset(seed=9)
    assert np.array_equal(oa, ob)
    rng = np.random.default_rng(1)
    truncated = 0
    for _ in range(500):
        act = rng.integers(a.single_action_space.n, size=4)
        ra, rb = a.step(act), b.step(act)
        for x, y in zip(ra[:4], rb[:4]):
            assert np.array_equal(x, y)
        truncated += int(ra[3].sum())
        for key in ("episode_return", "episode_length"):
            assert (key in ra[4]) == (key in rb[4])
            if key in ra[4]:
                m = ra[4]["_" + key]
                assert np.array_equal(m, rb[4]["_" + key]) and np.array_equal(ra[4][key][m], rb[4][key][m])
    assert truncated > 100
    a.close()
    b.close()


def test_cleanrl_style_loop_logs_only_true_returns():
    """An unmodified CleanRL-style loop: gym.make("rover_mdp:...") wrapped in
    RecordEpisodeStatistics inside SyncVectorEnv, 100,000 environment steps
    per env id, warnings as errors; every logged return is the true one."""
    for env_id in ENV_IDS:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            envs = SyncVectorEnv([lambda: RecordEpisodeStatistics(gymnasium.make(env_id)) for _ in range(8)])
            envs.single_action_space.seed(1)
            obs, _ = envs.reset(seed=1)
            track = Tracker(8, AutoresetMode.NEXT_STEP)
            logged = 0
            for _ in range(100_000 // 8):
                actions = np.array([envs.single_action_space.sample() for _ in range(8)])
                obs, rew, term, trunc, infos = envs.step(actions)
                ret, length = track.step(rew, term | trunc)
                if "episode" in infos:  # CleanRL's logging
                    for i in np.flatnonzero(infos["_episode"]):
                        assert infos["episode"]["r"][i] == pytest.approx(ret[i], abs=1e-9)
                        assert infos["episode"]["l"][i] == length[i]
                        logged += 1
            envs.close()
        assert logged > 1000
