"""The solver (experimental tier of the C API, rover-mdp/solver.h): dynamic
programming of the full model over (time, battery) cells, with a certified
upper bound on the optimal value and a greedy policy (docs/solver.md).

    >>> import rover_mdp as rm
    >>> s = rm.Solver(rm.Model(), actions="macro", time_step=0.0625, battery_step=0.2)
    >>> s.run()
    >>> s.upper, s.lower(episodes=10000, seed=1).mean
    >>> V = s.value()          # NumPy array (time cells, battery cells, storage levels)
    >>> P = s.policy_table()   # NumPy array, see Solver.policy_table

The ctypes prototypes of the solver's functions live here, so that the
experimental family stays out of the stable binding's table.
"""

from ctypes import CFUNCTYPE, POINTER, Structure, byref, c_double, c_int, c_size_t, c_uint, c_uint8, c_uint32
from ctypes import c_char_p, c_uint64, c_void_p, cast
from typing import Any, Optional

from . import _lib
from ._lib import check, lib
import numpy as np

from . import policies as _policies
from ._common import _float, _Handle, _Hold, _of_type, _u32, _u64
from .evaluation import Summary
from .model import Model
from .policies import Policy
from .simulator import Simulator

OPTIONS_VERSION = 2
MACRO = 0
PRIMITIVE = 1
POLICY_SOLVER = 3
_ACTIONS = {"macro": MACRO, "primitive": PRIMITIVE}


class SolverOptions_c(Structure):
    """struct rover_solver_options (solver.h)."""

    _fields_ = [
        ("version", c_uint),
        ("actions", c_int),
        ("time_step", c_double),
        ("battery_step", c_double),
        ("threads", c_uint32),
        ("memory_limit", c_uint64),
        ("belief_runs", c_uint32),  # version 2
    ]


_PROGRESS = CFUNCTYPE(c_int, c_double, c_void_p)
_P_OPTS = POINTER(SolverOptions_c)
_PROTOTYPES = {
    "rover_solver_options_init": (c_int, [_P_OPTS, c_uint]),
    "rover_solver_create": (c_int, [POINTER(c_void_p), c_void_p, _P_OPTS]),
    "rover_solver_destroy": (None, [c_void_p]),
    "rover_solver_memory_estimate": (c_int, [c_void_p, _P_OPTS, POINTER(c_uint64)]),
    "rover_solver_run": (c_int, [c_void_p, _PROGRESS, c_void_p]),
    "rover_solver_upper": (c_int, [c_void_p, POINTER(c_double)]),
    "rover_solver_lower": (c_int, [c_void_p, c_uint64, c_uint64, c_uint32, POINTER(_lib.Summary_c)]),
    "rover_solver_bracket": (c_int, [c_void_p, POINTER(c_double), POINTER(_lib.Summary_c)]),
    "rover_solver_policy": (c_int, [c_void_p, POINTER(c_void_p)]),
    "rover_solver_set_lookahead": (c_int, [c_void_p, c_double, c_double]),
    "rover_solver_lookahead_policy": (c_int, [c_void_p, POINTER(c_void_p)]),
    "rover_solver_lookahead_stats": (c_int, [c_void_p, POINTER(c_double), POINTER(c_uint64), POINTER(c_double)]),
    "rover_solver_grid": (c_int, [c_void_p, POINTER(c_uint32)]),
    "rover_solver_value": (c_int, [c_void_p, POINTER(c_double), c_size_t]),
    "rover_solver_policy_table": (c_int, [c_void_p, POINTER(c_uint8), c_size_t]),
    "rover_solver_stats": (c_int, [c_void_p, POINTER(c_double), POINTER(c_uint64)]),
    "rover_solver_export": (c_int, [c_void_p, c_char_p]),
    "rover_solver_options_preset": (c_int, [c_void_p, c_int]),
    "rover_solver_check_save": (c_int, [c_void_p]),
    "rover_policy_act": (c_int, [c_void_p, c_void_p, POINTER(c_int)]),
    "rover_policy_action_set": (c_int, [c_void_p, POINTER(c_int)]),
    "rover_policy_solver_grid": (c_int, [c_void_p, POINTER(c_double), POINTER(c_uint32), POINTER(c_double)]),
}
for _name, (_res, _args) in _PROTOTYPES.items():
    _fn = getattr(lib, _name)
    _fn.restype = _res
    _fn.argtypes = _args


_PRECISIONS = {"default": 0, "fine": 1}


