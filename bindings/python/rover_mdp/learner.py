"""The learner: first-visit Monte Carlo control over an abstraction (rover_learner)."""

from __future__ import annotations

import math
import types
import warnings
import ctypes
from ctypes import byref, c_double, c_size_t, c_uint64
from typing import Any, Callable, Dict, List, NamedTuple, Optional, Union

import numpy as np

from . import _lib
from ._common import _double_array, _doubles_in, _Handle, _Hold, _new_handle, _of_type, _typed_array, _u64
from ._lib import check, lib
from .errors import ModelMismatchWarning
from .model import Model, PathLike, _model_or_default
from .policies import Abstraction, Policy, TabularPolicy, _abstraction_or_default

__all__ = ["Progress", "Learner"]


class Progress(NamedTuple):
    """One progress report of Learner.run."""

    episodes_done: int
    """Episodes completed, over all runs."""
    episodes_total: int
    """The episode count this run will reach."""
    mean_return: float
    """Mean return of the learning episodes since the previous report."""
    eval_mean: float
    """Mean return of the greedy policy on the evaluation episodes (NaN without eval_episodes)."""
    new_episodes: int
    """Episodes since the previous report."""


_SETTINGS = ("alpha", "epsilon", "initial_q")

# The algorithms and action sets of rover-mdp/learners.h (experimental:
# every value but "mc" over "macro" is outside the ABI promise, docs/learners.md).
ALGORITHMS = {"mc": 0, "mc-every": 1, "q": 2, "sarsa": 3, "hierarchical": 4}
ACTION_SETS = {"macro": 0, "primitive": 1}
_ALGORITHM_NAMES = {v: k for k, v in ALGORITHMS.items()}
_ACTION_SET_NAMES = {v: k for k, v in ACTION_SETS.items()}
# The experimental learner family declares its own functions, as the solver's does.
_PROTOTYPES = {
    "rover_learner_action_count": (ctypes.c_int, [ctypes.c_void_p, ctypes.POINTER(c_size_t)]),
    "rover_learner_algorithm_name": (ctypes.c_int, [ctypes.c_int, ctypes.POINTER(ctypes.c_char_p)]),
    "rover_learner_algorithm_parse": (ctypes.c_int, [ctypes.c_char_p, ctypes.POINTER(ctypes.c_int)]),
    "rover_learner_warm_start": (ctypes.c_int, [ctypes.c_void_p, ctypes.c_void_p]),
    "rover_learner_high_count": (ctypes.c_int, [ctypes.c_void_p, ctypes.POINTER(c_size_t)]),
    "rover_learner_high": (ctypes.c_int, [ctypes.c_void_p, _lib.P_D, c_size_t]),
    "rover_learner_high_visits": (ctypes.c_int, [ctypes.c_void_p, _lib.P_U64, c_size_t]),
    "rover_learner_warm_start_policy": (ctypes.c_int, [ctypes.c_void_p, ctypes.c_void_p, c_uint64, c_uint64]),
    "rover_learner_set_potential": (ctypes.c_int, [ctypes.c_void_p, ctypes.c_void_p]),
    "rover_learner_potential": (ctypes.c_int, [ctypes.c_void_p, ctypes.c_void_p, ctypes.POINTER(c_double)]),
}
for _name, (_res, _args) in _PROTOTYPES.items():
    _fn = getattr(lib, _name)
    _fn.restype = _res
    _fn.argtypes = _args



