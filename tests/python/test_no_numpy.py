"""The binding without NumPy (ROVER_MDP_NO_NUMPY=1 hides it): lists and array.array."""

import subprocess
import sys
import textwrap

from conftest import subprocess_env

SCRIPT = textwrap.dedent(
    """
    import array, sys
    import rover_mdp as rm
    assert not rm.HAVE_NUMPY
    m = rm.Model()
    res = rm.evaluate(m, rm.ThresholdPolicy(3), 200, seed=4)
    assert isinstance(res.returns, array.array) and len(res.returns) == 200
    sim = rm.Simulator(m)
    by_hand = []
    for i in range(200):
        sim.reset(4, i)
        t = 0.0
        while not sim.done:
            t += sim.decide(int(sim.observe()["importance"] >= 3))[0]
        by_hand.append(t)
    assert list(res.returns) == by_hand
    assert isinstance(sim.observe_array(), array.array)
    s = rm.summarize(list(res.returns))
    assert s.mean == res.mean
    assert rm.ttest(res, list(res.returns)[::-1][:100]).df == 298
    ab = rm.Abstraction(m)
    assert ab.index([m.day_length, 0, 0, 0, 3, 0, 0]) == 3
    lr = rm.Learner(m, seed=1)
    lr.run(500)
    q = lr.q
    assert isinstance(q, list) and len(q) == 60 and len(q[0]) == 2
    lr.q = q
    assert lr.q == q
    assert len(lr.visits) == 60
    tab = rm.TabularPolicy(ab, [1] * 60)
    assert list(tab.table) == [1] * 60
    env = rm.RoverEnv(m)
    obs, info = env.reset(seed=3)
    assert isinstance(obs, tuple) and len(obs) == 7 and env.observation_space.contains(obs)
    term = False
    while not term:
        obs, r, term, trunc, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs)
    # The tuple path of the fused step: the values of step + observe.
    sim.reset(3, 1)
    env.reset()
    term = False
    while not term:
        obs, r, term, trunc, info = env.step(2)
        assert (r, term) == sim.step(2) and obs == tuple(sim.observe_array())
    assert lr.seed == 1 and lr.abstraction.bins == (6, 1, 1, 1)
    try:
        rm.RoverVectorEnv(2)
    except RuntimeError as e:
        assert "NumPy" in str(e)
    else:
        raise AssertionError("RoverVectorEnv without NumPy")
    print("ok")
    """
)


def test_binding_without_numpy():
    r = subprocess.run(
        [sys.executable, "-c", SCRIPT], env=subprocess_env(ROVER_MDP_NO_NUMPY="1"), capture_output=True, text=True
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "ok"
