"""The simulator (rover_sim): one rover day at a time, and its copyable state."""

from __future__ import annotations

from ctypes import byref, c_double, c_int, c_uint32, c_uint64, pointer
from enum import IntEnum
from typing import Any, Dict, NamedTuple, Optional, Tuple, Union, overload

import numpy as np

from . import _lib
from ._common import _INT_MAX, _INT_MIN, _double_array, _Handle, _Hold, _index, _new_handle, _u64
from ._lib import check, lib
from ._lib import hot as _hot
from .errors import InvalidArgument
from .model import Model, _model_or_default

__all__ = ["Action", "Choice", "Difficulty", "OBS_NAMES", "Observation", "Simulator", "SimulatorState"]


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


class Observation(NamedTuple):
    """The full state as passed to a CallbackPolicy function (a tuple,
    indexable in the ROVER_OBS_* order or by name)."""

    time: float
    battery: float
    storage: float
    difficulty: float
    importance: float
    pictures: float
    spectrometer: float


class SimulatorState:
    """A saved simulator (rover_sim_state): state, episode bookkeeping and the
    random stream's position, from :meth:`Simulator.save_state`.

    A plain value: it may be kept after the simulator is closed, compared
    (``==``), pickled, and restored into any simulator of an equal model
    (:meth:`Simulator.restore_state`; another model raises MismatchError).
    """

    __slots__ = ("_c", "_seed", "_episode")

    def __init__(self, data: bytes, seed: int, episode: int) -> None:
        if len(data) != _lib.SIM_STATE_WORDS * 8:
            raise ValueError(f"a SimulatorState is {_lib.SIM_STATE_WORDS * 8} bytes, got {len(data)}")
        self._c = _lib.SimState_c.from_buffer_copy(data)
        self._seed = _u64(seed)
        self._episode = _u64(episode, "episode")

    @property
    def seed(self) -> int:
        """Seed of the saved episode."""
        return self._seed

    @property
    def episode(self) -> int:
        """Index of the saved episode within its seed."""
        return self._episode

    def to_bytes(self) -> bytes:
        """The library's opaque value (ROVER_SIM_STATE_WORDS 64-bit words)."""
        return bytes(self._c)

    def __eq__(self, other: object) -> bool:
        """Same saved value."""
        if not isinstance(other, SimulatorState):
            return NotImplemented
        return self.to_bytes() == other.to_bytes()

    def __hash__(self) -> int:
        """Hash of the saved value."""
        return hash(self.to_bytes())

    def __reduce__(self) -> Tuple[Any, ...]:
        """Pickle support (the value is validated again when restored)."""
        return (SimulatorState, (self.to_bytes(), self.seed, self.episode))

    def __repr__(self) -> str:
        """Shows the episode."""
        return f"<rover_mdp.SimulatorState seed={self.seed} episode={self.episode}>"


