"""Exceptions of the rover_mdp binding.

Every failing library call raises a subclass of :class:`RoverError` that
carries the status code (``status``), its symbolic name (``status_name``)
and the library's message (``message``, also ``str(error)``). The mapping
from status code to class is the single table ``_BY_STATUS`` below, used by
``_lib.check``; nothing else in the package decides which class to raise.
"""

from __future__ import annotations

from typing import Any, Optional, Tuple

__all__ = [
    "RoverError",
    "InvalidArgument",
    "ParseError",
    "RoverIOError",
    "RoverMemoryError",
    "MismatchError",
    "StateError",
    "CancelledError",
    "Cancelled",
    "CallbackError",
    "LimitError",
    "InternalError",
    "ClosedError",
    "ModelMismatchWarning",
    "error_class",
]

# Status codes of include/rover-mdp/common.h (rover_status).
OK = 0
E_INVALID_ARGUMENT = -1
E_PARSE = -2
E_IO = -3
E_NO_MEMORY = -4
E_MISMATCH = -5
E_STATE = -6
E_CANCELLED = -7
E_CALLBACK = -8
E_LIMIT = -9
E_INTERNAL = -100

_NAMES = {
    OK: "ROVER_OK",
    E_INVALID_ARGUMENT: "ROVER_E_INVALID_ARGUMENT",
    E_PARSE: "ROVER_E_PARSE",
    E_IO: "ROVER_E_IO",
    E_NO_MEMORY: "ROVER_E_NO_MEMORY",
    E_MISMATCH: "ROVER_E_MISMATCH",
    E_STATE: "ROVER_E_STATE",
    E_CANCELLED: "ROVER_E_CANCELLED",
    E_CALLBACK: "ROVER_E_CALLBACK",
    E_LIMIT: "ROVER_E_LIMIT",
    E_INTERNAL: "ROVER_E_INTERNAL",
}


class RoverError(Exception):
    """A rover-mdp library call failed.

    Attributes:
        status: the (negative) rover_status code, or None for errors raised
            by the binding itself (such as :class:`ClosedError`).
        status_name: its symbolic name, such as ``"ROVER_E_PARSE"``.
        message: the library's message (``rover_last_error()``).
    """

    default_status: int | None = None

    def __init__(self, status: Optional[int] = None, message: str = "") -> None:
        if status is None:
            status = self.default_status
        super().__init__(message)
        self.status = status
        self.message = message
        self.status_name = _NAMES.get(status, "ROVER_E_UNKNOWN") if status is not None else None

    def __str__(self) -> str:
        return self.message

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.status_name or self.status}, {self.message!r})"

    def __reduce__(self) -> Tuple[Any, ...]:
        return (type(self), (self.status, self.message))


class InvalidArgument(RoverError, ValueError):
    """ROVER_E_INVALID_ARGUMENT: a NULL pointer, out-of-range value or wrong size."""

    default_status = E_INVALID_ARGUMENT


class ParseError(RoverError, ValueError):
    """ROVER_E_PARSE: a file or string is not valid JSON or not of the expected shape."""

    default_status = E_PARSE


class RoverIOError(RoverError, OSError):
    """ROVER_E_IO: a file could not be opened, read, written or renamed."""

    default_status = E_IO


class RoverMemoryError(RoverError, MemoryError):
    """ROVER_E_NO_MEMORY: an allocation failed inside the library."""

    default_status = E_NO_MEMORY


class MismatchError(RoverError):
    """ROVER_E_MISMATCH: objects do not fit together (abstraction or model fingerprint differ)."""

    default_status = E_MISMATCH


class StateError(RoverError):
    """ROVER_E_STATE: the object is in a state where the call is not allowed."""

    default_status = E_STATE


class CancelledError(RoverError):
    """ROVER_E_CANCELLED: a progress callback asked to stop; the object is intact."""

    default_status = E_CANCELLED


#: Short alias: ``Learner.run`` raises this when the progress callback stops the run.
Cancelled = CancelledError


class CallbackError(RoverError):
    """ROVER_E_CALLBACK: a user callback reported an error or returned an invalid value."""

    default_status = E_CALLBACK


class LimitError(RoverError):
    """ROVER_E_LIMIT: a documented resource limit was exceeded."""

    default_status = E_LIMIT


class InternalError(RoverError):
    """ROVER_E_INTERNAL: a bug in the library; please report it with the message."""

    default_status = E_INTERNAL


class ClosedError(RoverError, ValueError):
    """The Python object was closed (its handle released) and cannot be used any more."""

    default_status = None


class ModelMismatchWarning(UserWarning):
    """A policy or learner file made for another model was loaded with allow_model_mismatch=True."""


# The one place where status codes become exception classes.
_BY_STATUS = {
    E_INVALID_ARGUMENT: InvalidArgument,
    E_PARSE: ParseError,
    E_IO: RoverIOError,
    E_NO_MEMORY: RoverMemoryError,
    E_MISMATCH: MismatchError,
    E_STATE: StateError,
    E_CANCELLED: CancelledError,
    E_CALLBACK: CallbackError,
    E_LIMIT: LimitError,
    E_INTERNAL: InternalError,
}


def error_class(status: int) -> type:
    """The exception class for a status code (RoverError for unknown codes)."""
    return _BY_STATUS.get(status, RoverError)
