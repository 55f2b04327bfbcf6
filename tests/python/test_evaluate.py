"""Batch evaluation against stepping a Simulator by hand, statistics, t-tests."""

import math

import numpy as np
import pytest

import rover_mdp as rm


def returns_by_hand(model, choose, episodes, seed):
    """Episode i of an evaluation is episode (seed, i) of a Simulator."""
    sim = rm.Simulator(model, seed)
    out = []
    for i in range(episodes):
        sim.reset(seed, i)
        total = 0.0
        while not sim.done:
            r, _ = sim.decide(choose(sim))
            total += r
        out.append(total)
    return np.array(out)


@pytest.mark.parametrize("threshold", [0, 3, 7, 10])
def test_threshold_evaluation_equals_stepping_by_hand(model, threshold):
    res = rm.evaluate(model, rm.ThresholdPolicy(threshold), 300, seed=17, threads=2)
    by_hand = returns_by_hand(model, lambda s: int(s.observe()["importance"] >= threshold), 300, 17)
    assert np.array_equal(res.returns, by_hand)  # exactly equal
    assert res.seed == 17 and res.episodes == 300


def test_tabular_and_callback_evaluation_equal_stepping_by_hand(model, abstraction):
    rng = np.random.default_rng(11)
    table = rng.integers(0, 2, abstraction.n_states)
    tab = rm.TabularPolicy(abstraction, table)
    by_hand = returns_by_hand(model, lambda s: int(table[abstraction.index_sim(s)]), 200, 5)
    assert np.array_equal(rm.evaluate(model, tab, 200, seed=5).returns, by_hand)
    cb = rm.CallbackPolicy(abstraction, lambda obs, state: int(table[state]))
    assert np.array_equal(rm.evaluate(model, cb, 200, seed=5).returns, by_hand)


def test_learned_policy_evaluation_equals_stepping_by_hand(model):
    learner = rm.Learner(model, seed=3)
    learner.run(5000)
    pol = learner.policy()
    ab = pol.abstraction
    table = pol.table
    by_hand = returns_by_hand(model, lambda s: int(table[ab.index_sim(s)]), 150, 23)
    assert np.array_equal(rm.evaluate(model, pol, 150, seed=23).returns, by_hand)


def test_result_does_not_depend_on_threads(model):
    p = rm.ThresholdPolicy(4)
    r1 = rm.evaluate(model, p, 5000, seed=2, threads=1)
    for t in (0, 2, 3, 7):
        rt = rm.evaluate(model, p, 5000, seed=2, threads=t)
        assert np.array_equal(rt.returns, r1.returns)
        assert (rt.mean, rt.sd) == (r1.mean, r1.sd)


def test_summary_statistics(model):
    res = rm.evaluate(model, rm.ThresholdPolicy(3), 4000, seed=9)
    x = res.returns
    assert res.mean == pytest.approx(x.mean(), rel=1e-12)
    assert res.sd == pytest.approx(x.std(ddof=1), rel=1e-9)
    assert res.se == pytest.approx(x.std(ddof=1) / math.sqrt(x.size), rel=1e-9)
    assert (res.min, res.max) == (x.min(), x.max())
    s = rm.summarize(x)
    assert s.episodes == 4000 and s.mean == pytest.approx(res.mean, rel=1e-12)
    assert res.summary() == rm.Summary(res.episodes, res.mean, res.sd, res.se, res.min, res.max)
    lo, hi = res.ci(0.95)
    assert lo < res.mean < hi
    assert hi - res.mean == pytest.approx(1.96 * res.se, rel=0.01)


def test_without_returns(model):
    a = rm.evaluate(model, rm.ThresholdPolicy(3), 1000, seed=4, returns=False)
    b = rm.evaluate(model, rm.ThresholdPolicy(3), 1000, seed=4)
    assert a.returns is None and a.mean == b.mean and a.sd == b.sd


def test_evaluation_arguments(model, abstraction):
    p = rm.ThresholdPolicy(3)
    with pytest.raises(rm.InvalidArgument):
        rm.evaluate(model, p, 0)
    with pytest.raises(rm.InvalidArgument):
        rm.evaluate(model, p, 10, threads=257)
    with pytest.raises(ValueError):
        rm.evaluate(model, p, 10, seed=-1)
    with pytest.raises(TypeError):
        rm.evaluate(model, "not a policy", 10)
    other = rm.Model(day_length=model.day_length / 2)
    tab = rm.TabularPolicy(abstraction, np.ones(abstraction.n_states, dtype=np.int32))
    with pytest.raises(rm.MismatchError):
        rm.evaluate(other, tab, 10)
    assert rm.evaluate(None, p, 10, seed=1).episodes == 10  # default model


def _student(x, y):
    nx, ny = len(x), len(y)
    sp2 = ((nx - 1) * x.var(ddof=1) + (ny - 1) * y.var(ddof=1)) / (nx + ny - 2)
    t = (x.mean() - y.mean()) / math.sqrt(sp2 * (1 / nx + 1 / ny))
    return t, nx + ny - 2