class Simulator(_Handle):
    """One rover day at a time (rover_sim).

    ``Simulator(model, seed)`` starts at episode 0 of ``seed``; episode ``e``
    of seed ``s`` always draws the same random numbers. The simulator copies
    the model's parameters. A simulator must be used (and closed) by one
    thread at a time.

    Copying: :meth:`clone` (also ``copy.copy`` and ``copy.deepcopy``) gives an
    independent simulator that continues exactly as this one would;
    :meth:`save_state` / :meth:`restore_state` save and restore the whole
    simulator, random stream included, for planners that branch; ``pickle``
    stores the model's parameters and the saved state.
    """

    _destroy = lib.rover_sim_destroy

    def __init__(self, model: Optional[Model] = None, seed: int = 0) -> None:
        m, tmp = _model_or_default(model)
        try:
            seed = _u64(seed)
            h = _new_handle()
            with _Hold(m) as (mh,):
                check(lib.rover_sim_create(byref(h), mh, seed))
            model_json = m.to_json()
        finally:
            if tmp is not None:
                tmp.close()
        self._setup(h, seed, 0, model_json)

    def _setup(self, h: Any, seed: int, episode: int, model_json: str) -> None:
        self._h = h
        self._seed = seed
        self._episode = episode
        self._model_json = model_json  # for pickling: the C API keeps the model private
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

    @property
    def model(self) -> Model:
        """A copy of the simulator's model (a new object on each access)."""
        return Model.from_json(self._model_json)

    def reset(self, seed: Optional[int] = None, episode: int = 0) -> None:
        """Start episode ``episode`` of ``seed`` (default: the current seed)."""
        seed = self._seed if seed is None else _u64(seed)
        episode = _u64(episode, "episode")
        check(lib.rover_sim_reset(self._handle(), seed, episode))
        self._seed, self._episode = seed, episode

    def reset_next(self) -> None:
        """Start the next episode of the current seed."""
        check(lib.rover_sim_reset_next(self._handle()))
        self._episode += 1

    def step(self, action: int) -> Tuple[float, bool]:
        """Apply a primitive action; returns (reward, done)."""
        if type(action) is not int:
            action = _index(action, "action")
        if not _INT_MIN <= action <= _INT_MAX:  # ctypes would truncate it to a C int
            raise InvalidArgument(None, f"action = {action} is not a rover_action (0 leave, 1 picture, 2 spectrometer, 3 wait)")
        rc = _hot.rover_sim_step(self._h, action, self._reward_p, self._done_p)
        if rc:
            self._closed_check_after_error(rc)
        return self._reward.value, bool(self._done.value)

    def investigate(self) -> Tuple[float, bool, int]:
        """Run the investigate macro; returns (reward, done, primitive steps)."""
        rc = lib.rover_sim_investigate(self._h, self._reward_p, self._done_p, byref(self._steps))
        if rc:
            self._closed_check_after_error(rc)
        return self._reward.value, bool(self._done.value), self._steps.value

    def decide(self, choice: int) -> Tuple[float, bool]:
        """Take one decision of the two-action view; returns (reward, done)."""
        if type(choice) is not int:
            choice = _index(choice, "choice")
        if not _INT_MIN <= choice <= _INT_MAX:
            raise InvalidArgument(None, f"choice = {choice} is not a rover_choice (0 leave, 1 investigate)")
        rc = _hot.rover_sim_decide(self._h, choice, self._reward_p, self._done_p)
        if rc:
            self._closed_check_after_error(rc)
        return self._reward.value, bool(self._done.value)

    @overload
    def observe(self) -> Dict[str, Union[int, float]]: ...

    @overload
    def observe(self, as_array: bool) -> Any: ...

    def observe(self, as_array: bool = False) -> Any:
        """The full state: a dict keyed by OBS_NAMES, or with ``as_array=True``
        a float64 NumPy array in the ROVER_OBS_* order."""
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

    def observe_array(self, out: Optional[np.ndarray] = None) -> np.ndarray:
        """The full state as 7 float64 values; writes into ``out`` if given (a
        contiguous float64 NumPy array of at least 7 values)."""
        if out is None:
            out, ptr = _double_array(_lib.OBS_SIZE)
        elif isinstance(out, np.ndarray):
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

    # -- copies (rover_sim_clone, rover_sim_save_state, rover_sim_restore_state)
    def clone(self) -> "Simulator":
        """An independent simulator that continues exactly as this one would
        (same model, state, episode and random stream position)."""
        h = _new_handle()
        check(lib.rover_sim_clone(byref(h), self._handle()))
        other = Simulator.__new__(Simulator)
        other._setup(h, self._seed, self._episode, self._model_json)
        return other

    def __copy__(self) -> "Simulator":
        """Same as clone(): a simulator shares nothing it modifies."""
        return self.clone()

    def __deepcopy__(self, memo: Dict[int, Any]) -> "Simulator":
        """Same as clone()."""
        return self.clone()

    def save_state(self) -> SimulatorState:
        """The whole simulator as a value (see :class:`SimulatorState`)."""
        out = _lib.SimState_c()
        check(lib.rover_sim_save_state(self._handle(), byref(out)))
        return SimulatorState(bytes(out), self._seed, self._episode)

    def restore_state(self, state: SimulatorState) -> None:
        """Put the simulator back where ``state`` was saved (InvalidArgument
        for an altered value, MismatchError for one of another model)."""
        if not isinstance(state, SimulatorState):
            raise TypeError("restore_state(state): state must be a rover_mdp.SimulatorState from save_state()")
        check(lib.rover_sim_restore_state(self._handle(), byref(state._c)))
        self._seed, self._episode = state.seed, state.episode

    def reseed(self, seed: int, episode: int = 0) -> None:
        """Give the simulator a fresh random stream, the start of episode
        ``episode`` of ``seed``, without changing its state (rover_sim_reseed).
        A restored state replays the future it was saved with; a planner that
        samples futures restores and then reseeds once per rollout."""
        seed, episode = _u64(seed), _u64(episode, "episode")
        check(lib.rover_sim_reseed(self._handle(), seed, episode))
        self._seed, self._episode = seed, episode

    def __reduce__(self) -> Tuple[Any, ...]:
        """Pickle support: the model's parameters and the saved state."""
        return (_unpickle_simulator, (self._model_json, self.save_state()))

    def __repr__(self) -> str:
        """Shows the seed and episode."""
        if self._h is None:
            return "<rover_mdp.Simulator (closed)>"
        return f"<rover_mdp.Simulator seed={self._seed} episode={self._episode}>"


def _unpickle_simulator(model_json: str, state: SimulatorState) -> Simulator:
    with Model.from_json(model_json) as m:
        sim = Simulator(m, state.seed)
    sim.restore_state(state)
    return sim
