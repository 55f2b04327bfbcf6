"""Pythonic classes over the rover-mdp C handles.

Lifetime: every class owns one library handle. ``close()`` releases it at
once (calling it twice is harmless), ``with`` blocks close on exit and
``__del__`` is the fallback. Using a closed object raises
:class:`rover_mdp.ClosedError`. Objects copy what they need from the objects
they are made from (a simulator copies the model's parameters, a policy its
abstraction), so closing a model never invalidates a simulator.

Threads: the library releases the GIL for every call (ctypes does). A model,
abstraction, threshold or tabular policy may be shared between threads; a
simulator or learner must be used by one thread at a time. Callback
policies are always evaluated with one thread.
"""

from __future__ import annotations

import array
import json
import math
import operator
import os
import warnings
from collections import namedtuple
from ctypes import (
    byref,
    c_char_p,
    c_double,
    c_int,
    c_int32,
    c_size_t,
    c_uint32,
    c_uint64,
    c_void_p,
    create_string_buffer,
    pointer,
)
from dataclasses import dataclass
from enum import IntEnum

from . import _lib
from ._lib import check, fail, lib
from ._lib import hot as _hot
from .errors import ClosedError, InvalidArgument, ModelMismatchWarning

if os.environ.get("ROVER_MDP_NO_NUMPY"):
    np = None
else:
    try:
        import numpy as np
    except ImportError:  # pragma: no cover - exercised with ROVER_MDP_NO_NUMPY=1
        np = None

HAVE_NUMPY = np is not None

__all__ = [
    "Action",
    "Choice",
    "Difficulty",
    "Observation",
    "OBS_NAMES",
    "ParamInfo",
    "param_info",
    "Model",
    "Simulator",
    "Abstraction",
    "Policy",
    "ThresholdPolicy",
    "TabularPolicy",
    "CallbackPolicy",
    "load_policy",
    "Summary",
    "EvaluationResult",
    "TTestResult",
    "evaluate",
    "summarize",
    "ttest",
    "compare",
    "t_two_sided_p",
    "Progress",
    "Learner",
    "HAVE_NUMPY",
]


class Action(IntEnum):
    """Primitive actions (rover_action)."""

    LEAVE = 0
    PICTURE = 1
    SPECTROMETER = 2
    WAIT = 3


class Choice(IntEnum):
    """Choices of the two-action view (rover_choice)."""

    LEAVE = 0
    INVESTIGATE = 1


class Difficulty(IntEnum):
    """Site difficulty (rover_difficulty)."""

    EASY = 0
    MEDIUM = 1
    HARD = 2


#: Names of the observation values, in the ROVER_OBS_* order.
OBS_NAMES = ("time", "battery", "storage", "difficulty", "importance", "pictures", "spectrometer")

#: The full state as passed to a CallbackPolicy function (a tuple, indexable
#: in the ROVER_OBS_* order or by name).
Observation = namedtuple("Observation", OBS_NAMES)

#: Description of one model parameter (rover_model_param_info).
ParamInfo = namedtuple("ParamInfo", "name unit min max is_integer")

_U64 = 1 << 64
_INT_MIN, _INT_MAX = -(1 << 31), (1 << 31) - 1


def _u64(value, what="seed") -> int:
    v = operator.index(value)
    if not 0 <= v < _U64:
        raise ValueError(f"{what} = {v} is outside [0, 2**64 - 1]")
    return v


def _u32(value, what) -> int:
    v = operator.index(value)
    if not 0 <= v < (1 << 32):
        raise ValueError(f"{what} = {v} is outside [0, 2**32 - 1]")
    return v


def _read_param_info():
    out = []
    name, unit = c_char_p(), c_char_p()
    lo, hi, integer = c_double(), c_double(), c_int()
    for i in range(lib.rover_model_param_count()):
        check(lib.rover_model_param_info(i, byref(name), byref(unit), byref(lo), byref(hi), byref(integer)))
        out.append(ParamInfo(name.value.decode(), unit.value.decode(), lo.value, hi.value, bool(integer.value)))
    return tuple(out)


_PARAM_INFO = _read_param_info()
_PARAM_NAMES = tuple(p.name for p in _PARAM_INFO)
_PARAM_BYTES = {p.name: p.name.encode() for p in _PARAM_INFO}


def param_info():
    """Every model parameter with its unit, range and integer flag, in library order."""
    return _PARAM_INFO


# --------------------------------------------------------------------------- arrays


def _double_array(n):
    """A zeroed float64 buffer of n values and a pointer to it."""
    if np is not None:
        a = np.zeros(n, dtype=np.float64)
        return a, a.ctypes.data_as(_lib.P_D)
    a = array.array("d", bytes(8 * n))
    return a, (c_double * n).from_buffer(a) if n else None


def _typed_array(n, np_dtype, code, ctype, ptr_type):
    if np is not None:
        a = np.zeros(n, dtype=np_dtype)
        return a, a.ctypes.data_as(ptr_type)
    a = array.array(code, bytes(array.array(code).itemsize * n))
    return a, (ctype * n).from_buffer(a) if n else None


def _doubles_in(values, what):
    """values as a contiguous float64 buffer: (keepalive, pointer, length)."""
    if np is not None:
        a = np.ascontiguousarray(values, dtype=np.float64)
        if a.ndim != 1:
            a = a.reshape(-1)
        return a, a.ctypes.data_as(_lib.P_D), a.size
    seq = [float(v) for v in values]
    buf = (c_double * len(seq))(*seq)
    return buf, buf, len(seq)