def _options(actions, time_step, battery_step, threads, memory_limit, belief_runs=None, precision="default"):
    if not isinstance(actions, str) or actions not in _ACTIONS:
        raise ValueError(f"actions = {actions!r} is neither 'macro' nor 'primitive'")
    if not isinstance(precision, str) or precision not in _PRECISIONS:
        raise ValueError(f"precision = {precision!r} is neither 'default' nor 'fine'")
    o = SolverOptions_c()
    check(lib.rover_solver_options_init(byref(o), OPTIONS_VERSION))
    o.actions = _ACTIONS[actions]
    # The preset's grid for the action set; a step given overrides it.
    check(lib.rover_solver_options_preset(byref(o), _PRECISIONS[precision]))
    if time_step is not None:
        o.time_step = _float(time_step, "time_step")
    if battery_step is not None:
        o.battery_step = _float(battery_step, "battery_step")
    o.threads = _u32(threads, "threads")
    if memory_limit is not None:
        o.memory_limit = _u64(memory_limit, "memory_limit")
    if belief_runs is not None:
        o.belief_runs = _u32(belief_runs, "belief_runs")
    return o


def memory_estimate(model, actions="primitive", time_step=None, battery_step=None, precision="default"):
    """Bytes a solve with these steps would allocate (nothing is allocated).

    The steps default to the preset's grid (``precision``: "default" or "fine").
    """
    o = _options(actions, time_step, battery_step, 0, None, precision=precision)
    out = c_uint64()
    _of_type(model, Model, "memory_estimate(model, ...): model")
    with _Hold(model) as (mh,):
        check(lib.rover_solver_memory_estimate(mh, byref(o), byref(out)))
    return out.value


