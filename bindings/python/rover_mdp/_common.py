"""Helpers shared by the modules of the package: integer checks, arrays, and
the owner of a library handle (:class:`_Handle`).

Lifetime: every class owns one library handle. ``close()`` releases it
(calling it twice is harmless), ``with`` blocks close on exit and ``__del__``
is the fallback. Using a closed object raises :class:`rover_mdp.ClosedError`.

Closing while another thread is inside a call: the objects that may be
shared between threads (models, abstractions, policies) are *held* for the
duration of every library call that uses them (:class:`_Hold`); ``close()``
during such a call makes the object closed for every new call at once, and
the handle itself is destroyed when the last call holding it returns. So a
``TabularPolicy.close()`` during an ``evaluate()`` in another thread is safe:
the evaluation finishes with the policy it started with.
"""

from __future__ import annotations

import ctypes
import operator
import threading
from ctypes import c_void_p
from typing import Any, Callable, ClassVar, List, Optional, Tuple

import numpy as np

from . import _lib
from .errors import ClosedError

_U64 = 1 << 64
_INT_MIN, _INT_MAX = -(1 << 31), (1 << 31) - 1

# The C types an integer argument may cross the binding as, with their
# ranges; ctypes would wrap a value outside them silently (2**32 + 1 -> 1
# for a uint32_t, -1 -> 2**64 - 1 for a uint64_t).
_C_INT_RANGES = {
    "int": (_INT_MIN, _INT_MAX),
    "uint32_t": (0, (1 << 32) - 1),
    "uint64_t": (0, _U64 - 1),
    "size_t": (0, (1 << (8 * ctypes.sizeof(ctypes.c_size_t))) - 1),
}


def _c_int(value: Any, what: str, ctype: str = "int") -> int:
    """value as a Python int that fits the C type ``ctype``: the one checked
    conversion of every integer that crosses the binding.

    Python and NumPy integers (and IntEnum members) are accepted; a bool, a
    float (even 2.0), a string or None is a TypeError, a value outside the C
    type's range a ValueError naming the range."""
    v = _index(value, what)
    lo, hi = _C_INT_RANGES[ctype]
    if not lo <= v <= hi:
        raise ValueError(f"{what} = {v} is outside the range of its C type {ctype}, [{_range_text(lo)}, {_range_text(hi)}]")
    return v


def _index(value: Any, what: str) -> int:
    """The type half of _c_int: a Python int from a Python or NumPy integer;
    TypeError for a bool, a float or anything else."""
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{what} must be an integer, not a bool ({value!r})")
    try:
        return operator.index(value)
    except TypeError:
        raise TypeError(f"{what} must be an integer, got {type(value).__name__} {value!r}") from None


def _range_text(v: int) -> str:
    for bits in (64, 32, 31):
        if v == (1 << bits) - 1:
            return f"2**{bits} - 1"
        if v == -(1 << bits):
            return f"-2**{bits}"
    return str(v)


def _u64(value: Any, what: str = "seed") -> int:
    return _c_int(value, what, "uint64_t")


def _u32(value: Any, what: str) -> int:
    return _c_int(value, what, "uint32_t")


def _size(value: Any, what: str) -> int:
    return _c_int(value, what, "size_t")