def _as_list_2d(flat, cols):
    return [list(flat[i : i + cols]) for i in range(0, len(flat), cols)]


# --------------------------------------------------------------------------- handles


class _Handle:
    """Owner of one library handle (a c_void_p); None once closed."""

    _destroy = None  # the rover_*_destroy function
    _h = None

    def _handle(self):
        h = self._h
        if h is None:
            raise ClosedError(None, f"this {type(self).__name__} is closed")
        return h

    def close(self) -> None:
        """Release the library handle now. Safe to call more than once."""
        h = self._h
        if h is not None:
            object.__setattr__(self, "_h", None)
            type(self)._destroy(h)

    @property
    def closed(self) -> bool:
        """True once close() has been called."""
        return self._h is None

    def __enter__(self):
        self._handle()
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:  # pragma: no cover - interpreter shutdown
            pass

    def _closed_check_after_error(self, status):
        """Raise ClosedError when a hot-path call failed because the object is closed."""
        if self._h is None:
            raise ClosedError(None, f"this {type(self).__name__} is closed")
        fail(status)


def _new_handle():
    return c_void_p()


# --------------------------------------------------------------------------- Model


class Model(_Handle):
    """A validated parameter set of the rover MDP (rover_model).

    Parameters are readable and settable as attributes (``model.day_length``)
    and through dict-like access (``model["day_length"]``); ``keys()``,
    ``items()``, ``to_dict()`` and ``len()`` work as for a dict. A refused
    value raises :class:`InvalidArgument` and leaves the model unchanged.
    Unknown names raise AttributeError (attributes) or KeyError (items).

    ``Model()`` has the library's defaults; ``Model({"day_length": 10})`` or
    ``Model(day_length=10)`` changes some of them, validated together.
    """

    _destroy = lib.rover_model_destroy

    def __init__(self, params=None, **kwargs):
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
    def _adopt(cls, h):
        self = cls.__new__(cls)
        object.__setattr__(self, "_h", h)
        return self

    @classmethod
    def from_file(cls, path):
        """Load a JSON parameter file (ParseError, InvalidArgument, RoverIOError)."""
        h = _new_handle()
        check(lib.rover_model_create_from_file(byref(h), _lib.fspath(path)))
        return cls._adopt(h)

    @classmethod
    def from_json(cls, text):
        """Create a model from a JSON parameter document (str or bytes)."""
        data = text.encode() if isinstance(text, str) else bytes(text)
        h = _new_handle()
        check(lib.rover_model_create_from_json(byref(h), data, len(data)))
        return cls._adopt(h)

    def to_json(self) -> str:
        """The parameters as a JSON document that round-trips exactly."""
        h = self._handle()
        needed = c_size_t()
        check(lib.rover_model_to_json(h, None, 0, byref(needed)))
        buf = create_string_buffer(needed.value)
        check(lib.rover_model_to_json(h, buf, needed.value, byref(needed)))
        return buf.value.decode()

    def save(self, path) -> None:
        """Write the parameters to a JSON file, atomically."""
        check(lib.rover_model_save(self._handle(), _lib.fspath(path)))

    @property
    def fingerprint(self) -> int:
        """64-bit fingerprint of the parameter values (equal parameters, equal fingerprints)."""
        out = c_uint64()
        check(lib.rover_model_fingerprint(self._handle(), byref(out)))
        return out.value

    def copy(self) -> "Model":
        """An independent copy."""
        h = _new_handle()
        check(lib.rover_model_clone(byref(h), self._handle()))
        return Model._adopt(h)

    __copy__ = copy

    def __deepcopy__(self, memo):
        return self.copy()

    # -- parameters ---------------------------------------------------------
    def get(self, name: str, default=None):
        """Value of a parameter; ``default`` for an unknown name (as dict.get)."""
        if name not in _PARAM_BYTES:
            return default
        return self._get(name)

    def _get(self, name):
        out = c_double()
        check(lib.rover_model_get(self._handle(), _PARAM_BYTES.get(name) or name.encode(), byref(out)))
        v = out.value
        return v

    def set(self, name: str, value) -> None:
        """Set one parameter (the whole set is validated; InvalidArgument if refused)."""
        if not isinstance(name, str):
            raise TypeError("parameter names are strings")
        check(lib.rover_model_set(self._handle(), name.encode(), float(value)))

    def update(self, params=None, **kwargs) -> None:
        """Set several parameters at once, validated together (all or nothing)."""
        values = self.to_dict()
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
        lib.rover_model_destroy(old)

    @staticmethod
    def names():
        """Parameter names in library order."""
        return list(_PARAM_NAMES)

    @staticmethod
    def param_info():
        """ParamInfo(name, unit, min, max, is_integer) of every parameter."""
        return list(_PARAM_INFO)

    def to_dict(self) -> dict:
        """All parameters as a dict (integer parameters as int)."""
        info = {p.name: p for p in _PARAM_INFO}
        out = {}
        for n in _PARAM_NAMES:
            v = self._get(n)
            out[n] = int(v) if info[n].is_integer else v
        return out

    def keys(self):
        return list(_PARAM_NAMES)

    def values(self):
        return [self._get(n) for n in _PARAM_NAMES]

    def items(self):
        return [(n, self._get(n)) for n in _PARAM_NAMES]

    def __iter__(self):
        return iter(_PARAM_NAMES)

    def __len__(self):
        return len(_PARAM_NAMES)

    def __contains__(self, name):
        return name in _PARAM_BYTES

    def __getitem__(self, name):
        if name not in _PARAM_BYTES:
            raise KeyError(name)
        return self._get(name)

    def __setitem__(self, name, value):
        if name not in _PARAM_BYTES:
            raise KeyError(name)
        self.set(name, value)

    def __getattr__(self, name):
        # Only called when normal lookup fails.
        if not name.startswith("_") and name in _PARAM_BYTES:
            return self._get(name)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute or parameter {name!r}")

    def __setattr__(self, name, value):
        if name in _PARAM_BYTES:
            self.set(name, value)
        elif name.startswith("_"):
            object.__setattr__(self, name, value)
        else:
            raise AttributeError(f"{name!r} is not a parameter of the rover model (see Model.names())")

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(_PARAM_NAMES))

    def __eq__(self, other):
        if not isinstance(other, Model):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    __hash__ = None

    def __repr__(self):
        if self._h is None:
            return "<rover_mdp.Model (closed)>"
        return f"<rover_mdp.Model fingerprint=0x{self.fingerprint:016x}>"


