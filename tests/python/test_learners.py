"""rover_mdp.Learner with the algorithms and action sets of docs/learners.md (experimental)."""

import os

import numpy as np
import pytest

import rover_mdp as rm
from rover_mdp import solver
from rover_mdp.errors import InvalidArgument


@pytest.mark.parametrize("algorithm", ["mc", "mc-every", "q", "sarsa", "hierarchical"])
@pytest.mark.parametrize("actions", ["macro", "primitive"])
def test_algorithms_and_action_sets(model, tmp_path, algorithm, actions):
    lr = rm.Learner(model, seed=3, algorithm=algorithm, actions=actions, lambda_=0.6)
    assert lr.algorithm == algorithm and lr.actions == actions
    width = 2 if actions == "macro" else 4
    assert lr.n_actions == width and lr.n_states == (60 if actions == "macro" else 360)
    assert lr.get("lambda") == 0.6
    lr.run(500)
    assert lr.q.shape == (lr.n_states, width) and lr.visits.shape == (lr.n_states, width)
    assert lr.visits.sum() > 0
    p = lr.policy()
    assert p.kind == ("tabular" if actions == "macro" else "tabular-primitive")
    assert rm.evaluate(model, p, episodes=200, seed=1).mean > 0
    path = os.fspath(tmp_path / "l.json")
    lr.save(path)
    back = rm.Learner.load(path, model)
    assert back.algorithm == algorithm and back.actions == actions
    assert np.array_equal(back.q, lr.q)
    # Continued after a load: the same as one run.
    whole = rm.Learner(model, seed=3, algorithm=algorithm, actions=actions, lambda_=0.6)
    whole.run(700)
    back.run(200)
    assert np.array_equal(back.q, whole.q)
    if algorithm == "hierarchical":
        # H (6 time bins) is saved and continued with Q.
        assert whole.high.shape == (6,) and np.array_equal(back.high, whole.high)
        assert np.array_equal(back.high_visits, whole.high_visits) and whole.high_visits.sum() > 0
    else:
        assert lr.high is None and lr.high_visits is None


def test_primitive_policy_acts(model):
    lr = rm.Learner(model, seed=1, actions="primitive")
    lr.run(300)
    sim = rm.Simulator(model, seed=0)
    a = solver.act(lr.policy(), sim)
    assert a in (0, 1, 2, 3)
    with pytest.raises(rm.InvalidArgument):
        lr.policy().choose(sim)


def test_unknown_algorithm(model):
    with pytest.raises(ValueError):
        rm.Learner(model, algorithm="td")
    with pytest.raises(ValueError):
        rm.Learner(model, actions="both")


def test_algorithm_names_match_the_library():
    from ctypes import byref, c_char_p, c_int

    from rover_mdp import learner as _learner
    from rover_mdp._lib import lib

    for name, value in _learner.ALGORITHMS.items():
        out, back = c_char_p(), c_int(-1)
        assert lib.rover_learner_algorithm_name(value, byref(out)) == 0 and out.value.decode() == name
        assert lib.rover_learner_algorithm_parse(name.encode(), byref(back)) == 0 and back.value == value


def test_warm_start(model):
    macro = rm.Learner(model, seed=5)
    macro.run(2000)
    prim = rm.Learner(model, seed=6, actions="primitive")
    prim.warm_start(macro)
    q, mq = prim.q.reshape(60, 3, 2, 4), macro.q
    low = np.minimum(mq[:, 0], mq[:, 1]) - 1.0
    assert np.array_equal(q[:, 0, 0, 0], mq[:, 0])  # leave
    assert np.array_equal(q[:, 0, 0, 1], mq[:, 1])  # picture, p < 2
    assert np.array_equal(q[:, 2, 0, 1], low)  # a third picture
    assert np.array_equal(q[:, 1, 1, 2], low)  # spectrometer after satisfactory data
    assert np.array_equal(q[:, 0, 0, 3], low)  # wait
    assert prim.visits.sum() == 0 and prim.episodes == 0
    with pytest.raises(InvalidArgument):
        macro.warm_start(macro)
    prim.run(10)
    with pytest.raises(InvalidArgument):
        prim.warm_start(macro)
