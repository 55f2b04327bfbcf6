"""The model: a validated parameter set of the rover MDP (rover_model)."""

from __future__ import annotations

import json
import math
from ctypes import byref, c_char_p, c_double, c_int, c_size_t, c_uint64, create_string_buffer
import os
from typing import Any, Dict, Iterator, List, Mapping, NamedTuple, Optional, Tuple, Union

from . import _lib
from ._common import _Handle, _Hold, _new_handle
from ._lib import check, lib

__all__ = ["ParamInfo", "param_info", "Model"]

PathLike = Union[str, bytes, "os.PathLike[str]", "os.PathLike[bytes]"]


class ParamInfo(NamedTuple):
    """Description of one model parameter (rover_model_param_info)."""

    name: str
    """Parameter name, as in parameter files and Model attributes."""
    unit: str
    """Unit of the value ("" for a dimensionless one)."""
    min: float
    """Smallest accepted value."""
    max: float
    """Largest accepted value."""
    is_integer: bool
    """Whether only whole numbers are accepted."""


def _read_param_info() -> Tuple[ParamInfo, ...]:
    out = []
    name, unit = c_char_p(), c_char_p()
    lo, hi, integer = c_double(), c_double(), c_int()
    for i in range(lib.rover_model_param_count()):
        check(lib.rover_model_param_info(i, byref(name), byref(unit), byref(lo), byref(hi), byref(integer)))
        assert name.value is not None and unit.value is not None
        out.append(ParamInfo(name.value.decode(), unit.value.decode(), lo.value, hi.value, bool(integer.value)))
    return tuple(out)


_PARAM_INFO = _read_param_info()
_PARAM_NAMES = tuple(p.name for p in _PARAM_INFO)
_PARAM_BYTES = {p.name: p.name.encode() for p in _PARAM_INFO}
_INTEGER = {p.name: p.is_integer for p in _PARAM_INFO}


def param_info() -> Tuple[ParamInfo, ...]:
    """Every model parameter with its unit, range and integer flag, in library order."""
    return _PARAM_INFO


def _json_number(v: Any) -> Union[int, float]:
    if isinstance(v, bool):
        return int(v)
    if isinstance(v, int):
        return v
    f = float(v)
    if not math.isfinite(f):
        raise ValueError(f"parameter value {v!r} is not a finite number")
    if f == int(f) and abs(f) < 2**53 and not isinstance(v, float):
        return int(f)
    return f