def _json_number(v):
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


def _model_or_default(model):
    """(model, temporary) where temporary must be closed by the caller."""
    if model is None:
        m = Model()
        return m, m
    if not isinstance(model, Model):
        raise TypeError(f"expected a rover_mdp.Model, got {type(model).__name__}")
    return model, None


# --------------------------------------------------------------------------- Simulator


class Simulator(_Handle):
    """One rover day at a time (rover_sim).

    ``Simulator(model, seed)`` starts at episode 0 of ``seed``; episode ``e``
    of seed ``s`` always draws the same random numbers. The simulator copies
    the model's parameters.
    """

    _destroy = lib.rover_sim_destroy

    def __init__(self, model=None, seed=0):
        m, tmp = _model_or_default(model)
        try:
            seed = _u64(seed)
            h = _new_handle()
            check(lib.rover_sim_create(byref(h), m._handle(), seed))
        finally:
            if tmp is not None:
                tmp.close()
        self._h = h
        self._seed = seed
        self._episode = 0
        self._reward = c_double()
        self._done = c_int()
        self._steps = c_uint32()
        self._reward_p = pointer(self._reward)
        self._done_p = pointer(self._done)
        self._obs_buf = (c_double * _lib.OBS_SIZE)()

    @property
    def seed(self) -> int:
        """Seed of the current episode."""
        return self._seed

    @property
    def episode(self) -> int:
        """Index of the current episode within its seed."""
        return self._episode

    def reset(self, seed=None, episode=0) -> None:
        """Start episode ``episode`` of ``seed`` (default: the current seed)."""
        seed = self._seed if seed is None else _u64(seed)
        episode = _u64(episode, "episode")
        check(lib.rover_sim_reset(self._handle(), seed, episode))
        self._seed, self._episode = seed, episode

    def reset_next(self) -> None:
        """Start the next episode of the current seed."""
        check(lib.rover_sim_reset_next(self._handle()))
        self._episode += 1

    def step(self, action):
        """Apply a primitive action; returns (reward, done)."""
        if not _INT_MIN <= action <= _INT_MAX:  # ctypes would truncate it to a C int
            raise InvalidArgument(None, f"action = {action} is not a rover_action (0 leave, 1 picture, 2 spectrometer, 3 wait)")
        rc = _hot.rover_sim_step(self._h, action, self._reward_p, self._done_p)
        if rc:
            self._closed_check_after_error(rc)
        return self._reward.value, bool(self._done.value)

    def investigate(self):
        """Run the investigate macro; returns (reward, done, primitive steps)."""
        rc = lib.rover_sim_investigate(self._h, self._reward_p, self._done_p, byref(self._steps))
        if rc:
            self._closed_check_after_error(rc)
        return self._reward.value, bool(self._done.value), self._steps.value

    def decide(self, choice):
        """Take one decision of the two-action view; returns (reward, done)."""
        if not _INT_MIN <= choice <= _INT_MAX:
            raise InvalidArgument(None, f"choice = {choice} is not a rover_choice (0 leave, 1 investigate)")
        rc = _hot.rover_sim_decide(self._h, choice, self._reward_p, self._done_p)
        if rc:
            self._closed_check_after_error(rc)
        return self._reward.value, bool(self._done.value)

    def observe(self, as_array=False):
        """The full state: a dict keyed by OBS_NAMES, or with ``as_array=True``
        a float64 array in the ROVER_OBS_* order (NumPy array when NumPy is
        available, else array.array)."""
        if as_array:
            return self.observe_array()
        buf = self._obs_buf
        rc = lib.rover_sim_observe(self._h, buf, _lib.OBS_SIZE)
        if rc:
            self._closed_check_after_error(rc)
        v = buf[:]
        return {
            "time": v[0],
            "battery": v[1],
            "storage": int(v[2]),
            "difficulty": int(v[3]),
            "importance": int(v[4]),
            "pictures": int(v[5]),
            "spectrometer": int(v[6]),
        }

    def observe_array(self, out=None):
        """The full state as 7 float64 values; writes into ``out`` if given (a
        contiguous float64 NumPy array of at least 7 values)."""
        if out is None:
            out, ptr = _double_array(_lib.OBS_SIZE)
        elif np is not None and isinstance(out, np.ndarray):
            if out.dtype != np.float64 or not out.flags.c_contiguous or out.size < _lib.OBS_SIZE:
                raise ValueError("out must be a contiguous float64 array of at least 7 values")
            ptr = out.ctypes.data_as(_lib.P_D)
        else:
            raise TypeError("out must be a NumPy float64 array")
        rc = lib.rover_sim_observe(self._h, ptr, _lib.OBS_SIZE)
        if rc:
            self._closed_check_after_error(rc)
        return out

    @property
    def done(self) -> bool:
        """Whether the day is over."""
        out = c_int()
        check(lib.rover_sim_is_done(self._handle(), byref(out)))
        return bool(out.value)

    @property
    def total_reward(self) -> float:
        """Total reward collected so far in this episode."""
        out = c_double()
        check(lib.rover_sim_total_reward(self._handle(), byref(out)))
        return out.value

    @property
    def step_count(self) -> int:
        """Primitive steps taken so far in this episode."""
        out = c_uint64()
        check(lib.rover_sim_step_count(self._handle(), byref(out)))
        return out.value

    def __repr__(self):
        if self._h is None:
            return "<rover_mdp.Simulator (closed)>"
        return f"<rover_mdp.Simulator seed={self._seed} episode={self._episode}>"


