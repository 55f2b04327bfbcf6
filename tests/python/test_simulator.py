"""rover_mdp.Simulator: seeding, actions, observations."""

import numpy as np
import pytest

import rover_mdp as rm


def run_random(sim, rng, limit=100000):
    trace = []
    while not sim.done:
        a = int(rng.integers(4))
        r, d = sim.step(a)
        trace.append((a, r, d, tuple(sim.observe_array())))
        assert len(trace) < limit
    return trace


def test_start_state(model):
    sim = rm.Simulator(model, 1)
    o = sim.observe()
    assert o["time"] == model.day_length
    assert o["battery"] == model.battery_initial
    assert o["storage"] == model.storage_capacity
    assert o["importance"] == model.start_importance
    assert o["difficulty"] == model.start_difficulty
    assert o["pictures"] == 0 and o["spectrometer"] == 0
    assert not sim.done and sim.total_reward == 0.0 and sim.step_count == 0
    assert list(sim.observe_array()) == [o[k] for k in rm.OBS_NAMES]
    assert sim.observe(as_array=True).dtype == np.float64


def test_same_seed_and_episode_same_stream(model):
    a, b = rm.Simulator(model, 11), rm.Simulator(model, 99)
    b.reset(11, 0)
    assert run_random(a, np.random.default_rng(1)) == run_random(b, np.random.default_rng(1))
    a.reset(11, 5)
    b.reset(11, 5)
    assert run_random(a, np.random.default_rng(2)) == run_random(b, np.random.default_rng(2))


def test_other_seed_other_stream(model):
    a, b = rm.Simulator(model, 1), rm.Simulator(model, 2)
    actions = [rm.Action.LEAVE] * 30
    ta = [a.step(x) + (tuple(a.observe_array()),) for x in actions if not a.done]
    tb = [b.step(x) + (tuple(b.observe_array()),) for x in actions if not b.done]
    assert ta != tb


def test_reset_next_is_the_next_episode(model):
    a, b = rm.Simulator(model, 4), rm.Simulator(model, 0)
    a.reset(4, 7)
    a.reset_next()
    assert (a.seed, a.episode) == (4, 8)
    b.reset(4, 8)
    assert run_random(a, np.random.default_rng(3)) == run_random(b, np.random.default_rng(3))


def test_reset_default_seed_and_validation(model):
    sim = rm.Simulator(model, 21)
    sim.reset(episode=2)
    assert (sim.seed, sim.episode) == (21, 2)
    for bad in (-1, 2**64):
        with pytest.raises(ValueError):
            sim.reset(bad)
    with pytest.raises(TypeError):
        sim.reset(1.5)
    sim.reset(2**64 - 1, 2**64 - 1)  # the full range is accepted


def test_total_reward_and_step_count(model):
    sim = rm.Simulator(model, 8)
    total, steps = 0.0, 0
    rng = np.random.default_rng(4)
    while not sim.done:
        r, d = sim.step(int(rng.integers(4)))
        total += r
        steps += 1
    assert sim.total_reward == pytest.approx(total, rel=0, abs=1e-9)
    assert sim.step_count == steps
    with pytest.raises(rm.StateError):
        sim.step(0)
    with pytest.raises(rm.StateError):
        sim.decide(0)
    with pytest.raises(rm.StateError):
        sim.investigate()
    sim.reset_next()
    assert not sim.done and sim.step_count == 0 and sim.total_reward == 0.0


def test_invalid_action_and_choice(model):
    sim = rm.Simulator(model, 1)
    with pytest.raises(rm.InvalidArgument):
        sim.step(4)
    with pytest.raises(rm.InvalidArgument):
        sim.step(-1)
    with pytest.raises(rm.InvalidArgument):
        sim.decide(2)
    for big in (2**32 + 1, -(2**32) + 1):  # would wrap to a valid C int
        with pytest.raises(rm.InvalidArgument):
            sim.step(big)
        with pytest.raises(rm.InvalidArgument):
            sim.decide(big)
    assert sim.step_count == 0


def test_investigate_reports_primitive_steps(model):
    sim = rm.Simulator(model, 3)
    before = sim.step_count
    r, done, steps = sim.investigate()
    assert steps == sim.step_count - before >= 1
    o = sim.observe()
    assert done or o["pictures"] == 2 or o["storage"] == 0


def test_decide_arrives_at_the_next_site_or_ends_the_day(model):
    sim = rm.Simulator(model, 6)
    n = 0
    while not sim.done:
        r, done = sim.decide(rm.Choice.LEAVE)
        o = sim.observe()
        if not done:
            assert o["pictures"] == 0 and o["spectrometer"] == 0
        n += 1
    assert n > 1


def test_observations_stay_in_their_bounds(model):
    sim = rm.Simulator(model, 12)
    rng = np.random.default_rng(5)
    hi = [model.day_length, model.battery_capacity, model.storage_capacity, 2, 9, 2, 1]
    for e in range(20):
        sim.reset(12, e)
        while not sim.done:
            sim.step(int(rng.integers(4)))
            o = sim.observe_array()
            assert all(0 <= v <= h for v, h in zip(o, hi)), o


def test_observe_into_buffer(model):
    sim = rm.Simulator(model, 1)
    out = np.full(9, -1.0)
    assert sim.observe_array(out) is out
    assert out[7] == -1.0 and out[0] == model.day_length
    with pytest.raises(ValueError):
        sim.observe_array(np.zeros(7, dtype=np.float32))
    with pytest.raises(ValueError):
        sim.observe_array(np.zeros(5))


def test_close_twice_and_use_after_close(model):
    sim = rm.Simulator(model, 1)
    sim.close()
    sim.close()
    for call in (lambda: sim.step(0), lambda: sim.decide(0), sim.investigate, sim.observe, lambda: sim.done, sim.reset_next):
        with pytest.raises(rm.ClosedError):
            call()
    with rm.Simulator(model, 2) as s:
        s.step(0)
    assert s.closed


def test_default_model():
    sim = rm.Simulator()
    assert sim.observe()["time"] == rm.Model().day_length
