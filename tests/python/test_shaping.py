"""rover_mdp.Learner's warm start from a policy and potential-based shaping (experimental, docs/learners.md)."""

import numpy as np
import pytest

import rover_mdp as rm
from rover_mdp import solver
from rover_mdp.errors import InvalidArgument, MismatchError, StateError


@pytest.fixture(scope="module")
def primitive_solver_policy():
    m = rm.Model()
    s = solver.Solver(m, "primitive", time_step=0.0625, battery_step=0.4, threads=1)
    s.run()
    p = s.policy()
    s.close()
    yield m, p
    p.close()
    m.close()


def test_warm_start_policy(model):
    th = rm.ThresholdPolicy(3)
    lr = rm.Learner(model, seed=1, algorithm="q", initial_q=2.5)
    lr.warm_start_policy(th, episodes=300, seed=9)
    q = lr.q
    assert lr.episodes == 0 and lr.visits.sum() == 0
    # Threshold 3 investigates at importance 3..9: their leave values are never set.
    imp = np.arange(60) % 10
    assert np.all(q[imp >= 3, 0] == 2.5)
    assert np.all(q[imp < 3, 1] == 2.5)
    assert np.sum(q != 2.5) > 20
    # The start pair occurs first on every day: its value is the mean total return.
    ev = rm.evaluate(model, th, episodes=300, seed=9, threads=1)
    start = int(model.get("start_importance"))
    assert q[start, 1 if start >= 3 else 0] == pytest.approx(ev.mean, rel=1e-12)
    with pytest.raises(InvalidArgument, match="already learned"):
        lr.run(1)
        lr.warm_start_policy(th, episodes=10)
    with pytest.raises(TypeError):
        rm.Learner(model).warm_start_policy("threshold:3")


def test_potential(primitive_solver_policy):
    m, p = primitive_solver_policy
    lr = rm.Learner(m, seed=2, algorithm="sarsa", actions="primitive")
    sim = rm.Simulator(m, seed=4)
    with pytest.raises(StateError):
        lr.potential(sim)
    lr.set_potential(p)
    assert solver.policy_grid(p)[:2] == (0.0625, 0.4)
    assert lr.potential(sim) > 0
    plain = rm.Learner(m, seed=2, algorithm="sarsa", actions="primitive")
    lr.run(300)
    plain.run(300)
    assert not np.array_equal(lr.q, plain.q)
    lr.set_potential(None)
    with pytest.raises(StateError):
        lr.potential(sim)
    with pytest.raises(InvalidArgument, match="solver policy"):
        lr.set_potential(rm.ThresholdPolicy(3))
    macro = rm.Learner(m, seed=2)
    with pytest.raises(MismatchError, match="primitive actions"):
        macro.warm_start_policy(p, episodes=10)