class Model(_Handle):
    """A validated parameter set of the rover MDP (rover_model).

    Parameters are readable and settable as attributes (``model.day_length``)
    and through dict-like access (``model["day_length"]``); ``keys()``,
    ``items()``, ``to_dict()`` and ``len()`` work as for a dict. A refused
    value raises :class:`InvalidArgument` and leaves the model unchanged.
    Unknown names raise AttributeError (attributes) or KeyError (items).

    ``Model()`` has the library's defaults; ``Model({"day_length": 10})`` or
    ``Model(day_length=10)`` changes some of them, validated together.
    Models may be shared between threads; copy.deepcopy and pickle work
    (a pickle holds the parameters as JSON).
    """

    _destroy = lib.rover_model_destroy

    def __init__(self, params: Optional[Mapping[str, float]] = None, **kwargs: float) -> None:
        values = dict(params or {})
        values.update(kwargs)
        h = _new_handle()
        if values:
            text = json.dumps({k: _json_number(v) for k, v in values.items()}).encode()
            check(lib.rover_model_create_from_json(byref(h), text, len(text)))
        else:
            check(lib.rover_model_create(byref(h)))
        object.__setattr__(self, "_h", h)

    @classmethod
    def _adopt(cls, h: Any) -> "Model":
        self = cls.__new__(cls)
        object.__setattr__(self, "_h", h)
        return self

    @classmethod
    def from_file(cls, path: PathLike) -> "Model":
        """Load a JSON parameter file (ParseError, InvalidArgument, RoverIOError)."""
        h = _new_handle()
        check(lib.rover_model_create_from_file(byref(h), _lib.fspath(path)))
        return cls._adopt(h)

    @classmethod
    def from_json(cls, text: Union[str, bytes]) -> "Model":
        """Create a model from a JSON parameter document (str or bytes)."""
        data = text.encode() if isinstance(text, str) else bytes(text)
        h = _new_handle()
        check(lib.rover_model_create_from_json(byref(h), data, len(data)))
        return cls._adopt(h)

    def to_json(self) -> str:
        """The parameters as a JSON document that round-trips exactly."""
        with _Hold(self) as (h,):
            needed = c_size_t()
            check(lib.rover_model_to_json(h, None, 0, byref(needed)))
            buf = create_string_buffer(needed.value)
            check(lib.rover_model_to_json(h, buf, needed.value, byref(needed)))
        return buf.value.decode()

    def save(self, path: PathLike) -> None:
        """Write the parameters to a JSON file, atomically."""
        with _Hold(self) as (h,):
            check(lib.rover_model_save(h, _lib.fspath(path)))

    @property
    def fingerprint(self) -> int:
        """64-bit fingerprint of the parameter values (equal parameters, equal fingerprints)."""
        out = c_uint64()
        with _Hold(self) as (h,):
            check(lib.rover_model_fingerprint(h, byref(out)))
        return out.value

    def copy(self) -> "Model":
        """An independent copy."""
        new = _new_handle()
        with _Hold(self) as (h,):
            check(lib.rover_model_clone(byref(new), h))
        return Model._adopt(new)

    def __copy__(self) -> "Model":
        """An independent copy (a model is small: copy and deepcopy are the same)."""
        return self.copy()

    def __deepcopy__(self, memo: Dict[int, Any]) -> "Model":
        """An independent copy."""
        return self.copy()

    def __reduce__(self) -> Tuple[Any, ...]:
        """Pickle support: a model is rebuilt from its JSON parameters."""
        return (Model.from_json, (self.to_json(),))

    # -- parameters ---------------------------------------------------------
    def get(self, name: str, default: Any = None) -> Any:
        """Value of a parameter; ``default`` for an unknown name (as dict.get)."""
        if name not in _PARAM_BYTES:
            return default
        return self._get(name)

    def _get(self, name: str) -> float:
        out = c_double()
        with _Hold(self) as (h,):
            check(lib.rover_model_get(h, _PARAM_BYTES.get(name) or name.encode(), byref(out)))
        return out.value

    def set(self, name: str, value: float) -> None:
        """Set one parameter (the whole set is validated; InvalidArgument if refused)."""
        if not isinstance(name, str):
            raise TypeError("parameter names are strings")
        with _Hold(self) as (h,):
            check(lib.rover_model_set(h, name.encode(), float(value)))

    def update(self, params: Optional[Mapping[str, float]] = None, **kwargs: float) -> None:
        """Set several parameters at once, validated together (all or nothing)."""
        values: Dict[str, Any] = self.to_dict()
        new = dict(params or {})
        new.update(kwargs)
        for k in new:
            if k not in _PARAM_BYTES:
                raise KeyError(f"unknown parameter {k!r}")
        values.update(new)
        text = json.dumps({k: _json_number(v) for k, v in values.items()}).encode()
        h = _new_handle()
        check(lib.rover_model_create_from_json(byref(h), text, len(text)))
        old = self._handle()
        object.__setattr__(self, "_h", h)
        self._retire(old)

    @staticmethod
    def names() -> List[str]:
        """Parameter names in library order."""
        return list(_PARAM_NAMES)

    @staticmethod
    def param_info() -> List[ParamInfo]:
        """ParamInfo(name, unit, min, max, is_integer) of every parameter."""
        return list(_PARAM_INFO)

    def to_dict(self) -> Dict[str, Union[int, float]]:
        """All parameters as a dict (integer parameters as int)."""
        out: Dict[str, Union[int, float]] = {}
        for n in _PARAM_NAMES:
            v = self._get(n)
            out[n] = int(v) if _INTEGER[n] else v
        return out

    def keys(self) -> List[str]:
        """Parameter names in library order (as dict.keys)."""
        return list(_PARAM_NAMES)

    def values(self) -> List[float]:
        """Parameter values in library order (as dict.values)."""
        return [self._get(n) for n in _PARAM_NAMES]

    def items(self) -> List[Tuple[str, float]]:
        """(name, value) pairs in library order (as dict.items)."""
        return [(n, self._get(n)) for n in _PARAM_NAMES]

    def __iter__(self) -> Iterator[str]:
        """Iterate over the parameter names."""
        return iter(_PARAM_NAMES)

    def __len__(self) -> int:
        """Number of parameters."""
        return len(_PARAM_NAMES)

    def __contains__(self, name: object) -> bool:
        """Whether ``name`` is a parameter name."""
        return name in _PARAM_BYTES

    def __getitem__(self, name: str) -> float:
        """Value of a parameter (KeyError for an unknown name)."""
        if name not in _PARAM_BYTES:
            raise KeyError(name)
        return self._get(name)

    def __setitem__(self, name: str, value: float) -> None:
        """Set one parameter (KeyError for an unknown name)."""
        if name not in _PARAM_BYTES:
            raise KeyError(name)
        self.set(name, value)

    def __getattr__(self, name: str) -> float:
        """Value of a parameter read as an attribute. Only called when normal lookup fails."""
        if not name.startswith("_") and name in _PARAM_BYTES:
            return self._get(name)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute or parameter {name!r}")

    def __setattr__(self, name: str, value: Any) -> None:
        """Set a parameter written as an attribute; other public attributes are refused."""
        if name in _PARAM_BYTES:
            self.set(name, value)
        elif name.startswith("_"):
            object.__setattr__(self, name, value)
        else:
            raise AttributeError(f"{name!r} is not a parameter of the rover model (see Model.names())")

    def __dir__(self) -> List[str]:
        """Attributes including the parameter names."""
        return sorted(set(super().__dir__()) | set(_PARAM_NAMES))

    def __eq__(self, other: object) -> bool:
        """Equal parameters."""
        if not isinstance(other, Model):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        """Shows the fingerprint."""
        if self._h is None:
            return "<rover_mdp.Model (closed)>"
        return f"<rover_mdp.Model fingerprint=0x{self.fingerprint:016x}>"


def _model_or_default(model: Optional[Model]) -> Tuple[Model, Optional[Model]]:
    """(model, temporary) where temporary must be closed by the caller."""
    if model is None:
        m = Model()
        return m, m
    if not isinstance(model, Model):
        raise TypeError(f"expected a rover_mdp.Model, got {type(model).__name__}")
    return model, None