def _welch(x, y):
    vx, vy = x.var(ddof=1) / len(x), y.var(ddof=1) / len(y)
    t = (x.mean() - y.mean()) / math.sqrt(vx + vy)
    df = (vx + vy) ** 2 / (vx**2 / (len(x) - 1) + vy**2 / (len(y) - 1))
    return t, df


def test_ttest_matches_the_formulas(model):
    a = rm.evaluate(model, rm.ThresholdPolicy(3), 800, seed=1)
    b = rm.evaluate(model, rm.ThresholdPolicy(6), 500, seed=2)
    for welch, ref in ((False, _student), (True, _welch)):
        t_ref, df_ref = ref(a.returns, b.returns)
        r = rm.ttest(a, b, welch=welch)
        assert r.t == pytest.approx(t_ref, rel=1e-9)
        assert r.df == pytest.approx(df_ref, rel=1e-9)
        assert r.difference == pytest.approx(a.mean - b.mean, rel=1e-12)
        assert r.p_value == pytest.approx(rm.t_two_sided_p(r.t, r.df), rel=1e-12)
        assert r.ci_low < r.difference < r.ci_high and r.confidence == 0.95
        # the same from arrays, from summaries, and mixed
        r2 = rm.ttest(a.returns, b.returns, welch=welch)
        r3 = rm.ttest(a.summary(), b.summary(), welch=welch)
        r4 = rm.ttest(a.returns, b.summary(), welch=welch)
        for other in (r2, r3, r4):
            assert other.t == pytest.approx(r.t, rel=1e-9) and other.df == pytest.approx(r.df, rel=1e-9)
    assert rm.ttest(a, b, confidence=0.99).confidence == 0.99
    with pytest.raises(rm.InvalidArgument):
        rm.ttest([1.0], [2.0, 3.0])


def test_t_distribution_tail():
    assert rm.t_two_sided_p(0.0, 10) == pytest.approx(1.0)
    assert rm.t_two_sided_p(1.959963984540054, 1e9) == pytest.approx(0.05, rel=1e-6)
    with pytest.raises(rm.InvalidArgument):
        rm.t_two_sided_p(1.0, 0.0)


def test_compare_uses_independent_seeds(model):
    a, b = rm.ThresholdPolicy(3), rm.ThresholdPolicy(5)
    r = rm.compare(model, a, b, 2000, seed=40)
    ea = rm.evaluate(model, a, 2000, seed=40)
    eb = rm.evaluate(model, b, 2000, seed=41)
    assert r.a.mean == ea.mean and r.b.mean == eb.mean
    ref = rm.ttest(ea, eb)
    assert r.t == pytest.approx(ref.t, rel=1e-12) and r.p_value == pytest.approx(ref.p_value, rel=1e-9)
    rw = rm.compare(model, a, b, 2000, seed=40, welch=True)
    assert rw.df != r.df
    with pytest.raises(rm.InvalidArgument):
        rm.compare(model, a, b, 1)


def test_compare_with_a_failing_callback(model, abstraction):
    def fn(obs, state):
        raise ZeroDivisionError("cb")

    with pytest.raises(ZeroDivisionError):
        rm.compare(model, rm.ThresholdPolicy(3), rm.CallbackPolicy(abstraction, fn), 10, seed=1)


def test_first_episode_splits_an_evaluation(model):
    """Episodes (seed, k..n-1) of a call with first_episode=k are the tail of (seed, 0..n-1)."""
    p = rm.ThresholdPolicy(4)
    whole = rm.evaluate(model, p, 1500, seed=8)
    head = rm.evaluate(model, p, 600, seed=8)
    tail = rm.evaluate(model, p, 900, seed=8, first_episode=600, threads=2)
    assert np.array_equal(np.concatenate([head.returns, tail.returns]), whole.returns)
    with pytest.raises(rm.InvalidArgument, match="first_episode"):
        rm.evaluate(model, p, 10, first_episode=2**64 - 5)


def test_paired_compare_uses_common_random_numbers(model):
    a, b = rm.ThresholdPolicy(3), rm.ThresholdPolicy(5)
    r = rm.compare(model, a, b, 2000, seed=40, paired=True, confidence=0.9)
    ea = rm.evaluate(model, a, 2000, seed=40)
    eb = rm.evaluate(model, b, 2000, seed=40)
    assert r.a.mean == ea.mean and r.b.mean == eb.mean and r.df == 1999 and r.confidence == 0.9
    d = ea.returns - eb.returns
    assert r.t == pytest.approx(d.mean() / (d.std(ddof=1) / math.sqrt(len(d))), rel=1e-9)
    independent = rm.compare(model, a, b, 2000, seed=40)
    assert r.ci_high - r.ci_low < independent.ci_high - independent.ci_low
    with pytest.raises(rm.InvalidArgument, match="undefined"):
        rm.compare(model, a, a, 100, paired=True)
    with pytest.raises(ValueError):
        rm.compare(model, a, b, 100, welch=True, paired=True)