class Learner(_Handle):
    """First-visit Monte Carlo control over an abstraction (rover_learner).

    Created with the paper's settings (alpha 0.01, epsilon 0.3, Q = 0);
    ``alpha``, ``epsilon`` and ``initial_q`` are attributes (setting
    ``initial_q`` resets Q and the episode count).

    copy.copy, copy.deepcopy and pickle raise TypeError (docs/python.md,
    "Copies"): save() it and Learner.load() the copy; its policy() copies.
    """

    _destroy = lib.rover_learner_destroy
    # A copy through the learner's file would lose what the file does not
    # hold (the potential, the progress callback), so copies are refused.
    _copy_hint = (
        "save(path) it and Learner.load(path, model) the copy (set_potential again after loading); "
        "its greedy policy() can be copied and pickled"
    )
    _model_json: Optional[str] = None  # the model's parameters, for the policies it makes

    def __init__(
        self,
        model: Optional[Model] = None,
        abstraction: Optional[Abstraction] = None,
        seed: int = 0,
        *,
        alpha: Optional[float] = None,
        epsilon: Optional[float] = None,
        initial_q: Optional[float] = None,
        algorithm: str = "mc",
        actions: str = "macro",
        lambda_: Optional[float] = None,
    ) -> None:
        if algorithm not in ALGORITHMS:
            raise ValueError(f"algorithm = {algorithm!r} is not one of {', '.join(ALGORITHMS)}")
        if actions not in ACTION_SETS:
            raise ValueError(f"actions = {actions!r} is neither 'macro' nor 'primitive'")
        m, tmp_m = _model_or_default(model)
        try:
            model_json = m.to_json()
            a, tmp_a = _abstraction_or_default(abstraction, m)
            try:
                h = _new_handle()
                opts = _lib.LearnerOptions_c()
                check(lib.rover_learner_options_init(byref(opts), _lib.LEARNER_OPTIONS_VERSION))
                opts.seed = _u64(seed)
                opts.algorithm = ALGORITHMS[algorithm]
                opts.actions = ACTION_SETS[actions]
                for name, value in (("alpha", alpha), ("epsilon", epsilon), ("initial_q", initial_q)):
                    if value is not None:
                        setattr(opts, name, float(value))
                with _Hold(m, a) as (mh, ah):
                    opts.abstraction = ah
                    check(lib.rover_learner_create_ext(byref(h), mh, byref(opts)))
            finally:
                if tmp_a is not None:
                    tmp_a.close()
        finally:
            if tmp_m is not None:
                tmp_m.close()
        self._h = h
        self._model_json = model_json
        if lambda_ is not None:
            self.set("lambda", lambda_)

    @property
    def algorithm(self) -> str:
        """The algorithm: "mc", "mc-every", "q", "sarsa" or "hierarchical" (docs/learners.md)."""
        return _ALGORITHM_NAMES[self._options().algorithm]

    @property
    def actions(self) -> str:
        """The action set: "macro" (Q columns: Choice) or "primitive" (Q columns: Action)."""
        return _ACTION_SET_NAMES[self._options().actions]

    @property
    def n_actions(self) -> int:
        """Columns of Q: 2 (macro) or 4 (primitive)."""
        out = c_size_t()
        check(lib.rover_learner_action_count(self._handle(), byref(out)))
        return out.value

    def _options(self) -> Any:
        opts = _lib.LearnerOptions_c()
        check(lib.rover_learner_options_init(byref(opts), _lib.LEARNER_OPTIONS_VERSION))
        check(lib.rover_learner_options_get(self._handle(), byref(opts)))
        return opts

    @classmethod
    def load(cls, path: PathLike, model: Model, allow_model_mismatch: bool = False) -> "Learner":
        """Load a learner saved by save(); a model mismatch is an error unless
        ``allow_model_mismatch`` (then a ModelMismatchWarning is issued)."""
        if not isinstance(model, Model):
            raise TypeError("Learner.load(path, model): model must be a rover_mdp.Model")
        flags = _lib.LOAD_ALLOW_MODEL_MISMATCH if allow_model_mismatch else 0
        h = _new_handle()
        report = _lib.new_load_report()
        with _Hold(model) as (mh,):
            check(lib.rover_learner_load_ext(byref(h), mh, _lib.fspath(path), flags, byref(report)))
        self = cls.__new__(cls)
        self._h = h
        self._model_json = model.to_json()
        if report.model_mismatch:
            warnings.warn(report.message.decode("utf-8", "replace"), ModelMismatchWarning, stacklevel=2)
        return self

    def save(self, path: PathLike) -> None:
        """Save settings, Q, visits, episode count, abstraction and model fingerprint."""
        check(lib.rover_learner_save(self._handle(), _lib.fspath(path)))

    def warm_start(self, source: "Learner") -> None:
        """Set this primitive-action learner's Q from the macro learner ``source``.

        The learner must not have learned yet; both must have the same model
        and abstraction (docs/learners.md, "Warm start", states the mapping).
        Raises InvalidArgument or Mismatch otherwise, with the learner unchanged.
        """
        check(lib.rover_learner_warm_start(self._handle(), _of_type(source, Learner, "Learner.warm_start(source): source")))

    def warm_start_policy(self, policy: Policy, episodes: int = 100000, seed: int = 0) -> None:
        """Set Q by a first-visit Monte Carlo evaluation of ``policy``.

        ``episodes`` days of the policy (world streams (seed, 0 ..
        episodes - 1)); Q of each (state, action) that occurs becomes the
        mean return from its first occurrence on, the others keep their
        value (docs/learners.md, "Warm start from a policy"). Shaped returns
        if a potential is set. The learner must not have learned yet.
        """
        if not isinstance(policy, Policy):
            raise TypeError("Learner.warm_start_policy(policy, ...): policy must be a rover_mdp.Policy")
        with _Hold(policy) as (ph,):
            check(lib.rover_learner_warm_start_policy(self._handle(), ph, _u64(episodes, "episodes"), _u64(seed)))

    def set_potential(self, solver_policy: Optional[Policy]) -> None:
        """Shape the rewards with the values of a solver policy (None: stop shaping).

        Potential-based shaping (docs/learners.md, "Shaping"): each
        decision's reward r becomes r + (Phi(s') - Phi(s)), Phi the solver's
        arrival value of the state's cell, 0 at the day's end. The potential
        is not saved with the learner: set it again after ``Learner.load``.
        """
        if solver_policy is None:
            check(lib.rover_learner_set_potential(self._handle(), None))
            return
        if not isinstance(solver_policy, Policy):
            raise TypeError("Learner.set_potential(solver_policy): expected a rover_mdp.Policy or None")
        with _Hold(solver_policy) as (ph,):
            check(lib.rover_learner_set_potential(self._handle(), ph))

    def potential(self, sim: Any) -> float:
        """Phi of a Simulator's current state (0 once its day is over); InvalidState without a potential."""
        from .simulator import Simulator

        if not isinstance(sim, Simulator):
            raise TypeError("Learner.potential(sim): sim must be a rover_mdp.Simulator")
        out = c_double()
        with _Hold(sim) as (sh,):
            check(lib.rover_learner_potential(self._handle(), sh, byref(out)))
        return out.value

    # -- settings -----------------------------------------------------------
    def get(self, name: str) -> float:
        """Value of a setting ("alpha", "epsilon" or "initial_q")."""
        out = c_double()
        check(lib.rover_learner_get(self._handle(), str(name).encode(), byref(out)))
        return out.value

    def set(self, name: str, value: float) -> None:
        """Change a setting (InvalidArgument if refused; initial_q resets Q)."""
        check(lib.rover_learner_set(self._handle(), str(name).encode(), float(value)))

    @property
    def alpha(self) -> float:
        """Learning rate, in (0, 1]."""
        return self.get("alpha")

    @alpha.setter
    def alpha(self, value: float) -> None:
        self.set("alpha", value)

    @property
    def epsilon(self) -> float:
        """Exploration probability, in [0, 1]."""
        return self.get("epsilon")

    @epsilon.setter
    def epsilon(self, value: float) -> None:
        self.set("epsilon", value)

    @property
    def initial_q(self) -> float:
        """Initial Q value; setting it resets Q and the episode count."""
        return self.get("initial_q")

    @initial_q.setter
    def initial_q(self, value: float) -> None:
        self.set("initial_q", value)

    @property
    def settings(self) -> Dict[str, float]:
        """alpha, epsilon and initial_q as a dict."""
        return {n: self.get(n) for n in _SETTINGS}

    # -- learning -----------------------------------------------------------
    def run(
        self,
        episodes: int,
        progress: Optional[Union[Callable[[Progress], Any], Any]] = None,
        every: Optional[int] = None,
        eval_episodes: int = 0,
    ) -> List[Progress]:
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
        with _Hold(self) as (h,):
            return self._run(h, episodes, progress, every, eval_episodes)

    def _run(self, h: Any, episodes: int, progress: Any, every: Optional[int], eval_episodes: int) -> List[Progress]:
        episodes = _u64(episodes, "episodes")
        reports: List[Progress] = []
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

        state: Dict[str, Any] = {"last": None, "error": None}

        def report(done: int, total: int, mean_return: float, eval_mean: float, _user_data: Any) -> int:
            try:
                last = state["last"]
                new = done - last if last is not None else done - start
                state["last"] = done
                p = Progress(int(done), int(total), mean_return, eval_mean, int(new))
                reports.append(p)
                if bar is not None:
                    bar.update(p.new_episodes)
                    if hasattr(bar, "set_postfix"):
                        # Keyword arguments only, as docs/python.md states: a
                        # bar of the user's own with set_postfix(**kw) works,
                        # and so does tqdm's.
                        if math.isnan(eval_mean):
                            bar.set_postfix(mean_return=round(mean_return, 2))
                        else:
                            bar.set_postfix(mean_return=round(mean_return, 2), eval_mean=round(eval_mean, 2))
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
            lib.rover_learner_set_progress(h, _lib.PROGRESS_FN(0), 0, 0, None)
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
        """Number of abstract states (rows of Q)."""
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
    def q(self) -> np.ndarray:
        """A copy of Q: (n_states, n_actions) float64 array, column a a Choice
        (macro) or an Action (primitive)
        """
        n, w = self.n_states, self.n_actions
        out, ptr = _double_array(w * n)
        check(lib.rover_learner_q(self._handle(), ptr, w * n))
        return out.reshape(n, w)

    @q.setter
    def q(self, values: Any) -> None:
        self.set_q(values)

    def set_q(self, values: Any) -> None:
        """Replace Q (n_states x 2 values, all finite)."""
        keep, ptr, n = _doubles_in(values, "q")
        check(lib.rover_learner_set_q(self._handle(), ptr, n))

    @property
    def visits(self) -> np.ndarray:
        """Updates counted for each Q value (docs/learners.md): (n_states, n_actions) uint64 array."""
        n, w = self.n_states, self.n_actions
        out, ptr = _typed_array(w * n, np.uint64, _lib.P_U64)
        check(lib.rover_learner_visits(self._handle(), ptr, w * n))
        return out.reshape(n, w)

    @property
    def high(self) -> Optional[np.ndarray]:
        """A copy of the hierarchical learner's high-level value H over the
        resource states at arrival (docs/learners.md, "hierarchical"): a
        float64 array indexed (time bin * battery bins + battery bin) *
        storage bins + storage bin; None for the other algorithms."""
        n = c_size_t()
        check(lib.rover_learner_high_count(self._handle(), byref(n)))
        if n.value == 0:
            return None
        out, ptr = _double_array(n.value)
        check(lib.rover_learner_high(self._handle(), ptr, n.value))
        return out

    @property
    def high_visits(self) -> Optional[np.ndarray]:
        """Updates counted for each entry of ``high``: a uint64 array; None for the other algorithms."""
        n = c_size_t()
        check(lib.rover_learner_high_count(self._handle(), byref(n)))
        if n.value == 0:
            return None
        out, ptr = _typed_array(n.value, np.uint64, _lib.P_U64)
        check(lib.rover_learner_high_visits(self._handle(), ptr, n.value))
        return out

    def policy(self) -> Policy:
        """The greedy policy of the current Q (ties go to investigate): a
        TabularPolicy, or for a primitive learner a Policy of kind
        "tabular-primitive" (act on it with rover_mdp.solver.act)."""
        h = _new_handle()
        check(lib.rover_learner_policy(self._handle(), byref(h)))
        policy = Policy._from_handle(h, self._model_json)
        assert isinstance(policy, TabularPolicy) or self.actions == "primitive"
        return policy

    def __repr__(self) -> str:
        """Shows the size, the episodes and the settings."""
        if self._h is None:
            return "<rover_mdp.Learner (closed)>"
        s = self.settings
        return f"<rover_mdp.Learner states={self.n_states} episodes={self.episodes} alpha={s['alpha']} epsilon={s['epsilon']}>"


def _is_plain_callable(obj: Any) -> bool:
    return isinstance(obj, (types.FunctionType, types.MethodType, types.BuiltinFunctionType))
