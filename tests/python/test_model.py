"""rover_mdp.Model: parameters as attributes and items, JSON, files, fingerprint, lifetime."""

import copy
import json
import math

import pytest

import rover_mdp as rm
from rover_mdp import _lib


def test_param_info_matches_the_library():
    info = rm.param_info()
    assert len(info) == _lib.lib.rover_model_param_count() > 0
    assert len({p.name for p in info}) == len(info)
    for p in info:
        assert p.min <= p.max
        assert isinstance(p.unit, str) and p.unit
        assert isinstance(p.is_integer, bool)
    assert rm.Model.names() == [p.name for p in info]


def test_defaults_lie_in_their_ranges(model):
    for p in rm.param_info():
        v = model[p.name]
        assert p.min <= v <= p.max, p.name
        if p.is_integer:
            assert v == int(v)


def test_attribute_and_item_access_agree(model):
    for name in model:
        assert getattr(model, name) == model[name] == model.get(name)
    assert len(model) == len(model.keys()) == len(rm.param_info())
    assert dict(model.items()) == {k: float(v) for k, v in model.to_dict().items()}
    assert "day_length" in model and "no_such_parameter" not in model


def test_setting_by_attribute_and_item(model):
    old = model.day_length
    model.day_length = old + 1.5
    assert model.day_length == old + 1.5
    model["day_length"] = old + 2
    assert model["day_length"] == old + 2
    model.set("day_length", old)
    assert model.day_length == old


def test_refused_value_keeps_the_old_one(model):
    old = model.battery_initial
    cap = model.battery_capacity
    with pytest.raises(rm.InvalidArgument) as info:
        model.battery_initial = cap * 2  # above the capacity
    assert "battery" in str(info.value)
    assert model.battery_initial == old
    for bad in (math.nan, math.inf):
        with pytest.raises(rm.InvalidArgument):
            model.day_length = bad
    integer = next(p for p in rm.param_info() if p.is_integer and p.max > p.min)
    with pytest.raises(rm.InvalidArgument):
        model[integer.name] = integer.min + 0.5


def test_unknown_names(model):
    with pytest.raises(AttributeError):
        model.day_lenght
    with pytest.raises(AttributeError):
        model.day_lenght = 3
    with pytest.raises(KeyError):
        model["day_lenght"]
    with pytest.raises(KeyError):
        model["day_lenght"] = 3
    with pytest.raises(rm.InvalidArgument):
        model.set("day_lenght", 3)
    assert model.get("day_lenght", "d") == "d"
    with pytest.raises(rm.ParseError):
        rm.Model({"day_lenght": 3})


def test_constructor_validates_all_values_together(model):
    cap = model.battery_capacity
    # Setting these one by one in this order would fail; together they are valid.
    m = rm.Model(battery_capacity=cap / 2, battery_initial=cap / 2)
    assert m.battery_capacity == cap / 2 and m.battery_initial == cap / 2
    with pytest.raises(rm.InvalidArgument):
        rm.Model(battery_initial=cap * 2)


def test_update_is_all_or_nothing(model):
    before = model.to_dict()
    cap = model.battery_capacity
    with pytest.raises(rm.InvalidArgument):
        model.update(day_length=before["day_length"] + 1, battery_initial=cap * 2)
    assert model.to_dict() == before
    model.update({"day_length": before["day_length"] + 1})
    assert model.day_length == before["day_length"] + 1
    with pytest.raises(KeyError):
        model.update(nope=1)


def test_json_round_trip_is_exact(model):
    model.day_length = 10.0 / 3.0  # not a short decimal
    text = model.to_json()
    doc = json.loads(text)
    assert doc["format"] == "rover-mdp/params" and doc["version"] == 1
    again = rm.Model.from_json(text)
    assert again == model
    assert again.fingerprint == model.fingerprint
    assert again.day_length == 10.0 / 3.0
    assert rm.Model.from_json(text.encode()) == model


def test_file_round_trip(tmp_path, model):
    model.wait_time = model.wait_time * 1.5
    path = tmp_path / "params.json"
    model.save(path)
    loaded = rm.Model.from_file(path)
    assert loaded == model and loaded.fingerprint == model.fingerprint
    loaded2 = rm.Model.from_file(str(path))
    assert loaded2 == model
    with pytest.raises(rm.RoverIOError):
        model.save(tmp_path / "no" / "such" / "dir" / "p.json")


def test_fingerprint_tracks_the_parameters(model):
    fp = model.fingerprint
    assert isinstance(fp, int) and 0 <= fp < 2**64
    assert rm.Model().fingerprint == fp
    model.day_length = model.day_length + 1
    assert model.fingerprint != fp


def test_copy_is_independent(model):
    c = model.copy()
    assert c == model
    c.day_length = model.day_length + 1
    assert c != model
    d = copy.deepcopy(model)
    assert d == model and d is not model
    assert copy.copy(model) == model


def test_objects_made_from_a_model_keep_their_snapshot(model):
    sim = rm.Simulator(model, 3)
    day = model.day_length
    model.day_length = day + 5
    assert sim.observe()["time"] == day
    model.close()
    sim.reset(3, 0)  # the simulator does not depend on the closed model
    assert sim.observe()["time"] == day


def test_close_twice_and_use_after_close():
    m = rm.Model()
    m.close()
    m.close()
    assert m.closed
    with pytest.raises(rm.ClosedError):
        m.day_length
    with pytest.raises(rm.ClosedError):
        m.to_json()
    with pytest.raises(rm.ClosedError):
        rm.Simulator(m, 0)
    assert "closed" in repr(m)


def test_context_manager():
    with rm.Model() as m:
        assert m.day_length > 0
    assert m.closed