def _float(value: Any, what: str) -> float:
    """value as a Python float for a C double; a bool, a string or None is a
    TypeError (float() would take True as 1.0 and "1e3" as 1000.0)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{what} must be a number, got {type(value).__name__} {value!r}")
    return float(value)


def _of_type(obj: Any, cls: Any, what: str) -> Any:
    """obj's library handle, after checking that obj is a cls: the one check
    of every handle argument (a wrong object is a TypeError naming the
    expected class, not an AttributeError from inside the binding)."""
    if not isinstance(obj, cls):
        raise TypeError(f"{what} must be a rover_mdp.{cls.__name__}, got {type(obj).__name__}")
    return obj._handle()


# --------------------------------------------------------------------------- arrays


def _double_array(n: int) -> Tuple[np.ndarray, Any]:
    """A zeroed float64 array of n values and a pointer to it."""
    a = np.zeros(n, dtype=np.float64)
    return a, a.ctypes.data_as(_lib.P_D)


def _typed_array(n: int, np_dtype: Any, ptr_type: Any) -> Tuple[np.ndarray, Any]:
    a = np.zeros(n, dtype=np_dtype)
    return a, a.ctypes.data_as(ptr_type)


def _doubles_in(values: Any, what: str) -> Tuple[np.ndarray, Any, int]:
    """values as a contiguous float64 array: (keepalive, pointer, length)."""
    try:
        a = np.ascontiguousarray(values, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{what} must be an array of numbers ({exc})") from None
    if a.ndim != 1:
        a = a.reshape(-1)
    return a, a.ctypes.data_as(_lib.P_D), a.size


# --------------------------------------------------------------------------- handles

# One lock for every handle's use count: the critical sections are a few
# attribute updates, far shorter than the library calls they bracket.
_LOCK = threading.Lock()


class _Handle:
    """Owner of one library handle (a c_void_p); None once closed."""

    _destroy: ClassVar[Callable[[Any], None]]  # the rover_*_destroy function
    _h: Optional[c_void_p] = None
    _users = 0  # library calls in flight that hold this object (_Hold)
    _retired: Optional[List[c_void_p]] = None  # handles to destroy when _users drops to 0

    def _handle(self) -> c_void_p:
        h = self._h
        if h is None:
            raise ClosedError(None, f"this {type(self).__name__} is closed")
        return h

    def _retire(self, h: c_void_p) -> None:
        """Destroy h now, or when the last call holding this object returns."""
        with _LOCK:
            if self._users:
                if self._retired is None:
                    object.__setattr__(self, "_retired", [])
                self._retired.append(h)  # type: ignore[union-attr]
                return
        type(self)._destroy(h)

    def close(self) -> None:
        """Release the library handle. Safe to call more than once, and from
        another thread while a call uses the object: new calls see it closed
        at once, the handle goes when the calls in flight return."""
        with _LOCK:
            h = self._h
            if h is None:
                return
            object.__setattr__(self, "_h", None)
        self._retire(h)

    @property
    def closed(self) -> bool:
        """True once close() has been called."""
        return self._h is None

    def __enter__(self) -> Any:
        self._handle()
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # pragma: no cover - interpreter shutdown
            pass

    # Copies: a Python-level copy of the object would share its handle, and
    # the first close() would leave the other reading freed memory. So every
    # handle-owning class either copies through the library or refuses:
    # copy.copy, copy.deepcopy and pickle all end here unless the class
    # defines __copy__ / __deepcopy__ (copies only) or __reduce__ (copies and
    # pickle) itself. _copy_hint says what to do instead.
    _copy_hint: ClassVar[str] = ""

    def __reduce__(self) -> Any:
        raise TypeError(_no_copy_message(self))

    def _closed_check_after_error(self, status: int) -> None:
        """Raise ClosedError when a hot-path call failed because the object is closed."""
        if self._h is None:
            raise ClosedError(None, f"this {type(self).__name__} is closed")
        _lib.fail(status)


def _no_copy_message(obj: Any) -> str:
    name = type(obj).__name__
    hint = type(obj)._copy_hint
    return f"a rover_mdp.{name} cannot be copied or pickled: it owns a library handle" + (f"; {hint}" if hint else "")


class _Hold:
    """``with _Hold(a, b) as (ha, hb):`` the handles of a and b, kept alive
    until the block ends even if another thread closes a or b meanwhile.
    None entries are passed through as None handles."""

    __slots__ = ("objs",)

    def __init__(self, *objs: Optional[_Handle]) -> None:
        self.objs = objs

    def __enter__(self) -> Tuple[Any, ...]:
        with _LOCK:
            handles: List[Any] = []
            for o in self.objs:
                if o is None:
                    handles.append(None)
                    continue
                if not isinstance(o, _Handle):
                    raise TypeError(f"expected a rover_mdp object with a library handle, got {type(o).__name__}")
                if o._h is None:
                    raise ClosedError(None, f"this {type(o).__name__} is closed")
                handles.append(o._h)
            for o in self.objs:
                if o is not None:
                    object.__setattr__(o, "_users", o._users + 1)
        return tuple(handles)

    def __exit__(self, *exc: Any) -> None:
        doomed = []
        with _LOCK:
            for o in self.objs:
                if o is None:
                    continue
                object.__setattr__(o, "_users", o._users - 1)
                if o._users == 0 and o._retired:
                    doomed += [(type(o)._destroy, h) for h in o._retired]
                    object.__setattr__(o, "_retired", None)
        for destroy, h in doomed:
            destroy(h)


def _new_handle() -> c_void_p:
    return c_void_p()
