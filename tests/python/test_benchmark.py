"""The benchmark protocol in Python (rover_mdp.benchmarking, docs/benchmark.md):
the reserved seeds, a library policy against a callable through
RoverVectorEnv on the same episodes, the normalised score and the env's
get_normalized_score."""

import json
import os
import subprocess

import numpy as np
import pytest

import rover_mdp as rm
from rover_mdp import benchmarking as bm


def test_reserved_seeds_come_from_the_library():
    assert bm.SEED == 0x62656E6368000000 and bm.STREAMS == 100
    assert bm.seed_is_reserved(bm.SEED) and bm.seed_is_reserved(bm.SEED + 99)
    assert not bm.seed_is_reserved(bm.SEED + 100) and not bm.seed_is_reserved(bm.SEED - 1)
    assert not bm.seed_is_reserved(0) and not bm.seed_is_reserved(1)


def test_episodes_are_the_reserved_streams():
    r = rm.benchmark(rm.ThresholdPolicy(3), episodes=500, score=False)
    assert r.episodes == 500 and r.returns.shape == (500,) and r.score is None
    for i in (0, 57, 99):
        e = rm.evaluate(None, rm.ThresholdPolicy(3), 5, seed=bm.SEED + i)
        assert np.array_equal(e.returns, r.returns[5 * i : 5 * i + 5])
    assert r.summary == rm.summarize(r.returns)


def test_a_callable_meets_the_same_days_as_the_policy():
    """A callable that acts as threshold 3 (investigate iff importance >= 3)
    on RoverVectorEnv's batched observations gets the policy's returns, bit
    for bit, and so the same mean."""
    policy = rm.benchmark(rm.ThresholdPolicy(3), episodes=1000)
    calls = []

    def threshold3(obs):
        calls.append(obs.shape)
        return (obs[:, 4] >= 3).astype(np.int64)

    fn = rm.benchmark(threshold3, actions="macro", episodes=1000)
    assert calls[0] == (bm.STREAMS, 7)
    assert np.array_equal(fn.returns, policy.returns)
    assert fn.mean == policy.mean and fn.se == policy.se and fn.score == policy.score
    assert fn.ci95 == policy.ci95 and fn.ci95[0] < fn.mean < fn.ci95[1]


def test_primitive_callable_and_policy_action_sets():
    never = rm.benchmark(rm.ThresholdPolicy(10), episodes=200, score=False)
    assert never.actions == "macro"
    leave = rm.benchmark(lambda obs: np.zeros(len(obs), dtype=np.int64), actions="primitive", episodes=200,
                         score=False)
    assert leave.actions == "primitive"
    assert np.array_equal(leave.returns, never.returns)  # always leaving is threshold 10 in either action set
    with pytest.raises(ValueError, match="macro action set"):
        rm.benchmark(rm.ThresholdPolicy(3), actions="primitive", episodes=100)


def test_bad_arguments():
    with pytest.raises(ValueError, match="multiple of 100"):
        rm.benchmark(rm.ThresholdPolicy(3), episodes=150)
    with pytest.raises(ValueError, match="multiple of 100"):
        rm.benchmark(rm.ThresholdPolicy(3), episodes=0)
    with pytest.raises(TypeError):
        rm.benchmark(3, episodes=100)
    with pytest.raises(ValueError):
        rm.benchmark(lambda o: np.zeros(len(o), dtype=int), actions="other", episodes=100)


def test_normalized_score_interval():
    ref = bm.benchmark_reference()
    assert ref["format"] == "rover-mdp-benchmark-reference" and ref["version"] == 1
    z = ref["zero"]["mean"]
    for actions in ("macro", "primitive"):
        lo, hi = ref["optimum"][actions]["lower"], ref["optimum"][actions]["upper"]
        assert z < lo <= hi
        assert rm.normalized_score(z, actions) == (0.0, 0.0)
        a, b = rm.normalized_score(lo, actions)
        assert b == pytest.approx(100.0) and a == pytest.approx(100 * (lo - z) / (hi - z)) and a <= b
        a, b = rm.normalized_score(hi, actions)
        assert a == pytest.approx(100.0) and b >= a
        a, b = rm.normalized_score(z - 10, actions)  # below the reference: negative, still ordered
        assert a <= b < 0
    with pytest.raises(ValueError):
        rm.normalized_score(150.0, "other")


def test_env_get_normalized_score():
    env = rm.RoverEnv(actions="macro")
    assert env.get_normalized_score(150.0) == rm.normalized_score(150.0, "macro")
    env.close()
    v = rm.RoverVectorEnv(2, actions="primitive")
    lo, hi = v.get_normalized_score(np.array([150.0, 160.0]))
    assert lo.shape == (2,) and (lo[1], hi[1]) == rm.normalized_score(160.0, "primitive")
    v.close()
    other = rm.RoverEnv(params={"day_length": 10.0})
    with pytest.raises(rm.MismatchError, match="default model"):
        other.get_normalized_score(150.0)
    other.close()


def test_reference_file_from_the_environment(tmp_path, monkeypatch):
    doc = dict(bm.benchmark_reference(), model_fingerprint="0000000000000000")
    path = tmp_path / "ref.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(rm.MismatchError):
        rm.benchmark(rm.ThresholdPolicy(3), episodes=100, reference=str(path))
    path.write_text(json.dumps(dict(doc, version=2)))
    monkeypatch.setattr(bm, "_REFERENCE_CACHE", {})
    monkeypatch.setenv("ROVER_MDP_BENCHMARK_REFERENCE", str(path))
    with pytest.raises(ValueError, match="version"):
        rm.normalized_score(150.0)


def test_the_command_gives_the_same_figures():
    cli = os.environ.get("ROVER_MDP_CLI")
    if not cli:
        pytest.skip("ROVER_MDP_CLI (the rover-mdp command of this build) is not set")
    out = subprocess.run([cli, "benchmark", "--policy", "threshold:3", "--episodes", "1000", "--format", "json"],
                         capture_output=True, text=True, check=True,
                         env=dict(os.environ, ROVER_MDP_BENCHMARK_REFERENCE=bm.REFERENCE_FILE)).stdout
    d = json.loads(out)
    r = rm.benchmark(rm.ThresholdPolicy(3), episodes=1000)
    assert d["mean"] == r.mean and d["se"] == r.se
    assert (d["ci95_low"], d["ci95_high"]) == r.ci95 and (d["score_low"], d["score_high"]) == r.score
