"""The model variants in the binding (docs/model.md, "Variants"): the
experimental calls (rover_mdp.variants) and RoverEnv / RoverVectorEnv with
candidate sites and hidden difficulty, their spaces and the env contract."""

import numpy as np
import pytest

import rover_mdp as rm
from rover_mdp import variants
from envcheck import check_env

try:
    import gymnasium
except ImportError:
    gymnasium = None

VARIANTS = [dict(candidate_sites=4), dict(hidden_difficulty=True), dict(candidate_sites=3, hidden_difficulty=True)]
MODES = [
    dict(actions="primitive", observation="full"),
    dict(actions="macro", observation="full"),
    dict(actions="primitive", observation="abstract"),
    dict(actions="macro", observation="abstract"),
    dict(actions="primitive", observation="full", max_episode_steps=7),
]


@pytest.mark.parametrize("variant", VARIANTS, ids=lambda v: ",".join(f"{k}={x}" for k, x in v.items()))
@pytest.mark.parametrize("mode", MODES, ids=lambda m: "-".join(str(x) for x in m.values()))
def test_env_contract_on_the_variants(variant, mode):
    assert check_env(lambda: rm.RoverEnv(**variant, **mode), gymnasium)


def test_spaces_describe_the_variants():
    env = rm.RoverEnv(candidate_sites=4, hidden_difficulty=True)
    assert env.action_space.n == 4 + 4
    assert env.observation_space.shape == (7 + 3 + 1 + 3 * 4,)
    assert env.model["candidate_sites"] == 4 and env.model["hidden_difficulty"] == 1
    env.close()
    env = rm.RoverEnv(hidden_difficulty=True, actions="macro")
    assert env.action_space.n == 2 and env.observation_space.shape == (10,)
    env.close()
    env = rm.RoverEnv(candidate_sites=1, hidden_difficulty=False)  # the base model
    assert env.action_space.n == 4 and env.observation_space.shape == (7,)
    env.close()
    with pytest.raises(rm.InvalidArgument, match="candidate_sites"):
        rm.RoverEnv(candidate_sites=9)


def test_depart_then_drive_to_a_candidate():
    env = rm.RoverEnv(candidate_sites=3)
    obs, _ = env.reset(seed=3)
    assert obs[7] == 0.0  # not choosing
    obs, r, term, trunc, _ = env.step(4)  # depart: candidates drawn, nothing else moves
    assert r == 0.0 and not term and obs[7] == 1.0 and obs[0] == 12.0
    cands = obs[8:].reshape(3, 3)
    obs2, r, term, trunc, _ = env.step(4 + 2)  # drive to candidate 2
    assert obs2[7] == 0.0 and not term
    assert obs2[4] == cands[2, 0] and obs2[3] == cands[2, 1]
    assert obs2[0] == 12.0 - cands[2, 2]
    env.close()


def test_leave_drives_to_the_most_important_candidate():
    with rm.Simulator(rm.Model(candidate_sites=5), seed=8) as a, rm.Simulator(rm.Model(candidate_sites=5), seed=8) as b:
        drives = 0
        for leg in range(12):
            a.step(rm.Action.LEAVE)
            if variants.depart(b):  # else the battery could not pay: both waited
                c = variants.candidates(b)
                best = max(range(5), key=lambda k: (c[k][0], -k))
                variants.leave_to(b, best)
                drives += 1
            assert np.array_equal(a.observe_array(), b.observe_array())
        assert drives >= 3


def test_policy_candidate():
    """A threshold policy names the default candidate; a K = 3 solver policy
    its own, which the engine's lower bound follows (docs/solver.md)."""
    model = rm.Model(candidate_sites=3)
    solver = rm.Solver(model, actions="macro", time_step=0.1, battery_step=1.0)
    solver.run()
    mine = solver.policy()
    with rm.Simulator(model, seed=4) as sim:
        with pytest.raises(rm.RoverError):
            variants.policy_candidate(rm.ThresholdPolicy(3), sim)  # not choosing
        assert variants.depart(sim)
        c = variants.candidates(sim)
        assert variants.policy_candidate(rm.ThresholdPolicy(3), sim) == max(range(3), key=lambda k: (c[k][0], -k))
        assert 0 <= variants.policy_candidate(mine, sim) < 3


def test_solver_tables_of_the_hidden_difficulty():
    """With the difficulty hidden the solver's difficulty axis holds the belief
    states: 3 N + 3 = 21 (N = 6) primitive, 6 arrival choices macro."""
    model = rm.Model(hidden_difficulty=1)
    for actions, tail in (("primitive", (3, 2, 21, 10)), ("macro", (6, 10))):
        s = rm.Solver(model, actions=actions, time_step=0.1, battery_step=1.0)
        s.run()
        nt, nb, ns, _ = s.grid
        assert s.policy_table().shape == (nt, nb, ns) + tail


def test_solver_belief_runs():
    """belief_runs (options version 2) sets the cap N: the tables follow it,
    the bound changes with it, and a value outside 1..64 is refused."""
    model = rm.Model(hidden_difficulty=1)
    uppers = []
    for n in (1, 2):
        s = rm.Solver(model, actions="primitive", time_step=0.1, battery_step=1.0, belief_runs=n)
        s.run()
        nt, nb, ns, _ = s.grid
        assert s.policy_table().shape == (nt, nb, ns, 3, 2, 3 * n + 3, 10)
        uppers.append(s.upper)
    assert uppers[0] != uppers[1]
    for bad in (0, 65):
        with pytest.raises(rm.InvalidArgument, match="belief_runs"):
            rm.Solver(model, actions="primitive", time_step=0.1, battery_step=1.0, belief_runs=bad)


def test_belief_is_a_distribution_and_refused_when_observed():
    with rm.Simulator(rm.Model(hidden_difficulty=1), seed=2) as sim:
        assert variants.belief(sim) == (1.0, 0.0, 0.0)  # the start site (easy) is known
        sim.step(rm.Action.LEAVE)
        b = variants.belief(sim)
        assert abs(sum(b) - 1.0) < 1e-15 and all(0 < x < 1 for x in b)
        assert variants.spectrometer_runs(sim) == (0, 0)
    with rm.Simulator(rm.Model(), seed=2) as sim:
        with pytest.raises(rm.InvalidArgument, match="hidden_difficulty"):
            variants.belief(sim)
        with pytest.raises(rm.InvalidArgument, match="candidate_sites"):
            variants.depart(sim)


def test_vector_env_matches_the_single_env():
    n = 3
    v = rm.RoverVectorEnv(n, candidate_sites=3, hidden_difficulty=True)
    assert v.single_observation_space.shape == (7 + 3 + 1 + 9,) and v.single_action_space.n == 7
    envs = [rm.RoverEnv(candidate_sites=3, hidden_difficulty=True) for _ in range(n)]
    obs, _ = v.reset(seed=10)
    for i, e in enumerate(envs):
        o, _ = e.reset(seed=10 + i)
        assert np.array_equal(obs[i], o)
    rng = np.random.default_rng(1)
    for t in range(60):
        acts = rng.integers(v.single_action_space.n, size=n)
        obs, rew, term, trunc, _ = v.step(acts)
        assert v.observation_space.contains(obs)
        for i, e in enumerate(envs):
            o, r, d, _, _ = e.step(int(acts[i]))
            assert np.array_equal(obs[i], o) and rew[i] == r and bool(term[i]) == d
            if d:
                break
        if term.any():
            break
    v.close()
    for e in envs:
        e.close()
