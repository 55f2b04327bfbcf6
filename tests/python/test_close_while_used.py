"""Closing an object while another thread is inside a call that uses it
(docs/hardening.md, round two, defect 12): the call finishes with the object it started with,
new calls see it closed, and the handle is released when the call returns.
Without the hold this was a use-after-free (ASan: heap-use-after-free in
TabularPolicy::choose); scripts/sanitize.sh runs this file under ASan."""

import threading
import time

import pytest

import rover_mdp as rm


def _wait_until_in_call(obj, thread, timeout=30.0):
    """Spin until ``thread`` is inside a library call holding ``obj``."""
    deadline = time.monotonic() + timeout
    while obj._users == 0:
        assert thread.is_alive(), "the worker finished before the close could happen"
        assert time.monotonic() < deadline
        time.sleep(0.0005)


def _run_in_thread(fn):
    out = {}

    def work():
        try:
            out["value"] = fn()
        except BaseException as exc:  # noqa: B902 - reported by the test
            out["error"] = exc

    t = threading.Thread(target=work)
    t.start()
    return t, out


EPISODES = 400_000


def test_policy_closed_during_evaluate():
    model = rm.Model()
    abstraction = rm.Abstraction(model)
    table = [1 if i % 10 >= 4 else 0 for i in range(abstraction.n_states)]
    reference = rm.evaluate(model, rm.TabularPolicy(abstraction, table), EPISODES, seed=3, threads=1, returns=False)
    policy = rm.TabularPolicy(abstraction, table)
    t, out = _run_in_thread(lambda: rm.evaluate(model, policy, EPISODES, seed=3, threads=1, returns=False))
    _wait_until_in_call(policy, t)
    policy.close()
    assert policy.closed
    with pytest.raises(rm.ClosedError):
        policy.n_states
    assert policy._retired  # the handle waits for the evaluation
    t.join()
    assert "error" not in out, out.get("error")
    assert out["value"].mean == reference.mean and out["value"].sd == reference.sd
    assert policy._users == 0 and policy._retired is None  # released when the call returned


def test_model_and_abstraction_closed_during_calls():
    model = rm.Model()
    abstraction = rm.Abstraction(model)
    policy = rm.ThresholdPolicy(4)
    reference = rm.evaluate(model, policy, EPISODES, seed=5, threads=2, returns=False)
    t, out = _run_in_thread(lambda: rm.evaluate(model, policy, EPISODES, seed=5, threads=2, returns=False))
    _wait_until_in_call(model, t)
    model.close()
    policy.close()
    abstraction.close()
    t.join()
    assert "error" not in out, out.get("error")
    assert out["value"].mean == reference.mean
    for obj in (model, policy):
        assert obj.closed and obj._users == 0 and obj._retired is None


def test_learner_closed_during_run():
    learner = rm.Learner(seed=1)
    t, out = _run_in_thread(lambda: learner.run(300_000))
    _wait_until_in_call(learner, t)
    learner.close()
    t.join()
    assert "error" not in out, out.get("error")
    assert learner.closed and learner._retired is None


def test_update_while_another_thread_reads():
    """Model.update() swaps the handle: the old one lives until readers are done."""
    model = rm.Model()
    stop = threading.Event()
    errors = []

    def reader():
        while not stop.is_set():
            try:
                model.fingerprint
                model.to_json()
            except BaseException as exc:  # noqa: B902
                errors.append(exc)
                return

    threads = [threading.Thread(target=reader) for _ in range(2)]
    for th in threads:
        th.start()
    for i in range(200):
        model.update(day_length=10 + i % 5)
    stop.set()
    for th in threads:
        th.join()
    assert not errors
    assert model._users == 0 and not model._retired


def test_callback_policy_closing_itself_during_evaluate():
    """The same thread: the callback closes the policy that is calling it."""
    abstraction = rm.Abstraction()
    ref = rm.evaluate(None, rm.CallbackPolicy(abstraction, lambda obs, s: obs.importance >= 3), 300, seed=2)
    holder = {}

    def fn(obs, s):
        holder["policy"].close()
        return obs.importance >= 3

    holder["policy"] = policy = rm.CallbackPolicy(abstraction, fn)
    res = rm.evaluate(None, policy, 300, seed=2)
    assert policy.closed and policy._retired is None
    assert list(res.returns) == list(ref.returns)


def test_learner_closed_by_its_progress_callback():
    learner = rm.Learner(seed=3)
    reports = learner.run(2000, progress=lambda p: learner.close(), every=500)
    assert learner.closed and learner._retired is None
    assert len(reports) == 4
