"""The solver binding (rover_mdp.solver): bracket, arrays, policy handle."""

import pytest

import rover_mdp as rm
from rover_mdp import solver as rs

np = pytest.importorskip("numpy")

COARSE = dict(time_step=0.1, battery_step=0.4)


@pytest.mark.parametrize("actions", ["macro", "primitive"])
def test_bracket_and_arrays(model, actions, tmp_path):
    with rm.Solver(model, actions=actions, **COARSE) as s:
        s.run()
        up = s.upper
        lo = s.lower(episodes=2000, seed=1)
        assert lo.mean - 3 * lo.se <= up
        u2, lo2 = s.bracket()
        assert u2 == up and lo2.mean == lo.mean
        nt, nb, ns, nl = s.grid
        assert (nt, nb, ns) == (120, 25, 5)
        V = s.value()
        assert V.shape == (nt, nb, ns) and V.dtype == np.float64
        assert (V >= 0).all()
        # with at most 0.1 h left nothing can be completed (the shortest action
        # takes 0.107 h), and a site arrived at with nothing done pays f(0, 0) = 0
        assert (V[0] == 0).all()
        assert V.max() > 0
        P = s.policy_table()
        if actions == "primitive":
            assert P.shape == (nt, nb, ns, 3, 2, 3, 10)
            assert P.max() <= 3
            # an important site with nothing done is worked on somewhere
            assert np.isin(P[:, :, :, 0, 0, :, 9], (1, 2)).any()
        else:
            assert P.shape == (nt, nb, ns, 3, 10)
            assert set(np.unique(P)) <= {0, 1}
            # investigating is chosen for important sites at least somewhere
            assert P[..., 9].max() == 1
        p = s.policy()
        assert p.kind == "solver"
        # the lower bound is the lookahead policy's, which is a policy handle of its own
        la = s.lookahead_policy()
        assert la.kind == "solver"
        r = rm.evaluate(model, la, episodes=2000, seed=1)
        assert r.mean == lo.mean
        assert rm.evaluate(model, p, episodes=2000, seed=1).mean != lo.mean
        lsec, lmem, (lh, lb) = s.lookahead_stats
        assert lsec >= 0 and lmem > 0 and lh >= 0.1 - 1e-12 and lb >= 0.4 - 1e-12
        with pytest.raises(rm.InvalidArgument):
            la.save(tmp_path / "lookahead.pol", model)
        sim = rm.Simulator(model, seed=3)
        assert rs.act(la, sim) in (0, 1, 2, 3)
        sec, mem = s.stats
        assert sec >= 0 and mem > 0


def test_policy_file_and_act(model, tmp_path):
    s = rm.Solver(model, actions="primitive", **COARSE)
    s.run()
    p = s.policy()
    path = tmp_path / "solver.pol"
    p.save(path, model)
    q = rm.load_policy(path, model)
    assert q.kind == "solver"
    h, a, dims, up = rs.policy_grid(q)
    assert (h, a) == (0.1, 0.4) and dims == s.grid and up == s.upper
    a = rm.evaluate(model, p, episodes=500, seed=4)
    b = rm.evaluate(model, q, episodes=500, seed=4)
    assert a.mean == b.mean
    sim = rm.Simulator(model, seed=1)
    assert rs.act(q, sim) in (0, 1, 2, 3)
    with pytest.raises(rm.InvalidArgument):
        q.choose(sim)


def test_refusals_and_cancel(model):
    with pytest.raises(rm.InvalidArgument):
        rm.Solver(model, time_step=0.0)
    with pytest.raises(rm.InvalidArgument):
        rm.Solver(model, battery_step=float("nan"))
    with pytest.raises(ValueError):
        rm.Solver(model, actions="both")
    with pytest.raises(rm.LimitError):
        rm.Solver(model, time_step=1e-3, battery_step=1e-3)
    assert rs.memory_estimate(model, time_step=1e-3, battery_step=1e-3) > 2e9
    s = rm.Solver(model, actions="macro", **COARSE)
    calls = []
    with pytest.raises(rm.Cancelled):
        s.run(lambda f: calls.append(f) or len(calls) >= 2)
    assert len(calls) == 2
    with pytest.raises(rm.RoverError):
        s.upper  # noqa: B018 - not run
    # an exception in the callback stops the solve and is re-raised
    with pytest.raises(ZeroDivisionError):
        s.run(lambda f: 1 / 0)
    s.run()
    assert s.upper > 0


