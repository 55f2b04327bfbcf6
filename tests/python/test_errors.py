"""Every status code maps to its exception class, carrying the library's message."""

import pytest

import rover_mdp as rm
from rover_mdp import _lib, errors

STATUSES = {
    -1: rm.InvalidArgument,
    -2: rm.ParseError,
    -3: rm.RoverIOError,
    -4: rm.RoverMemoryError,
    -5: rm.MismatchError,
    -6: rm.StateError,
    -7: rm.CancelledError,
    -8: rm.CallbackError,
    -9: rm.LimitError,
    -100: rm.InternalError,
}


@pytest.mark.parametrize("status,cls", sorted(STATUSES.items()))
def test_mapping_table(status, cls):
    assert errors.error_class(status) is cls
    assert issubclass(cls, rm.RoverError)
    # The exception raised for a status carries the current library message.
    _lib.lib.rover_check_version(999, 0)  # leaves a known message
    message = _lib.last_error()
    with pytest.raises(cls) as info:
        _lib.fail(status)
    assert info.value.status == status
    assert info.value.status_name == _lib.lib.rover_status_name(status).decode()
    assert str(info.value) == message == info.value.message


def test_unknown_status_is_the_base_class():
    assert errors.error_class(-55) is rm.RoverError
    with pytest.raises(rm.RoverError) as info:
        _lib.fail(-55)
    assert type(info.value) is rm.RoverError
    assert info.value.status_name == "ROVER_E_UNKNOWN"


def test_python_base_classes():
    assert issubclass(rm.InvalidArgument, ValueError)
    assert issubclass(rm.ParseError, ValueError)
    assert issubclass(rm.RoverIOError, OSError)
    assert issubclass(rm.RoverMemoryError, MemoryError)
    assert rm.Cancelled is rm.CancelledError
    assert issubclass(rm.ClosedError, ValueError)


def test_invalid_argument(model):
    with pytest.raises(rm.InvalidArgument) as info:
        model.day_length = -1
    assert info.value.status == -1
    assert "day_length" in str(info.value) and "rover_model_set" in str(info.value)


def test_parse_error():
    with pytest.raises(rm.ParseError) as info:
        rm.Model.from_json("{ not json")
    assert info.value.status == -2 and str(info.value)


def test_io_error(tmp_path):
    missing = tmp_path / "missing.json"
    with pytest.raises(rm.RoverIOError) as info:
        rm.Model.from_file(missing)
    assert isinstance(info.value, OSError)
    assert str(missing) in str(info.value)


def test_mismatch_error(tmp_path, model):
    path = tmp_path / "p.json"
    rm.ThresholdPolicy(3).save(path, model)
    other = rm.Model(day_length=model.day_length + 1)
    with pytest.raises(rm.MismatchError) as info:
        rm.load_policy(path, other)
    assert info.value.status == -5 and str(info.value)


def test_state_error(model):
    sim = rm.Simulator(model, 1)
    while not sim.done:
        sim.step(rm.Action.WAIT)
    with pytest.raises(rm.StateError) as info:
        sim.step(rm.Action.WAIT)
    assert "over" in str(info.value)


def test_cancelled_error(model):
    learner = rm.Learner(model, seed=1)
    with pytest.raises(rm.Cancelled) as info:
        learner.run(1000, progress=lambda p: True, every=100)
    assert info.value.status == -7 and "100" in str(info.value)


def test_callback_error(model, abstraction):
    policy = rm.CallbackPolicy(abstraction, lambda obs, s: 7)
    with pytest.raises(rm.CallbackError) as info:
        rm.evaluate(model, policy, 10, seed=1)
    assert "7" in str(info.value)


def test_limit_error(model):
    with pytest.raises(rm.LimitError) as info:
        rm.Abstraction(model, 1024, 1024, 1, 1)
    assert info.value.status == -9 and str(info.value)


def test_error_pickles():
    import pickle

    e = rm.ParseError(-2, "bad thing")
    e2 = pickle.loads(pickle.dumps(e))
    assert type(e2) is rm.ParseError and e2.status == -2 and str(e2) == "bad thing"
