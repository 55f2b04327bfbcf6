"""rover_mdp.Learner: settings, runs, progress and cancellation, Q, persistence."""

import math

import numpy as np
import pytest

import rover_mdp as rm


def test_paper_settings_by_default(model):
    lr = rm.Learner(model)
    assert lr.alpha == 0.01 and lr.epsilon == 0.3 and lr.initial_q == 0.0
    assert lr.settings == {"alpha": 0.01, "epsilon": 0.3, "initial_q": 0.0}
    assert lr.n_states == 60 and lr.episodes == 0
    assert lr.q.shape == (60, 2) and not lr.q.any()


def test_settings(model):
    lr = rm.Learner(model, alpha=0.05, epsilon=0.1, initial_q=3.0)
    assert (lr.alpha, lr.epsilon, lr.initial_q) == (0.05, 0.1, 3.0)
    assert np.all(lr.q == 3.0)
    lr.alpha = 0.2
    assert lr.get("alpha") == 0.2
    for name, bad in (("alpha", 0.0), ("alpha", 1.5), ("epsilon", -0.1), ("initial_q", math.inf)):
        with pytest.raises(rm.InvalidArgument):
            lr.set(name, bad)
    with pytest.raises(rm.InvalidArgument):
        lr.get("gamma")
    lr.run(100)
    lr.initial_q = 1.0  # resets Q and the count
    assert lr.episodes == 0 and np.all(lr.q == 1.0)


def test_split_runs_equal_one_run(model):
    a, b = rm.Learner(model, seed=5), rm.Learner(model, seed=5)
    a.run(3000)
    b.run(1000)
    b.run(2000)
    assert a.episodes == b.episodes == 3000
    assert np.array_equal(a.q, b.q) and np.array_equal(a.visits, b.visits)
    c = rm.Learner(model, seed=6)
    c.run(3000)
    assert not np.array_equal(a.q, c.q)


def test_visits_and_q_move(model):
    lr = rm.Learner(model, seed=1)
    lr.run(2000)
    v = lr.visits
    assert v.dtype == np.uint64 and v.shape == (60, 2) and v.sum() > 0
    assert np.all(v[lr.q != 0] > 0)  # only visited values moved from 0
    assert np.all(lr.q[v == 0] == 0)


def test_policy_is_greedy_with_ties_to_investigate(model):
    lr = rm.Learner(model, seed=2)
    lr.run(3000)
    q = lr.q
    pol = lr.policy()
    assert isinstance(pol, rm.TabularPolicy)
    expected = (q[:, rm.Choice.INVESTIGATE] >= q[:, rm.Choice.LEAVE]).astype(np.int32)
    assert np.array_equal(pol.table, expected)


def test_set_q(model):
    lr = rm.Learner(model)
    q = np.arange(120, dtype=float).reshape(60, 2)
    lr.q = q
    assert np.array_equal(lr.q, q)
    with pytest.raises(rm.InvalidArgument):
        lr.set_q(np.zeros(10))
    bad = q.copy()
    bad[3, 1] = np.nan
    with pytest.raises(rm.InvalidArgument):
        lr.set_q(bad)
    assert np.array_equal(lr.q, q)  # unchanged


def test_progress_reports(model):
    lr = rm.Learner(model, seed=3)
    seen = []
    reports = lr.run(1000, progress=seen.append, every=250)
    assert reports == seen
    assert [p.episodes_done for p in reports] == [250, 500, 750, 1000]
    assert all(p.episodes_total == 1000 and p.new_episodes == 250 for p in reports)
    assert all(math.isnan(p.eval_mean) for p in reports)
    assert all(p.mean_return > 0 for p in reports)
    # a second run counts on
    more = lr.run(500, every=200)
    assert [p.episodes_done for p in more] == [1200, 1400, 1500]
    assert [p.new_episodes for p in more] == [200, 200, 100]
    assert more[0].episodes_total == 1500


def test_progress_with_evaluation(model):
    lr = rm.Learner(model, seed=4)
    reports = lr.run(600, every=300, eval_episodes=200)
    assert len(reports) == 2
    ev = rm.evaluate(model, lr.policy(), 200, seed=4 + 1, threads=1)
    assert reports[-1].eval_mean == pytest.approx(ev.mean, rel=1e-12)


def test_progress_returning_true_cancels_with_q_intact(model):
    lr = rm.Learner(model, seed=7)
    ref = rm.Learner(model, seed=7)
    ref.run(300)
    with pytest.raises(rm.Cancelled) as info:
        lr.run(1000, progress=lambda p: p.episodes_done >= 300, every=100)
    assert info.value.status == -7
    assert lr.episodes == 300
    assert np.array_equal(lr.q, ref.q)
    lr.run(10)  # still usable, progress is unset
    assert lr.episodes == 310


