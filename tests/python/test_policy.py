"""Abstractions and policies: threshold, tabular, callback; save and load."""

import json
import warnings

import numpy as np
import pytest

import rover_mdp as rm


def test_abstraction_shape(model):
    a = rm.Abstraction(model)
    assert a.bins == (6, 1, 1, 1)
    assert a.n_states == len(a) == 60
    b = rm.Abstraction(model, time_bins=4, battery_bins=2, storage_bins=3, difficulty_bins=3)
    assert b.bins == (4, 2, 3, 3) and b.n_states == 4 * 2 * 3 * 3 * 10
    for bad in (dict(time_bins=0), dict(difficulty_bins=2), dict(time_bins=2000)):
        with pytest.raises(rm.InvalidArgument):
            rm.Abstraction(model, **bad)


def test_abstraction_index_follows_the_documented_formula(model):
    a = rm.Abstraction(model, time_bins=6)
    day = model.day_length
    for elapsed_bin in range(6):
        for importance in range(10):
            time_left = day - (elapsed_bin + 0.5) * day / 6
            obs = [time_left, model.battery_capacity, model.storage_capacity, 0, importance, 0, 0]
            assert a.index(obs) == elapsed_bin * 10 + importance
            assert a.index(dict(zip(rm.OBS_NAMES, obs))) == elapsed_bin * 10 + importance
    with pytest.raises(rm.InvalidArgument):
        a.index([day, 0, 0, 0, 10, 0, 0])  # importance out of its domain
    with pytest.raises(rm.InvalidArgument):
        a.index([day, 0, 0, 0])  # short


def test_abstraction_index_sim_equals_index_of_observation(model):
    a = rm.Abstraction(model)
    sim = rm.Simulator(model, 3)
    while not sim.done:
        assert a.index_sim(sim) == a.index(sim.observe_array())
        sim.decide(1)


def test_threshold_policy(model):
    p = rm.ThresholdPolicy(4)
    assert p.kind == "threshold" and p.threshold == 4 and p.thresholds() == [4] and p.n_states == 0
    sim = rm.Simulator(model, 2)
    while not sim.done:
        expected = rm.Choice.INVESTIGATE if sim.observe()["importance"] >= 4 else rm.Choice.LEAVE
        assert p.choose(sim) == expected
        sim.decide(expected)
    for bad in (-1, 11):
        with pytest.raises(rm.InvalidArgument):
            rm.ThresholdPolicy(bad)
    with pytest.raises(rm.InvalidArgument):
        p.abstraction