# --------------------------------------------------------------------------- Abstraction


class Abstraction(_Handle):
    """A state abstraction (rover_abstraction). The paper's is the default:
    6 time bins x 10 importance values = 60 abstract states."""

    _destroy = lib.rover_abstraction_destroy

    def __init__(self, model=None, time_bins=6, battery_bins=1, storage_bins=1, difficulty_bins=1):
        m, tmp = _model_or_default(model)
        try:
            h = _new_handle()
            check(
                lib.rover_abstraction_create(
                    byref(h),
                    m._handle(),
                    _u32(time_bins, "time_bins"),
                    _u32(battery_bins, "battery_bins"),
                    _u32(storage_bins, "storage_bins"),
                    _u32(difficulty_bins, "difficulty_bins"),
                )
            )
        finally:
            if tmp is not None:
                tmp.close()
        self._h = h
        self._index_out = c_size_t()

    @classmethod
    def _adopt(cls, h):
        self = cls.__new__(cls)
        self._h = h
        self._index_out = c_size_t()
        return self

    @property
    def n_states(self) -> int:
        """Number of abstract states."""
        out = c_size_t()
        check(lib.rover_abstraction_state_count(self._handle(), byref(out)))
        return out.value

    def __len__(self):
        return self.n_states

    @property
    def bins(self):
        """(time, battery, storage, difficulty) bin counts."""
        out = (c_uint32 * 4)()
        check(lib.rover_abstraction_bins(self._handle(), out))
        return tuple(out)

    def index(self, obs) -> int:
        """Abstract state of a full state: 7 values in ROVER_OBS_* order, or a
        dict as returned by Simulator.observe()."""
        if isinstance(obs, dict):
            obs = [obs[k] for k in OBS_NAMES]
        keep, ptr, n = _doubles_in(obs, "obs")
        check(lib.rover_abstraction_index(self._handle(), ptr, n, byref(self._index_out)))
        return self._index_out.value

    def index_sim(self, sim: Simulator) -> int:
        """Abstract state of a simulator's current state."""
        check(lib.rover_abstraction_index_sim(self._handle(), sim._handle(), byref(self._index_out)))
        return self._index_out.value

    def __repr__(self):
        if self._h is None:
            return "<rover_mdp.Abstraction (closed)>"
        t, b, s, d = self.bins
        return f"<rover_mdp.Abstraction bins=(time={t}, battery={b}, storage={s}, difficulty={d}) states={self.n_states}>"


def _abstraction_or_default(abstraction, model=None):
    if abstraction is None:
        a = Abstraction(model)
        return a, a
    if not isinstance(abstraction, Abstraction):
        raise TypeError(f"expected a rover_mdp.Abstraction, got {type(abstraction).__name__}")
    return abstraction, None


# --------------------------------------------------------------------------- policies

_KIND_NAMES = {_lib.POLICY_THRESHOLD: "threshold", _lib.POLICY_TABULAR: "tabular", _lib.POLICY_CALLBACK: "callback"}