def test_exception_in_progress_is_reraised(model):
    lr = rm.Learner(model, seed=8)

    def progress(p):
        if p.episodes_done == 200:
            raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        lr.run(1000, progress=progress, every=100)
    assert lr.episodes == 200


def test_tqdm_style_bar(model):
    class Bar:  # the parts of tqdm's interface that run() uses
        def __init__(self):
            self.n = 0
            self.postfix = None

        def update(self, n=1):
            self.n += n
            return True  # tqdm returns True when it redraws: it must not stop the run

        def set_postfix(self, ordered_dict=None, refresh=True, **kw):
            self.postfix = dict(ordered_dict or {}, **kw)

    bar = Bar()
    lr = rm.Learner(model, seed=9)
    lr.run(1000, progress=bar, every=100)
    assert bar.n == 1000 and lr.episodes == 1000
    assert "mean_return" in bar.postfix


def test_default_every(model):
    lr = rm.Learner(model, seed=1)
    reports = lr.run(1000, progress=lambda p: None)
    assert len(reports) == 100


def test_save_and_load(tmp_path, model):
    lr = rm.Learner(model, seed=10, alpha=0.02)
    lr.run(2000)
    path = tmp_path / "learner.json"
    lr.save(path)
    back = rm.Learner.load(path, model)
    assert back.episodes == 2000 and back.alpha == 0.02
    assert np.array_equal(back.q, lr.q) and np.array_equal(back.visits, lr.visits)
    # a learner file also loads as its greedy policy
    pol = rm.load_policy(path, model)
    assert np.array_equal(pol.table, lr.policy().table)
    other = rm.Model(wait_time=model.wait_time * 2)  # same ranges, other fingerprint
    with pytest.raises(rm.MismatchError):
        rm.Learner.load(path, other)
    with pytest.warns(rm.ModelMismatchWarning):
        back2 = rm.Learner.load(path, other, allow_model_mismatch=True)
    assert np.array_equal(back2.q, lr.q)
    # other ranges: the abstraction does not fit, even with the flag
    longer = rm.Model(day_length=model.day_length + 1)
    with pytest.raises(rm.MismatchError):
        rm.Learner.load(path, longer, allow_model_mismatch=True)


def test_learner_with_other_abstraction(model):
    ab = rm.Abstraction(model, time_bins=3, difficulty_bins=3)
    lr = rm.Learner(model, ab, seed=1)
    assert lr.n_states == 90 and lr.q.shape == (90, 2)
    other = rm.Model(day_length=model.day_length * 2)
    with pytest.raises(rm.MismatchError):
        rm.Learner(other, ab)


def test_seed_and_abstraction(tmp_path, model):
    assert rm.Learner(model).seed == 0
    big = rm.Learner(model, seed=2**64 - 1)
    assert big.seed == 2**64 - 1
    assert big.abstraction.bins == (6, 1, 1, 1) and big.abstraction.n_states == 60
    ab = rm.Abstraction(model, time_bins=3, difficulty_bins=3)
    lr = rm.Learner(model, ab, seed=7)
    lr.run(100)
    assert lr.seed == 7
    copy = lr.abstraction
    assert isinstance(copy, rm.Abstraction) and copy.bins == ab.bins == (3, 1, 1, 3)
    assert lr.abstraction is not copy  # a new copy on every access
    path = tmp_path / "learner.json"
    lr.save(path)
    back = rm.Learner.load(path, model)
    assert back.seed == 7 and back.abstraction.bins == (3, 1, 1, 3)
    # The copy belongs to the caller: it outlives the learner and can make another.
    lr.close()
    sim = rm.Simulator(model, 1)
    assert copy.index_sim(sim) == ab.index_sim(sim)
    again = rm.Learner(model, copy, seed=back.seed)
    again.run(100)
    assert np.array_equal(again.q, back.q)  # same model, abstraction and seed: the same learning
    with pytest.raises(rm.ClosedError):
        lr.seed
    with pytest.raises(rm.ClosedError):
        lr.abstraction


def test_learner_close(model):
    lr = rm.Learner(model)
    lr.close()
    lr.close()
    with pytest.raises(rm.ClosedError):
        lr.run(10)
    with pytest.raises(rm.ClosedError):
        lr.q


def test_learner_settings_go_through_the_options_struct(model):
    """Learner(..., alpha=, epsilon=, initial_q=) creates the learner with
    rover_learner_create_ext: the same Q as setting them one by one."""
    a = rm.Learner(model, seed=3, alpha=0.05, epsilon=0.2, initial_q=1.0)
    b = rm.Learner(model, seed=3)
    b.set("alpha", 0.05)
    b.set("epsilon", 0.2)
    b.set("initial_q", 1.0)
    a.run(500)
    b.run(500)
    assert np.array_equal(a.q, b.q)
    with pytest.raises(rm.InvalidArgument, match="alpha"):
        rm.Learner(model, alpha=0.0)
