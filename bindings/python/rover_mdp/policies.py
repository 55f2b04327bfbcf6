"""State abstractions and policies of the two-action view (rover_abstraction,
rover_policy)."""

from __future__ import annotations

import copy
import operator
import os
import tempfile
import warnings
from ctypes import byref, c_int, c_int32, c_size_t, c_uint32
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Type, Union

import numpy as np

from . import _lib
from ._common import _c_int, _doubles_in, _Handle, _Hold, _new_handle, _no_copy_message, _of_type, _typed_array, _u32
from ._lib import check, fail, lib
from .errors import CallbackError, ModelMismatchWarning
from .model import Model, PathLike, _model_or_default
from .simulator import OBS_NAMES, Choice, Observation, Simulator

__all__ = ["Abstraction", "Policy", "ThresholdPolicy", "TabularPolicy", "CallbackPolicy", "load_policy"]


class Abstraction(_Handle):
    """A state abstraction (rover_abstraction). The paper's is the default:
    6 time bins x 10 importance values = 60 abstract states. Immutable:
    share it between threads freely."""

    _destroy = lib.rover_abstraction_destroy
    # The bins' edges come from the model, which the library keeps private.
    _copy_hint = (
        "its bins depend on the model: pickle the model and the bins, and rebuild with Abstraction(model, *bins) "
        "(an Abstraction is immutable: share it instead of copying it)"
    )

    def __init__(
        self,
        model: Optional[Model] = None,
        time_bins: int = 6,
        battery_bins: int = 1,
        storage_bins: int = 1,
        difficulty_bins: int = 1,
    ) -> None:
        m, tmp = _model_or_default(model)
        try:
            h = _new_handle()
            with _Hold(m) as (mh,):
                check(
                    lib.rover_abstraction_create(
                        byref(h),
                        mh,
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

    @classmethod
    def _adopt(cls, h: Any) -> "Abstraction":
        self = cls.__new__(cls)
        self._h = h
        return self

    @property
    def n_states(self) -> int:
        """Number of abstract states."""
        out = c_size_t()
        with _Hold(self) as (h,):
            check(lib.rover_abstraction_state_count(h, byref(out)))
        return out.value

    def __len__(self) -> int:
        """Number of abstract states."""
        return self.n_states

    @property
    def bins(self) -> Tuple[int, int, int, int]:
        """(time, battery, storage, difficulty) bin counts."""
        out = (c_uint32 * 4)()
        with _Hold(self) as (h,):
            check(lib.rover_abstraction_bins(h, out))
        t, b, s, d = out
        return (t, b, s, d)

    def index(self, obs: Union[Sequence[float], Mapping[str, float], np.ndarray]) -> int:
        """Abstract state of a full state: 7 values in ROVER_OBS_* order, or a
        dict as returned by Simulator.observe()."""
        if isinstance(obs, Mapping):
            obs = [obs[k] for k in OBS_NAMES]
        keep, ptr, n = _doubles_in(obs, "obs")
        out = c_size_t()
        with _Hold(self) as (h,):
            check(lib.rover_abstraction_index(h, ptr, n, byref(out)))
        return out.value

    def index_sim(self, sim: Simulator) -> int:
        """Abstract state of a simulator's current state."""
        out = c_size_t()
        with _Hold(self) as (h,):
            check(lib.rover_abstraction_index_sim(h, _of_type(sim, Simulator, "sim"), byref(out)))
        return out.value

    def __repr__(self) -> str:
        """Shows the bins."""
        if self._h is None:
            return "<rover_mdp.Abstraction (closed)>"
        t, b, s, d = self.bins
        return f"<rover_mdp.Abstraction bins=(time={t}, battery={b}, storage={s}, difficulty={d}) states={self.n_states}>"


def _abstraction_or_default(
    abstraction: Optional[Abstraction], model: Optional[Model] = None
) -> Tuple[Abstraction, Optional[Abstraction]]:
    if abstraction is None:
        a = Abstraction(model)
        return a, a
    if not isinstance(abstraction, Abstraction):
        raise TypeError(f"expected a rover_mdp.Abstraction, got {type(abstraction).__name__}")
    return abstraction, None


_KIND_NAMES = {_lib.POLICY_THRESHOLD: "threshold", _lib.POLICY_TABULAR: "tabular", _lib.POLICY_CALLBACK: "callback"}
_KIND_NAMES.setdefault(4, "tabular-primitive")  # ROVER_POLICY_TABULAR_PRIMITIVE (learners.h, experimental)


class Policy(_Handle):
    """A policy of the two-action view (rover_policy). Use ThresholdPolicy,
    TabularPolicy, CallbackPolicy, Learner.policy() or load_policy().

    Copies never share the handle (docs/python.md, "Copies"): copy.copy
    and copy.deepcopy make a new policy through the library, and pickle
    stores the policy's file, when the policy can be rebuilt (its model is
    known); otherwise they raise TypeError."""

    _destroy = lib.rover_policy_destroy
    _copy_hint = (
        "it does not know its model (a policy copies through its file, which names the model): "
        "save(path, model) and load_policy(path, model) instead; a policy is immutable, so sharing it is safe"
    )
    # The parameters (JSON) of the model the policy was loaded or learned
    # for, when the binding knows them: what a copy or a pickle through the
    # policy's file needs (the C API keeps a policy's model private).
    _model_json: Optional[str] = None

    def __init__(self) -> None:  # pragma: no cover - abstract
        raise TypeError("use ThresholdPolicy, TabularPolicy, CallbackPolicy or load_policy()")

    @staticmethod
    def _from_handle(h: Any, model_json: Optional[str] = None) -> "Policy":
        kind = c_int()
        rc = lib.rover_policy_kind_get(h, byref(kind))
        if rc:
            lib.rover_policy_destroy(h)
            fail(rc)
        classes: Dict[int, Type[Policy]] = {_lib.POLICY_THRESHOLD: ThresholdPolicy, _lib.POLICY_TABULAR: TabularPolicy}
        cls = classes.get(kind.value, Policy)
        self: Policy = cls.__new__(cls)
        self._h = h
        self._model_json = model_json
        return self

    # -- copies: a new handle through the library, never a shared one
    def __copy__(self) -> "Policy":
        """An independent policy with a handle of its own (see docs/python.md, "Copies")."""
        return self._copy()

    def __deepcopy__(self, memo: Dict[int, Any]) -> "Policy":
        """As copy.copy: a policy holds no Python objects but its function (CallbackPolicy)."""
        new = self._copy()
        memo[id(self)] = new
        return new

    def __reduce__(self) -> Tuple[Any, ...]:
        """Pickle support for a policy whose model is known (from load_policy,
        Learner.policy or Solver.policy): the model's parameters and the
        policy's file, as Policy.save writes it."""
        if self._model_json is None:
            raise TypeError(_no_copy_message(self))
        return (_policy_from_file_bytes, (self._model_json, self._file_bytes()))

    def _copy(self) -> "Policy":
        if self._model_json is None:
            raise TypeError(_no_copy_message(self))
        return _policy_from_file_bytes(self._model_json, self._file_bytes())

    def _file_bytes(self) -> bytes:
        """The policy's file for its model, written by the library into a
        private temporary folder and read back."""
        assert self._model_json is not None
        with Model.from_json(self._model_json) as m, tempfile.TemporaryDirectory(prefix="rover-mdp-copy-") as d:
            path = os.path.join(d, "policy")
            self.save(path, m)
            with open(path, "rb") as f:
                return f.read()

    @property
    def kind(self) -> str:
        """"threshold", "tabular" or "callback"."""
        out = c_int()
        with _Hold(self) as (h,):
            check(lib.rover_policy_kind_get(h, byref(out)))
        return _KIND_NAMES.get(out.value, str(out.value))

    @property
    def n_states(self) -> int:
        """Number of abstract states (0 for a threshold policy)."""
        out = c_size_t()
        with _Hold(self) as (h,):
            check(lib.rover_policy_state_count(h, byref(out)))
        return out.value

    def choose(self, sim: Simulator) -> Choice:
        """The choice this policy makes in the simulator's current state."""
        out = c_int()
        with _Hold(self) as (h,):
            rc = lib.rover_policy_choose(h, _of_type(sim, Simulator, "sim"), byref(out))
        self._raise_pending()
        check(rc)
        return Choice(out.value)

    def thresholds(self) -> List[int]:
        """Lowest importance investigated in each time bin (10: none)."""
        n = max(self.n_states // _lib.IMPORTANCE_LEVELS, 1)
        buf = (c_int32 * n)()
        written = c_size_t()
        with _Hold(self) as (h,):
            check(lib.rover_policy_thresholds(h, buf, n, byref(written)))
        return list(buf[: written.value])

    @property
    def abstraction(self) -> Abstraction:
        """A copy of the policy's abstraction (InvalidArgument for a threshold policy)."""
        out = _new_handle()
        with _Hold(self) as (h,):
            check(lib.rover_policy_abstraction(h, byref(out)))
        return Abstraction._adopt(out)

    def save(self, path: PathLike, model: Model) -> None:
        """Save a threshold or tabular policy as versioned JSON, for ``model``."""
        if not isinstance(model, Model):
            raise TypeError("save(path, model): model must be a rover_mdp.Model")
        with _Hold(self, model) as (h, mh):
            check(lib.rover_policy_save(h, mh, _lib.fspath(path)))

    @staticmethod
    def load(path: PathLike, model: Model, allow_model_mismatch: bool = False) -> "Policy":
        """Load a policy (or the greedy policy of a saved learner); see load_policy()."""
        return load_policy(path, model, allow_model_mismatch)

    def _raise_pending(self) -> None:
        pass

    def __repr__(self) -> str:
        """Shows the kind."""
        if self._h is None:
            return f"<rover_mdp.{type(self).__name__} (closed)>"
        return f"<rover_mdp.{type(self).__name__} kind={self.kind}>"


def _policy_from_file_bytes(model_json: str, data: bytes) -> Policy:
    """A policy loaded from the bytes of its file (copies and unpickling):
    the bytes go to a new file of a private temporary folder (created
    exclusively, never following a link), which the library loads and
    validates as any policy file."""
    if not isinstance(model_json, str) or not isinstance(data, bytes):
        raise TypeError("a pickled rover_mdp.Policy holds the model's JSON (str) and the policy's file (bytes)")
    with Model.from_json(model_json) as m, tempfile.TemporaryDirectory(prefix="rover-mdp-copy-") as d:
        path = os.path.join(d, "policy")
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o600)
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        return load_policy(path, m)


def load_policy(path: PathLike, model: Model, allow_model_mismatch: bool = False) -> Policy:
    """Load a policy saved by Policy.save() or a learner file (its greedy policy).

    A file made for a model with another fingerprint raises MismatchError,
    unless ``allow_model_mismatch`` is true: then it is loaded and the load
    report's message is issued with warnings.warn (ModelMismatchWarning).
    """
    if not isinstance(model, Model):
        raise TypeError("load_policy(path, model): model must be a rover_mdp.Model")
    flags = _lib.LOAD_ALLOW_MODEL_MISMATCH if allow_model_mismatch else 0
    h = _new_handle()
    report = _lib.new_load_report()
    with _Hold(model) as (mh,):
        check(lib.rover_policy_load_ext(byref(h), mh, _lib.fspath(path), flags, byref(report)))
    policy = Policy._from_handle(h, model.to_json())
    if report.model_mismatch:
        warnings.warn(report.message.decode("utf-8", "replace"), ModelMismatchWarning, stacklevel=2)
    return policy


class ThresholdPolicy(Policy):
    """Investigate iff importance >= threshold (0..10; 10 never investigates)."""

    def __init__(self, threshold: int) -> None:
        h = _new_handle()
        check(lib.rover_policy_create_threshold(byref(h), _c_int(threshold, "threshold")))
        self._h = h

    @property
    def threshold(self) -> int:
        """The lowest importance investigated (10: never investigates)."""
        return self.thresholds()[0]

    def __reduce__(self) -> Tuple[Any, ...]:
        """Pickle support: rebuilt from the threshold."""
        return (ThresholdPolicy, (self.threshold,))

    def _copy(self) -> "ThresholdPolicy":
        return ThresholdPolicy(self.threshold)

    def __repr__(self) -> str:
        """Shows the threshold."""
        if self._h is None:
            return "<rover_mdp.ThresholdPolicy (closed)>"
        return f"<rover_mdp.ThresholdPolicy threshold={self.threshold}>"


class TabularPolicy(Policy):
    """One choice (0 leave, 1 investigate) per abstract state of ``abstraction``."""

    def __init__(self, abstraction: Abstraction, choices: Union[Sequence[int], np.ndarray]) -> None:
        if not isinstance(abstraction, Abstraction):
            raise TypeError("TabularPolicy(abstraction, choices): abstraction must be a rover_mdp.Abstraction")
        arr = np.asarray(choices)
        if arr.dtype.kind not in "iub":
            raise TypeError(f"choices must be integers (0 leave, 1 investigate), got dtype {arr.dtype}")
        buf = np.ascontiguousarray(arr.reshape(-1), dtype=np.int32)
        if not np.array_equal(buf, arr.reshape(-1)):
            raise ValueError("choices do not fit in int32")
        h = _new_handle()
        with _Hold(abstraction) as (ah,):
            check(lib.rover_policy_create_tabular(byref(h), ah, buf.ctypes.data_as(_lib.P_I32), buf.size))
        self._h = h

    def _copy(self) -> "TabularPolicy":
        """A new policy of the same abstraction and table (no model needed)."""
        with self.abstraction as a:
            new = TabularPolicy(a, self.table)
        new._model_json = self._model_json
        return new

    @property
    def table(self) -> np.ndarray:
        """The choices per abstract state (int32 NumPy array)."""
        n = self.n_states
        out, ptr = _typed_array(n, np.int32, _lib.P_I32)
        with _Hold(self) as (h,):
            check(lib.rover_policy_table(h, ptr, n))
        return out

    def __repr__(self) -> str:
        """Shows the size and the thresholds."""
        if self._h is None:
            return "<rover_mdp.TabularPolicy (closed)>"
        return f"<rover_mdp.TabularPolicy states={self.n_states} thresholds={self.thresholds()}>"


class _CallbackState:
    __slots__ = ("fn", "error")

    def __init__(self, fn: Callable[[Observation, int], Any]) -> None:
        self.fn = fn
        self.error: Optional[BaseException] = None


def _make_trampoline(state: _CallbackState) -> Callable[..., int]:
    make_obs = Observation._make

    def trampoline(obs: Any, obs_len: int, abstract_state: int, _user_data: Any) -> int:
        if state.error is not None:
            return -1
        try:
            r = operator.index(state.fn(make_obs(obs[:obs_len]), abstract_state))
        except BaseException as exc:  # noqa: B902 - re-raised after the C call returns
            state.error = exc
            return -1
        if -(1 << 31) <= r < (1 << 31):
            return r
        # A value the C int cannot carry would reach the library as another
        # number; report the real one from here instead.
        state.error = CallbackError(
            None, f"the callback policy's function returned {r}, not a Choice (0 or 1)"
        )
        return -1

    return trampoline


class CallbackPolicy(Policy):
    """A policy that calls ``fn(obs, abstract_state)`` for every decision.

    ``obs`` is an :class:`Observation` (a named tuple of the 7 state values)
    and ``abstract_state`` the index under ``abstraction``; ``fn`` returns a
    Choice (0 leave, 1 investigate, or a bool). Any other value makes the
    library stop with CallbackError. An exception raised by ``fn`` stops the
    evaluation and is re-raised, unchanged, by the call that ran it
    (evaluate, compare, choose). Callback policies are always evaluated with
    one thread.
    """

    def __init__(self, abstraction: Abstraction, fn: Callable[[Observation, int], Any]) -> None:
        if not callable(fn):
            raise TypeError("CallbackPolicy(abstraction, fn): fn must be callable")
        if not isinstance(abstraction, Abstraction):
            raise TypeError("CallbackPolicy(abstraction, fn): abstraction must be a rover_mdp.Abstraction")
        self._state = _CallbackState(fn)
        self._cfunc = _lib.POLICY_FN(_make_trampoline(self._state))  # kept alive with the policy
        h = _new_handle()
        with _Hold(abstraction) as (ah,):
            check(lib.rover_policy_create_callback(byref(h), ah, self._cfunc, None))
        self._h = h

    @property
    def fn(self) -> Callable[[Observation, int], Any]:
        """The decision function."""
        return self._state.fn

    _copy_hint = "a callback policy is code, not data: make a new CallbackPolicy(abstraction, fn) where it is needed"

    def _copy(self) -> "CallbackPolicy":
        """A new callback policy of the same abstraction and function."""
        with self.abstraction as a:
            return CallbackPolicy(a, self.fn)

    def __deepcopy__(self, memo: Dict[int, Any]) -> "CallbackPolicy":
        """A new callback policy of the same abstraction and a deep copy of the function."""
        with self.abstraction as a:
            new = CallbackPolicy(a, copy.deepcopy(self.fn, memo))
        memo[id(self)] = new
        return new

    def __reduce__(self) -> Tuple[Any, ...]:
        raise TypeError(_no_copy_message(self))

    def _raise_pending(self) -> None:
        exc = self._state.error
        if exc is not None:
            self._state.error = None
            if hasattr(exc, "add_note"):
                exc.add_note("(raised inside a rover_mdp.CallbackPolicy function)")
            raise exc
