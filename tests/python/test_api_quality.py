"""Every public member of rover_mdp has a docstring and complete type
annotations (mypy checks the annotations themselves: the CTest test
python-mypy). Public: the names in rover_mdp.__all__ and, for classes,
every attribute defined in the class whose name does not start with "_"."""

import enum
import inspect

import pytest

import rover_mdp as rm

# Members that come from a base class we do not write (NamedTuple's and
# Enum's generated members, dataclass fields).
_SKIP_TYPES = (enum.Enum,)


def _public_members():
    for name in rm.__all__:
        obj = getattr(rm, name)
        yield name, obj
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            fields = set(getattr(obj, "__dataclass_fields__", {})) | set(getattr(obj, "_fields", ()))
            for attr, value in vars(obj).items():
                if attr.startswith("_") or attr in fields or isinstance(value, _SKIP_TYPES):
                    continue
                if attr in ("metadata",):  # the gymnasium class attribute (a dict)
                    continue
                yield f"{name}.{attr}", value


def _callables():
    for qual, obj in _public_members():
        if isinstance(obj, property):
            yield qual, obj.fget
        elif isinstance(obj, (staticmethod, classmethod)):
            yield qual, obj.__func__
        elif inspect.isfunction(obj):
            yield qual, obj
        elif inspect.isclass(obj) and "__init__" in vars(obj):
            yield qual + ".__init__", vars(obj)["__init__"]


def test_every_public_member_has_a_docstring():
    missing = []
    for qual, obj in _public_members():
        if isinstance(obj, (int, str, tuple, bool)) or obj is None:
            continue  # constants: documented in the module and docs/python.md
        doc = obj.__doc__ if not isinstance(obj, (staticmethod, classmethod)) else obj.__func__.__doc__
        if not (doc and doc.strip()):
            missing.append(qual)
    assert not missing, f"{len(missing)} public members lack a docstring: {missing}"


def test_the_enumeration_sees_what_it_should():
    names = {q for q, _ in _public_members()}
    for expected in ("Learner.alpha", "Model.items", "ThresholdPolicy.threshold", "Simulator.save_state", "RoverEnv.step"):
        assert expected in names


def test_every_public_callable_is_fully_annotated():
    missing = []
    for qual, fn in _callables():
        if fn.__module__ is None or not fn.__module__.startswith("rover_mdp"):
            continue
        sig = inspect.signature(fn)
        for p in sig.parameters.values():
            if p.name in ("self", "cls"):
                continue
            if p.annotation is inspect.Parameter.empty:
                missing.append(f"{qual}({p.name})")
        if sig.return_annotation is inspect.Signature.empty:
            missing.append(f"{qual} -> ?")
    assert not missing, f"unannotated: {missing}"


def test_py_typed_is_shipped():
    import os

    assert os.path.exists(os.path.join(os.path.dirname(rm.__file__), "py.typed"))


@pytest.mark.parametrize("name", rm.__all__)
def test_all_names_are_importable(name):
    assert hasattr(rm, name)
