"""No memory growth across 10,000 create/destroy cycles of every handle type."""

import gc

import numpy as np

import rover_mdp as rm
from conftest import rss_bytes

CYCLES = 10_000
BOUND = 8 * 1024 * 1024  # generous: a leak of 1 KiB per cycle would be 10 MB


def _growth(make):
    for _ in range(500):  # warm up allocator pools
        make()
    gc.collect()
    before = rss_bytes()
    for _ in range(CYCLES):
        make()
    gc.collect()
    return rss_bytes() - before


def _model_cycle():
    m = rm.Model()
    m.day_length = m.day_length
    m.to_json()
    m.close()


def _everything_cycle(model, abstraction, table):
    sim = rm.Simulator(model, 1)
    sim.decide(1)
    sim.close()
    ab = rm.Abstraction(model)
    ab.close()
    rm.ThresholdPolicy(3).close()
    rm.TabularPolicy(abstraction, table).close()
    cb = rm.CallbackPolicy(abstraction, lambda o, s: 1)
    cb.close()
    lr = rm.Learner(model, abstraction, seed=1)
    lr.run(1)
    lr.policy().close()
    lr.close()


def test_model_cycles():
    assert _growth(_model_cycle) < BOUND


def test_handle_cycles(model, abstraction):
    table = np.ones(abstraction.n_states, dtype=np.int32)
    assert _growth(lambda: _everything_cycle(model, abstraction, table)) < BOUND


def test_cycles_released_by_garbage_collection(model):
    def make():
        rm.Simulator(model, 1)  # dropped without close(): __del__ releases it
        rm.ThresholdPolicy(2)

    assert _growth(make) < BOUND


def test_env_cycles(model):
    def make():
        e = rm.RoverEnv(model)
        e.reset(seed=1)
        e.step(0)
        e.close()
        v = rm.RoverVectorEnv(4, model)
        v.reset(seed=1)
        v.close()

    assert _growth(make) < BOUND


def test_a_real_leak_would_be_detected():
    """The measurement can fail: keeping 10,000 simulators alive grows RSS past the bound."""
    kept = []
    model = rm.Model()
    growth = _growth(lambda: kept.append((rm.Simulator(model, 1), bytearray(1024))))
    assert growth > BOUND
    for s, _ in kept:
        s.close()