class Policy(_Handle):
    """A policy of the two-action view (rover_policy). Use ThresholdPolicy,
    TabularPolicy, CallbackPolicy, Learner.policy() or load_policy()."""

    _destroy = lib.rover_policy_destroy

    def __init__(self):  # pragma: no cover - abstract
        raise TypeError("use ThresholdPolicy, TabularPolicy, CallbackPolicy or load_policy()")

    @staticmethod
    def _from_handle(h):
        kind = c_int()
        rc = lib.rover_policy_kind_get(h, byref(kind))
        if rc:
            lib.rover_policy_destroy(h)
            fail(rc)
        cls = {_lib.POLICY_THRESHOLD: ThresholdPolicy, _lib.POLICY_TABULAR: TabularPolicy}.get(kind.value, Policy)
        self = cls.__new__(cls)
        self._h = h
        return self

    @property
    def kind(self) -> str:
        """"threshold", "tabular" or "callback"."""
        out = c_int()
        check(lib.rover_policy_kind_get(self._handle(), byref(out)))
        return _KIND_NAMES.get(out.value, str(out.value))

    @property
    def n_states(self) -> int:
        """Number of abstract states (0 for a threshold policy)."""
        out = c_size_t()
        check(lib.rover_policy_state_count(self._handle(), byref(out)))
        return out.value

    def choose(self, sim: Simulator) -> Choice:
        """The choice this policy makes in the simulator's current state."""
        out = c_int()
        rc = lib.rover_policy_choose(self._handle(), sim._handle(), byref(out))
        self._raise_pending()
        check(rc)
        return Choice(out.value)

    def thresholds(self):
        """Lowest importance investigated in each time bin (10: none)."""
        h = self._handle()
        n = max(self.n_states // _lib.IMPORTANCE_LEVELS, 1)
        buf = (c_int32 * n)()
        written = c_size_t()
        check(lib.rover_policy_thresholds(h, buf, n, byref(written)))
        return list(buf[: written.value])

    @property
    def abstraction(self) -> Abstraction:
        """A copy of the policy's abstraction (InvalidArgument for a threshold policy)."""
        h = _new_handle()
        check(lib.rover_policy_abstraction(self._handle(), byref(h)))
        return Abstraction._adopt(h)

    def save(self, path, model) -> None:
        """Save a threshold or tabular policy as versioned JSON, for ``model``."""
        if not isinstance(model, Model):
            raise TypeError("save(path, model): model must be a rover_mdp.Model")
        check(lib.rover_policy_save(self._handle(), model._handle(), _lib.fspath(path)))

    @staticmethod
    def load(path, model, allow_model_mismatch=False) -> "Policy":
        """Load a policy (or the greedy policy of a saved learner); see load_policy()."""
        return load_policy(path, model, allow_model_mismatch)

    def _raise_pending(self):
        pass

    def __repr__(self):
        if self._h is None:
            return f"<rover_mdp.{type(self).__name__} (closed)>"
        return f"<rover_mdp.{type(self).__name__} kind={self.kind}>"


def load_policy(path, model, allow_model_mismatch=False) -> Policy:
    """Load a policy saved by Policy.save() or a learner file (its greedy policy).

    A file made for a model with another fingerprint raises MismatchError,
    unless ``allow_model_mismatch`` is true: then it is loaded and the
    library's warning is issued with warnings.warn (ModelMismatchWarning).
    """
    if not isinstance(model, Model):
        raise TypeError("load_policy(path, model): model must be a rover_mdp.Model")
    flags = _lib.LOAD_ALLOW_MODEL_MISMATCH if allow_model_mismatch else 0
    h = _new_handle()
    check(lib.rover_policy_load(byref(h), model._handle(), _lib.fspath(path), flags))
    warning = _lib.last_error()
    policy = Policy._from_handle(h)
    if warning:
        warnings.warn(warning, ModelMismatchWarning, stacklevel=2)
    return policy


class ThresholdPolicy(Policy):
    """Investigate iff importance >= threshold (0..10; 10 never investigates)."""

    def __init__(self, threshold):
        h = _new_handle()
        t = operator.index(threshold)
        if not -(1 << 31) <= t < (1 << 31):
            raise ValueError(f"threshold = {t} is outside [0, 10]")
        check(lib.rover_policy_create_threshold(byref(h), t))
        self._h = h

    @property
    def threshold(self) -> int:
        return self.thresholds()[0]

    def __repr__(self):
        if self._h is None:
            return "<rover_mdp.ThresholdPolicy (closed)>"
        return f"<rover_mdp.ThresholdPolicy threshold={self.threshold}>"


class TabularPolicy(Policy):
    """One choice (0 leave, 1 investigate) per abstract state of ``abstraction``."""

    def __init__(self, abstraction, choices):
        if not isinstance(abstraction, Abstraction):
            raise TypeError("TabularPolicy(abstraction, choices): abstraction must be a rover_mdp.Abstraction")
        if np is not None:
            arr = np.asarray(choices)
            if arr.dtype.kind not in "iub":
                raise TypeError(f"choices must be integers (0 leave, 1 investigate), got dtype {arr.dtype}")
            buf = np.ascontiguousarray(arr.reshape(-1), dtype=np.int32)
            if not np.array_equal(buf, arr.reshape(-1)):
                raise ValueError("choices do not fit in int32")
            ptr, n = buf.ctypes.data_as(_lib.P_I32), buf.size
        else:
            vals = [operator.index(c) for c in choices]
            buf = (c_int32 * len(vals))(*vals)
            ptr, n = buf, len(vals)
        h = _new_handle()
        check(lib.rover_policy_create_tabular(byref(h), abstraction._handle(), ptr, n))
        self._h = h

    @property
    def table(self):
        """The choices per abstract state (int32 NumPy array, or array.array('i'))."""
        n = self.n_states
        out, ptr = _typed_array(n, np.int32 if np is not None else None, "i", c_int32, _lib.P_I32)
        check(lib.rover_policy_table(self._handle(), ptr, n))
        return out

    def __repr__(self):
        if self._h is None:
            return "<rover_mdp.TabularPolicy (closed)>"
        return f"<rover_mdp.TabularPolicy states={self.n_states} thresholds={self.thresholds()}>"


class _CallbackState:
    __slots__ = ("fn", "error")

    def __init__(self, fn):
        self.fn = fn
        self.error = None


def _make_trampoline(state):
    make_obs = Observation._make

    def trampoline(obs, obs_len, abstract_state, _user_data):
        if state.error is not None:
            return -1
        try:
            r = operator.index(state.fn(make_obs(obs[:obs_len]), abstract_state))
        except BaseException as exc:  # noqa: B902 - re-raised after the C call returns
            state.error = exc
            return -1
        if -(1 << 31) <= r < (1 << 31):
            return r
        return -1

    return trampoline


class CallbackPolicy(Policy):
    """A policy that calls ``fn(obs, abstract_state)`` for every decision.

    ``obs`` is an :data:`Observation` (a named tuple of the 7 state values)
    and ``abstract_state`` the index under ``abstraction``; ``fn`` returns a
    Choice (0 leave, 1 investigate, or a bool). Any other value makes the
    library stop with CallbackError. An exception raised by ``fn`` stops the
    evaluation and is re-raised, unchanged, by the call that ran it
    (evaluate, compare, choose). Callback policies are always evaluated with
    one thread.
    """

    def __init__(self, abstraction, fn):
        if not callable(fn):
            raise TypeError("CallbackPolicy(abstraction, fn): fn must be callable")
        if not isinstance(abstraction, Abstraction):
            raise TypeError("CallbackPolicy(abstraction, fn): abstraction must be a rover_mdp.Abstraction")
        self._state = _CallbackState(fn)
        self._cfunc = _lib.POLICY_FN(_make_trampoline(self._state))  # kept alive with the policy
        h = _new_handle()
        check(lib.rover_policy_create_callback(byref(h), abstraction._handle(), self._cfunc, None))
        self._h = h

    @property
    def fn(self):
        return self._state.fn

    def _raise_pending(self):
        exc = self._state.error
        if exc is not None:
            self._state.error = None
            if hasattr(exc, "add_note"):
                exc.add_note("(raised inside a rover_mdp.CallbackPolicy function)")
            raise exc

    def close(self):
        super().close()
        # The C side is gone; the function object may be released now.


# --------------------------------------------------------------------------- evaluation and statistics


@dataclass(frozen=True)
class Summary:
    """Statistics of a set of returns (rover_summary)."""

    episodes: int
    mean: float
    sd: float
    se: float
    min: float
    max: float

    @classmethod
    def _from_c(cls, s):
        return cls(int(s.episodes), s.mean, s.sd, s.se, s.min, s.max)

    def _to_c(self):
        return _lib.Summary_c(self.episodes, self.mean, self.sd, self.se, self.min, self.max)

    def ci(self, confidence=0.95):
        """Confidence interval (low, high) of the mean, from Student's t with n - 1 df."""
        lo, hi = c_double(), c_double()
        s = self._to_c()
        check(lib.rover_mean_ci(byref(s), float(confidence), byref(lo), byref(hi)))
        return lo.value, hi.value


@dataclass(frozen=True, eq=False)
class EvaluationResult(Summary):
    """Summary of an evaluation plus the per-episode returns (``returns``:
    float64 NumPy array, or array.array('d') without NumPy; None when not
    asked for). Episode i of the evaluation is episode (seed, i) of a
    Simulator."""

    returns: object = None
    seed: int = 0

    def summary(self) -> Summary:
        return Summary(self.episodes, self.mean, self.sd, self.se, self.min, self.max)


def _threads_for(threads, *policies):
    t = _u32(threads, "threads")
    if any(isinstance(p, CallbackPolicy) for p in policies):
        return 1
    return t


def evaluate(model, policy, episodes, seed=0, threads=0, returns=True) -> EvaluationResult:
    """Evaluate ``policy`` on ``episodes`` episodes (seed, 0..episodes-1).

    ``threads`` = 0 uses one thread per core; the result does not depend on
    it. Callback policies always run with one thread. With ``returns`` the
    per-episode returns are in ``result.returns``.
    """
    if not isinstance(policy, Policy):
        raise TypeError("evaluate(model, policy, ...): policy must be a rover_mdp.Policy")
    m, tmp = _model_or_default(model)
    try:
        episodes = _u64(episodes, "episodes")
        seed = _u64(seed)
        t = _threads_for(threads, policy)
        out = _lib.Summary_c()
        buf, ptr, n = None, None, 0
        if returns:
            if episodes > _lib.MAX_EPISODES:
                raise ValueError(f"episodes = {episodes} is above ROVER_MAX_EPISODES")
            buf, ptr = _double_array(episodes)
            n = episodes
        rc = lib.rover_evaluate(m._handle(), policy._handle(), episodes, seed, t, byref(out), ptr, n)
        policy._raise_pending()
        check(rc)
    finally:
        if tmp is not None:
            tmp.close()
    return EvaluationResult(int(out.episodes), out.mean, out.sd, out.se, out.min, out.max, buf, seed)


def summarize(values) -> Summary:
    """Statistics of an array of returns (as rover_evaluate computes them)."""
    keep, ptr, n = _doubles_in(values, "values")
    out = _lib.Summary_c()
    check(lib.rover_summarize(ptr, n, byref(out)))
    return Summary._from_c(out)


@dataclass(frozen=True)
class TTestResult:
    """Two-sample t-test of A against B (rover_ttest_result)."""

    a: Summary
    b: Summary
    difference: float
    t: float
    df: float
    p_value: float
    ci_low: float
    ci_high: float
    confidence: float

    @classmethod
    def _from_c(cls, r):
        return cls(
            Summary._from_c(r.a),
            Summary._from_c(r.b),
            r.difference,
            r.t,
            r.df,
            r.p_value,
            r.ci_low,
            r.ci_high,
            r.confidence,
        )


def _as_sample(x):
    """A Summary, or a (keepalive, pointer, n) triple of values."""
    if isinstance(x, EvaluationResult):
        if x.returns is not None:
            return _doubles_in(x.returns, "returns")
        return x.summary()
    if isinstance(x, Summary):
        return x
    return _doubles_in(x, "values")


def ttest(a, b, welch=False, confidence=0.95) -> TTestResult:
    """Two-sample t-test of A against B.

    ``a`` and ``b`` are arrays of returns, EvaluationResults (their returns,
    or their summaries when evaluated with returns=False) or Summaries.
    Student's pooled-variance test by default (the paper's), Welch's with
    ``welch=True``.
    """
    kind = _lib.TTEST_WELCH if welch else _lib.TTEST_STUDENT
    sa, sb = _as_sample(a), _as_sample(b)
    out = _lib.TTestResult_c()
    if isinstance(sa, Summary) or isinstance(sb, Summary):
        if not isinstance(sa, Summary):
            sa = summarize(sa[0])
        if not isinstance(sb, Summary):
            sb = summarize(sb[0])
        ca, cb = sa._to_c(), sb._to_c()
        check(lib.rover_ttest_summary(byref(ca), byref(cb), kind, float(confidence), byref(out)))
    else:
        check(lib.rover_ttest(sa[1], sa[2], sb[1], sb[2], kind, float(confidence), byref(out)))
    return TTestResult._from_c(out)


def compare(model, a, b, episodes, seed=0, threads=0, welch=False) -> TTestResult:
    """Evaluate A on episodes (seed, i) and B on (seed + 1, i) and t-test the
    difference (95 % interval)."""
    for p in (a, b):
        if not isinstance(p, Policy):
            raise TypeError("compare(model, a, b, ...): a and b must be rover_mdp.Policy objects")
    m, tmp = _model_or_default(model)
    try:
        out = _lib.TTestResult_c()
        kind = _lib.TTEST_WELCH if welch else _lib.TTEST_STUDENT
        rc = lib.rover_compare(
            m._handle(), a._handle(), b._handle(), _u64(episodes, "episodes"), _u64(seed), _threads_for(threads, a, b), kind, byref(out)
        )
        a._raise_pending()
        b._raise_pending()
        check(rc)
    finally:
        if tmp is not None:
            tmp.close()
    return TTestResult._from_c(out)


def t_two_sided_p(t, df) -> float:
    """P(|T| >= |t|) for Student's t with ``df`` degrees of freedom."""
    out = c_double()
    check(lib.rover_t_two_sided_p(float(t), float(df), byref(out)))
    return out.value


# --------------------------------------------------------------------------- Learner

#: One progress report of Learner.run: episodes completed (over all runs),
#: the episode count this run will reach, the mean return of the learning
#: episodes since the previous report, the mean return of the greedy policy
#: on the evaluation episodes (NaN without eval_episodes) and the number of
#: episodes since the previous report.
Progress = namedtuple("Progress", "episodes_done episodes_total mean_return eval_mean new_episodes")

_SETTINGS = ("alpha", "epsilon", "initial_q")


class Learner(_Handle):
    """First-visit Monte Carlo control over an abstraction (rover_learner).

    Created with the paper's settings (alpha 0.01, epsilon 0.3, Q = 0);
    ``alpha``, ``epsilon`` and ``initial_q`` are attributes (setting
    ``initial_q`` resets Q and the episode count).
    """

    _destroy = lib.rover_learner_destroy

    def __init__(self, model=None, abstraction=None, seed=0, *, alpha=None, epsilon=None, initial_q=None):
        m, tmp_m = _model_or_default(model)
        try:
            a, tmp_a = _abstraction_or_default(abstraction, m)
            try:
                h = _new_handle()
                check(lib.rover_learner_create(byref(h), m._handle(), a._handle(), _u64(seed)))
            finally:
                if tmp_a is not None:
                    tmp_a.close()
        finally:
            if tmp_m is not None:
                tmp_m.close()
        self._h = h
        for name, value in (("alpha", alpha), ("epsilon", epsilon), ("initial_q", initial_q)):
            if value is not None:
                self.set(name, value)

    @classmethod
    def load(cls, path, model, allow_model_mismatch=False) -> "Learner":
        """Load a learner saved by save(); a model mismatch is an error unless
        ``allow_model_mismatch`` (then a ModelMismatchWarning is issued)."""
        if not isinstance(model, Model):
            raise TypeError("Learner.load(path, model): model must be a rover_mdp.Model")
        flags = _lib.LOAD_ALLOW_MODEL_MISMATCH if allow_model_mismatch else 0
        h = _new_handle()
        check(lib.rover_learner_load(byref(h), model._handle(), _lib.fspath(path), flags))
        warning = _lib.last_error()
        self = cls.__new__(cls)
        self._h = h
        if warning:
            warnings.warn(warning, ModelMismatchWarning, stacklevel=2)
        return self

    def save(self, path) -> None:
        """Save settings, Q, visits, episode count, abstraction and model fingerprint."""
        check(lib.rover_learner_save(self._handle(), _lib.fspath(path)))

    # -- settings -----------------------------------------------------------
    def get(self, name) -> float:
        out = c_double()
        check(lib.rover_learner_get(self._handle(), str(name).encode(), byref(out)))
        return out.value

    def set(self, name, value) -> None:
        check(lib.rover_learner_set(self._handle(), str(name).encode(), float(value)))

    alpha = property(lambda self: self.get("alpha"), lambda self, v: self.set("alpha", v), doc="Learning rate, in (0, 1].")
    epsilon = property(
        lambda self: self.get("epsilon"), lambda self, v: self.set("epsilon", v), doc="Exploration probability, in [0, 1]."
    )
    initial_q = property(
        lambda self: self.get("initial_q"),
        lambda self, v: self.set("initial_q", v),
        doc="Initial Q value; setting it resets Q and the episode count.",
    )

    @property
    def settings(self) -> dict:
        return {n: self.get(n) for n in _SETTINGS}

    # -- learning -----------------------------------------------------------
    def run(self, episodes, progress=None, every=None, eval_episodes=0):
        """Run ``episodes`` more learning episodes; returns the list of
        :data:`Progress` reports of this run (empty without ``every`` or
        ``progress``).

        ``progress`` is called with a Progress every ``every`` episodes (and
        at the end); a truthy return value stops the run. It may also be a
        tqdm-style bar (an object with ``update(n)``): it is advanced by the
        episodes done, its return value ignored, and ``set_postfix`` called
        with the mean returns when it has one. ``every`` defaults to
        episodes // 100 when progress is given. With ``eval_episodes`` > 0
        each report also evaluates the current greedy policy on that many
        episodes (seed of the learner + 1).

        Stopping: when the callback asks to stop, run() raises
        :class:`rover_mdp.Cancelled` (CancelledError); Q and the episode
        count keep every completed episode. An exception raised by the
        callback stops the run the same way and is re-raised unchanged
        (so Ctrl-C in a long run stops at the next report).
        """
        h = self._handle()
        episodes = _u64(episodes, "episodes")
        reports = []
        if progress is None and every is None:
            check(lib.rover_learner_run(h, episodes))
            return reports
        if every is None:
            every = max(1, episodes // 100)
        every = _u64(every, "every")
        eval_episodes = _u64(eval_episodes, "eval_episodes")

        bar = None
        fn = None
        if progress is not None:
            if hasattr(progress, "update") and not _is_plain_callable(progress):
                bar = progress
            elif callable(progress):
                fn = progress
            else:
                raise TypeError("progress must be a callable or an object with update(n) (such as a tqdm bar)")

        state = {"last": None, "error": None}

        def report(done, total, mean_return, eval_mean, _user_data):
            try:
                last = state["last"]
                new = done - last if last is not None else done - start
                state["last"] = done
                p = Progress(int(done), int(total), mean_return, eval_mean, int(new))
                reports.append(p)
                if bar is not None:
                    bar.update(p.new_episodes)
                    if hasattr(bar, "set_postfix"):
                        post = {"mean_return": round(mean_return, 2)}
                        if not math.isnan(eval_mean):
                            post["eval_mean"] = round(eval_mean, 2)
                        bar.set_postfix(post, refresh=False)
                    return 0
                if fn is not None:
                    return 1 if fn(p) else 0
                return 0
            except BaseException as exc:  # noqa: B902 - re-raised after the run returns
                state["error"] = exc
                return 1

        start = self.episodes
        cfunc = _lib.PROGRESS_FN(report)
        check(lib.rover_learner_set_progress(h, cfunc, every, eval_episodes, None))
        try:
            rc = lib.rover_learner_run(h, episodes)
        finally:
            lib.rover_learner_set_progress(h, _lib.PROGRESS_FN(), 0, 0, None)
        exc = state["error"]
        if exc is not None:
            if hasattr(exc, "add_note"):
                exc.add_note("(raised inside the progress callback of Learner.run)")
            raise exc
        check(rc)
        return reports

    @property
    def episodes(self) -> int:
        """Learning episodes completed."""
        out = c_uint64()
        check(lib.rover_learner_episodes(self._handle(), byref(out)))
        return out.value

    @property
    def n_states(self) -> int:
        out = c_size_t()
        check(lib.rover_learner_state_count(self._handle(), byref(out)))
        return out.value

    @property
    def seed(self) -> int:
        """Seed of the learning episodes: the one given to Learner(), or the
        one stored in the file for Learner.load()."""
        out = c_uint64()
        check(lib.rover_learner_seed(self._handle(), byref(out)))
        return out.value

    @property
    def abstraction(self) -> Abstraction:
        """A copy of the learner's abstraction (a new object on each access)."""
        h = _new_handle()
        check(lib.rover_learner_abstraction(self._handle(), byref(h)))
        return Abstraction._adopt(h)

    @property
    def q(self):
        """A copy of Q: (n_states, 2) float64 array, column a a Choice
        (a list of [Q(s, leave), Q(s, investigate)] rows without NumPy)."""
        n = self.n_states
        out, ptr = _double_array(2 * n)
        check(lib.rover_learner_q(self._handle(), ptr, 2 * n))
        return out.reshape(n, 2) if np is not None else _as_list_2d(out, 2)

    @q.setter
    def q(self, values):
        self.set_q(values)

    def set_q(self, values) -> None:
        """Replace Q (n_states x 2 values, all finite)."""
        if np is None:
            values = [v for row in values for v in (row if hasattr(row, "__iter__") else [row])]
        keep, ptr, n = _doubles_in(values, "q")
        check(lib.rover_learner_set_q(self._handle(), ptr, n))

    @property
    def visits(self):
        """First visits that updated each Q value: (n_states, 2) uint64 array."""
        n = self.n_states
        out, ptr = _typed_array(2 * n, np.uint64 if np is not None else None, "Q", c_uint64, _lib.P_U64)
        check(lib.rover_learner_visits(self._handle(), ptr, 2 * n))
        return out.reshape(n, 2) if np is not None else _as_list_2d(out, 2)

    def policy(self) -> TabularPolicy:
        """The greedy policy of the current Q (ties go to investigate)."""
        h = _new_handle()
        check(lib.rover_learner_policy(self._handle(), byref(h)))
        return Policy._from_handle(h)

    def __repr__(self):
        if self._h is None:
            return "<rover_mdp.Learner (closed)>"
        s = self.settings
        return f"<rover_mdp.Learner states={self.n_states} episodes={self.episodes} alpha={s['alpha']} epsilon={s['epsilon']}>"


def _is_plain_callable(obj):
    import types

    return isinstance(obj, (types.FunctionType, types.MethodType, types.BuiltinFunctionType))