class Solver(_Handle):
    """A solver of the full model for one action set ("macro" or "primitive").

    The grid is a preset's (``precision``: "default", 1/32 h x 0.1 Ah, or
    "fine", docs/solver.md "Presets") unless ``time_step`` or
    ``battery_step`` is given, which overrides that step.
    The grid is refused at construction (LimitError, with the estimate) if
    it would need more than ``memory_limit`` bytes, and (InvalidArgument) if
    a step is not positive and finite or the time step is longer than the
    model's shortest action duration. Integer options are checked against
    their C types (``threads`` and ``belief_runs`` uint32_t,
    ``memory_limit`` uint64_t): a bool, a float or a value outside the
    range is refused, never wrapped.

    A Solver cannot be copied or pickled (copy.copy, copy.deepcopy and
    pickle raise TypeError): its policy() can.
    """

    _destroy = lib.rover_solver_destroy
    _copy_hint = "solve again for a second one; its policy() can be copied, pickled and saved"

    def __init__(self, model, actions="primitive", time_step=None, battery_step=None, threads=0,
                 memory_limit=None, belief_runs=None, precision="default"):
        _of_type(model, Model, "Solver(model, ...): model")
        o = _options(actions, time_step, battery_step, threads, memory_limit, belief_runs, precision)
        model_json = model.to_json()
        h = c_void_p()
        with _Hold(model) as (mh,):
            check(lib.rover_solver_create(byref(h), mh, byref(o)))
        self._h = h
        self.actions = actions
        self._model_json = model_json  # for the policies it makes (copies and pickles go through their file)

    def close(self):
        """Release the solver now (policies obtained from it stay valid)."""
        super().close()

    def run(self, progress=None):
        """Solve. ``progress(fraction)`` is called after each time slice; a true
        return value cancels (Cancelled is raised, the earlier solution stays)."""
        errors = []

        def cb(fraction, _user):
            try:
                return 1 if progress(fraction) else 0
            except BaseException as exc:  # re-raised below, after the library returns
                errors.append(exc)
                return 1

        fn = _PROGRESS(cb) if progress is not None else cast(0, _PROGRESS)
        rc = lib.rover_solver_run(self._handle(), fn, None)
        if errors:
            raise errors[0]
        check(rc)

    @property
    def upper(self) -> float:
        """The certified upper bound on the optimal value of the start state."""
        out = c_double()
        check(lib.rover_solver_upper(self._handle(), byref(out)))
        return out.value

    def lower(self, episodes: int = 100000, seed: int = 2501, threads: int = 0) -> Summary:
        """The lower bound: the lookahead policy (where it covers the model,
        else the stored-choice policy) simulated for ``episodes`` episodes.
        Seed 2501 is reserved for the lower bounds of the docs."""
        s = _lib.Summary_c()
        episodes, seed, threads = _u64(episodes, "episodes"), _u64(seed), _u32(threads, "threads")
        check(lib.rover_solver_lower(self._handle(), episodes, seed, threads, byref(s)))
        return Summary._from_c(s)

    def bracket(self):
        """(upper, lower Summary) of the last lower() call."""
        u = c_double()
        s = _lib.Summary_c()
        check(lib.rover_solver_bracket(self._handle(), byref(u), byref(s)))
        return u.value, Summary._from_c(s)

    def policy(self) -> Policy:
        """The greedy policy as an ordinary Policy (evaluate, compare, save, load)."""
        h = c_void_p()
        check(lib.rover_solver_policy(self._handle(), byref(h)))
        return Policy._from_handle(h, self._model_json)

    def set_lookahead(self, time_step: float = 0.0, battery_step: float = 0.0) -> None:
        """The node spacing of the lookahead policy's value pass (0: the default,
        the action set's or the solve's step, whichever is longer)."""
        check(lib.rover_solver_set_lookahead(self._handle(), float(time_step), float(battery_step)))

    def lookahead_policy(self) -> Policy:
        """The lookahead policy as a Policy (evaluate, compare, simulate; not savable).
        Runs the value pass first if needed."""
        h = c_void_p()
        check(lib.rover_solver_lookahead_policy(self._handle(), byref(h)))
        return Policy._from_handle(h)

    @property
    def lookahead_stats(self):
        """(seconds of the value pass, bytes of its table, (time step, battery step));
        StateError before the pass has run."""
        sec = c_double()
        mem = c_uint64()
        steps = (c_double * 2)()
        check(lib.rover_solver_lookahead_stats(self._handle(), byref(sec), byref(mem), steps))
        return sec.value, mem.value, (steps[0], steps[1])

    @property
    def grid(self):
        """(time cells, battery cells, storage levels, local states per cell)."""
        dims = (c_uint32 * 4)()
        check(lib.rover_solver_grid(self._handle(), dims))
        return tuple(dims)

    @property
    def stats(self):
        """(seconds of the last solve, bytes it allocated)."""
        sec = c_double()
        mem = c_uint64()
        check(lib.rover_solver_stats(self._handle(), byref(sec), byref(mem)))
        return sec.value, mem.value

    def value(self):
        """The upper bound on the value at arrival at a site (before its type is
        drawn), per cell: shape (time cells, battery cells, storage levels).
        Time cell k holds the time remaining in (k h, (k+1) h]; battery cell j
        the battery in [j a, (j+1) a). A nested list without NumPy."""
        nt, nb, ns, _ = self.grid
        n = nt * nb * ns
        if np is not None:
            a = np.empty(n, dtype=np.float64)
            check(lib.rover_solver_value(self._handle(), a.ctypes.data_as(POINTER(c_double)), n))
            return a.reshape(nt, nb, ns)
        buf = (c_double * n)()
        check(lib.rover_solver_value(self._handle(), buf, n))
        flat = list(buf)
        return [[flat[(k * nb + j) * ns:(k * nb + j + 1) * ns] for j in range(nb)] for k in range(nt)]

    def check_save(self):
        """Raise LimitError (with the size) if this grid's policy file cannot
        fit the file size limit whatever its policy; callable before run()."""
        check(lib.rover_solver_check_save(self._handle()))

    def export(self, path):
        """Write the grid's optimistic MDP as sparse text (primitive set; docs/solver.md)."""
        check(lib.rover_solver_export(self._handle(), _lib.fspath(path)))

    def policy_table(self):
        """The greedy policy, per cell and local state. Primitive: a rover
        action (0 leave, 1 picture, 2 spectrometer, 3 wait) of shape (time,
        battery, storage, pictures 3, spectrometer 2, difficulty 3, importance
        10). Macro: a choice (0 leave, 1 investigate) on arrival, of shape
        (time, battery, storage, difficulty 3, importance 10). With the
        difficulty hidden, the difficulty axis holds the belief states
        (docs/solver.md, "Hidden difficulty"): 3 N + 3 primitive, 6 arrival
        choices macro. Needs NumPy."""
        if np is None:
            raise RuntimeError("policy_table() needs NumPy")
        nt, nb, ns, nl = self.grid
        a = np.empty(nt * nb * ns * nl, dtype=np.uint8)
        check(lib.rover_solver_policy_table(self._handle(), a.ctypes.data_as(POINTER(c_uint8)), a.size))
        # Primitive tables have 180 (N + 1) local states, macro ones 30 or 60.
        tail = (3, 2, nl // 60, 10) if nl % 180 == 0 else (nl // 10, 10)
        return a.reshape((nt, nb, ns) + tail)


def policy_grid(policy):
    """(time step, battery step, (time cells, battery cells, storage levels, locals), upper) of a solver policy."""
    steps = (c_double * 2)()
    dims = (c_uint32 * 4)()
    up = c_double()
    check(lib.rover_policy_solver_grid(_of_type(policy, Policy, "policy_grid(policy): policy"), steps, dims, byref(up)))
    return steps[0], steps[1], tuple(dims), up.value


def act(policy: Policy, sim: Any) -> int:
    """The primitive action (rover_mdp.Action value) ``policy`` takes in ``sim``'s state."""
    out = c_int()
    ph = _of_type(policy, Policy, "act(policy, sim): policy")
    check(lib.rover_policy_act(ph, _of_type(sim, Simulator, "act(policy, sim): sim"), byref(out)))
    return out.value


# Policy.kind names the solver kind too (the table is the policies module's;
# the kind is this family's).
_policies._KIND_NAMES.setdefault(POLICY_SOLVER, "solver")