def test_tabular_policy_round_trip(abstraction):
    rng = np.random.default_rng(3)
    table = rng.integers(0, 2, size=abstraction.n_states)
    p = rm.TabularPolicy(abstraction, table)
    assert p.kind == "tabular" and p.n_states == abstraction.n_states
    assert np.array_equal(p.table, table) and p.table.dtype == np.int32
    a2 = p.abstraction
    assert a2.bins == abstraction.bins
    th = p.thresholds()
    assert len(th) == abstraction.bins[0]
    for t, row in enumerate(table.reshape(abstraction.bins[0], 10)):
        inv = np.flatnonzero(row)
        assert th[t] == (inv[0] if inv.size else 10)
    with pytest.raises(rm.InvalidArgument):
        rm.TabularPolicy(abstraction, table[:-1])
    with pytest.raises(rm.InvalidArgument):
        rm.TabularPolicy(abstraction, np.full(abstraction.n_states, 2))
    with pytest.raises(TypeError):
        rm.TabularPolicy(abstraction, np.zeros(abstraction.n_states))  # floats are refused
    rm.TabularPolicy(abstraction, [True, False] * (abstraction.n_states // 2))


def test_tabular_policy_choose_matches_table(model, abstraction):
    table = np.arange(abstraction.n_states) % 3 == 0
    p = rm.TabularPolicy(abstraction, table.astype(np.int32))
    sim = rm.Simulator(model, 5)
    while not sim.done:
        assert p.choose(sim) == int(table[abstraction.index_sim(sim)])
        sim.decide(p.choose(sim))


def test_callback_policy_receives_observation_and_state(model, abstraction):
    seen = []

    def fn(obs, state):
        seen.append((obs, state))
        return obs.importance >= 5

    p = rm.CallbackPolicy(abstraction, fn)
    assert p.kind == "callback" and p.fn is fn and p.n_states == abstraction.n_states
    sim = rm.Simulator(model, 4)
    c = p.choose(sim)
    obs, state = seen[-1]
    assert isinstance(obs, rm.Observation) and tuple(obs) == tuple(sim.observe_array())
    assert state == abstraction.index_sim(sim)
    assert c == (obs.importance >= 5)


def test_callback_exception_is_reraised_unchanged(model, abstraction):
    class Boom(Exception):
        pass

    calls = []

    def fn(obs, state):
        calls.append(1)
        if len(calls) == 5:
            raise Boom("from the callback")
        return 1

    p = rm.CallbackPolicy(abstraction, fn)
    with pytest.raises(Boom, match="from the callback"):
        rm.evaluate(model, p, 100, seed=1)
    assert len(calls) == 5  # the evaluation stopped at the failure
    # The policy is still usable afterwards, and the error does not stick.
    calls.clear()
    calls.extend([0] * 10)
    res = rm.evaluate(model, p, 3, seed=1)
    assert res.episodes == 3
    with pytest.raises(Boom):
        calls.clear()
        calls.extend([0] * 4)  # the next call is the fifth
        sim = rm.Simulator(model, 1)
        p.choose(sim)


def test_callback_keyboard_interrupt_propagates(model, abstraction):
    def fn(obs, state):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        rm.evaluate(model, rm.CallbackPolicy(abstraction, fn), 10, seed=1)


@pytest.mark.parametrize("value", [2, -1, 2**40, None, "1", 1.0])
def test_callback_invalid_values(model, abstraction, value):
    p = rm.CallbackPolicy(abstraction, lambda obs, state: value)
    expected = TypeError if value is None or isinstance(value, (str, float)) else rm.CallbackError
    with pytest.raises(expected):
        rm.evaluate(model, p, 5, seed=1)


def test_callback_out_of_int_range_is_reported_as_returned(model, abstraction):
    p = rm.CallbackPolicy(abstraction, lambda obs, state: 2**40)
    with pytest.raises(rm.CallbackError, match="returned 1099511627776"):
        rm.evaluate(model, p, 5, seed=1)


def test_callback_policy_forces_one_thread(model, abstraction):
    import threading

    threads = set()

    def fn(obs, state):
        threads.add(threading.get_ident())
        return obs.importance >= 3

    res = rm.evaluate(model, rm.CallbackPolicy(abstraction, fn), 2000, seed=1, threads=8)
    assert threads == {threading.get_ident()}
    assert np.array_equal(res.returns, rm.evaluate(model, rm.ThresholdPolicy(3), 2000, seed=1, threads=8).returns)


def test_save_and_load(tmp_path, model, abstraction):
    rng = np.random.default_rng(8)
    tab = rm.TabularPolicy(abstraction, rng.integers(0, 2, abstraction.n_states))
    tab.save(tmp_path / "tab.json", model)
    loaded = rm.load_policy(tmp_path / "tab.json", model)
    assert isinstance(loaded, rm.TabularPolicy)
    assert np.array_equal(loaded.table, tab.table)
    assert loaded.abstraction.bins == abstraction.bins
    doc = json.loads((tmp_path / "tab.json").read_text())
    assert isinstance(doc, dict)

    rm.ThresholdPolicy(6).save(tmp_path / "th.json", model)
    th = rm.Policy.load(tmp_path / "th.json", model)
    assert isinstance(th, rm.ThresholdPolicy) and th.threshold == 6

    cb = rm.CallbackPolicy(abstraction, lambda o, s: 1)
    with pytest.raises(rm.InvalidArgument):
        cb.save(tmp_path / "cb.json", model)
    with pytest.raises(rm.RoverIOError):
        rm.load_policy(tmp_path / "missing.json", model)
    (tmp_path / "bad.json").write_text("{]")
    with pytest.raises(rm.ParseError):
        rm.load_policy(tmp_path / "bad.json", model)


def test_load_with_model_mismatch(tmp_path, model):
    rm.ThresholdPolicy(2).save(tmp_path / "p.json", model)
    other = rm.Model(wait_time=model.wait_time * 2)
    with pytest.raises(rm.MismatchError):
        rm.load_policy(tmp_path / "p.json", other)
    with pytest.warns(rm.ModelMismatchWarning) as record:
        p = rm.load_policy(tmp_path / "p.json", other, allow_model_mismatch=True)
    assert p.threshold == 2
    assert str(record[0].message)  # the library's message
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rm.load_policy(tmp_path / "p.json", model, allow_model_mismatch=True)  # same model: no warning


def test_policy_close(model):
    p = rm.ThresholdPolicy(3)
    p.close()
    p.close()
    with pytest.raises(rm.ClosedError):
        rm.evaluate(model, p, 10)
    with pytest.raises(rm.ClosedError):
        p.kind