def test_presets(model):
    # The default preset is the default grid; the fine one is finer per
    # action set; a step given overrides the preset's.
    default = rs.memory_estimate(model, actions="macro")
    assert default == rs.memory_estimate(model, actions="macro", time_step=0.03125, battery_step=0.1)
    fine_macro = rs.memory_estimate(model, actions="macro", precision="fine")
    assert fine_macro == rs.memory_estimate(model, actions="macro", time_step=1 / 512, battery_step=0.025)
    fine_prim = rs.memory_estimate(model, actions="primitive", precision="fine")
    assert fine_prim == rs.memory_estimate(model, actions="primitive", time_step=1 / 256, battery_step=0.025)
    assert default < fine_macro < 1.4e9 and fine_prim < 1.4e9
    with pytest.raises(ValueError):
        rs.memory_estimate(model, precision="coarse")
    with pytest.raises(ValueError):
        rm.Solver(model, precision="finest")
    rm.Solver(model, actions="macro").check_save()
    with pytest.raises(rm.LimitError, match="98 MB"):
        rm.Solver(model, actions="macro", precision="fine").check_save()
    a = rm.Solver(model, actions="macro", precision="fine", **COARSE)
    b = rm.Solver(model, actions="macro", **COARSE)
    a.run()
    b.run()
    assert a.upper == b.upper


def test_threads_identical(model):
    a = rm.Solver(model, actions="primitive", threads=1, **COARSE)
    b = rm.Solver(model, actions="primitive", threads=2, **COARSE)
    a.run()
    b.run()
    assert a.upper == b.upper
    assert np.array_equal(a.value(), b.value())
    assert np.array_equal(a.policy_table(), b.policy_table())


def _value_iteration(path):
    """An independent value iteration of an exported MDP (docs/solver.md)."""
    meta = {}
    src, act, dst, prob, rew = [], [], [], [], []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                continue
            parts = line.split()
            if parts[0] == "T":
                src.append(int(parts[1]))
                act.append(int(parts[2]))
                dst.append(int(parts[3]))
                prob.append(float(parts[4]))
                rew.append(float(parts[5]))
            else:
                meta[parts[0]] = parts[1:]
    n = int(meta["states"][0])
    src, act, dst = np.array(src), np.array(act), np.array(dst)
    prob, rew = np.array(prob), np.array(rew)
    # (state, action) pairs, numbered in order of appearance
    key = src * 64 + act
    pairs, pair_of = np.unique(key, return_inverse=True)
    pair_state = pairs // 64
    V = np.zeros(n)
    for _ in range(100000):
        q = np.zeros(len(pairs))
        np.add.at(q, pair_of, prob * (rew + V[dst]))
        new = np.full(n, -np.inf)
        np.maximum.at(new, pair_state, q)
        new[np.isinf(new)] = 0.0  # states without actions (the terminal) are worth 0
        if np.array_equal(new, V):
            break
        V = new
    return meta, V


def test_export_matches_value_iteration(tmp_path):
    # A small model keeps the file small: one hour, one storage unit, 2 battery cells.
    m = rm.Model()
    m["day_length"] = 1.0
    m["storage_capacity"] = 1
    s = rm.Solver(m, actions="primitive", time_step=0.1, battery_step=5.0)
    s.run()
    path = tmp_path / "mdp.txt"
    s.export(path)
    meta, V = _value_iteration(path)
    assert meta["format"] == ["rover-mdp/optimistic-mdp", "1"]
    start = int(meta["start"][0])
    assert abs(V[start] - s.upper) <= 1e-9 * max(1.0, abs(s.upper))
    first, count = (int(x) for x in meta["arrivals"])
    W = s.value().reshape(-1)
    assert count == W.size
    assert np.max(np.abs(V[first:first + count] - W)) <= 1e-9 * max(1.0, W.max())
    assert s.upper > 0
    with pytest.raises(rm.InvalidArgument):
        rm.Solver(m, actions="macro", time_step=0.1, battery_step=5.0).export(tmp_path / "macro.txt")
    with pytest.raises(rm.LimitError):
        rm.Solver(rm.Model(), actions="primitive").export(tmp_path / "big.txt")
