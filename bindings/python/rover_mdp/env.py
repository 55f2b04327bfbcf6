"""Gymnasium-style environments over the simulator and the batch API.

``RoverEnv`` follows the ``gymnasium.Env`` contract and subclasses it when
gymnasium is importable; ``RoverVectorEnv`` follows ``gymnasium.vector.VectorEnv``
(next-step autoreset) over rover_batch_* and subclasses it when importable.
Neither needs gymnasium.

Seeding (RoverEnv): ``reset(seed=s)`` starts episode (s, 0) of the simulator;
each later ``reset()`` without a seed starts the next episode of the same
seed (s, 1), (s, 2), ... (rover_sim_reset_next). The first reset without any
seed draws s from ``os.urandom``. So the same seed and the same actions give
the same episodes, on every platform. ``options={"episode": k}`` jumps to
episode k of the current seed (or of the seed given with it).

Seeding (RoverVectorEnv): ``reset(seed=s)`` starts sub-environment i at
episode (s + i, 0); a finished sub-environment continues with (s + i, 1),
(s + i, 2), ... The k-th ``reset()`` without a seed after ``reset(seed=s)``
uses the base seed s + k * num_envs, so no stream of the vector env is
reused; the first reset without any seed draws s from ``os.urandom``. Seeds
are taken modulo 2**64.

Info keys: reset() reports "seed" and "episode_index" (the simulator episode
(seed, episode_index) that starts, so it can be replayed); a step that ends
the day (terminated) reports "episode_return" and "episode_length". None of
them is a key a Gymnasium 1.4 wrapper writes ("episode" and "_episode" are
RecordEpisodeStatistics', "final_obs" and "final_info" the vector envs'
same-step autoreset's, "TimeLimit.truncated" the step-API converters'), so
the env runs inside every wrapper and vector env of Gymnasium unchanged.

Time limits: a step cap is Gymnasium's TimeLimit, which gymnasium.make()
applies from the registration or its max_episode_steps argument; the
vector env takes max_episode_steps itself, as Gymnasium's vector envs do,
and truncates on the C batch path (rover_batch_truncate). A truncated step
reports truncated=True and nothing in info, under every path.
"""

from __future__ import annotations

import operator
import os
from ctypes import byref, c_double, c_int, c_size_t, c_void_p, pointer
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import _lib
from ._common import _u64
from .errors import ClosedError, InvalidArgument, StateError
from ._lib import P_U8
from .model import Model
from .policies import Abstraction
from .simulator import Difficulty, Simulator, SimulatorState
from .spaces import HAVE_GYMNASIUM, _gym, batch_space, make_box, make_discrete, make_multi_discrete

__all__ = ["RoverEnv", "RoverVectorEnv", "AUTORESET_NEXT_STEP", "HAVE_GYMNASIUM"]

class _StandinEnv:
    """Minimal stand-in for gymnasium.Env, the base of RoverEnv when gymnasium
    is not installed (Debian has no gymnasium package)."""

    metadata: Dict[str, Any] = {"render_modes": []}
    render_mode: Optional[str] = None
    spec: Any = None
    _np_random: Optional[np.random.Generator] = None
    _np_random_seed: Optional[int] = None

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None) -> Any:
        """Seeds np_random when a seed is given (as gymnasium.Env.reset)."""
        if seed is not None:
            self._np_random = np.random.default_rng(seed)
            self._np_random_seed = seed

    @property
    def np_random(self) -> np.random.Generator:
        """A NumPy generator (seeded by reset(seed=...), else from entropy)."""
        if self._np_random is None:
            self._np_random = np.random.default_rng()
        return self._np_random

    @property
    def unwrapped(self) -> Any:
        """The environment itself (there are no wrappers without gymnasium)."""
        return self

    def close(self) -> None:
        """Nothing to release here."""

    def __enter__(self) -> Any:
        """Use as a context manager: closes on exit."""
        return self

    def __exit__(self, *args: Any) -> None:
        """Close."""
        self.close()


_EnvBase: Any = _StandinEnv
_VectorBase: Any = object
AUTORESET_NEXT_STEP: Any = "next_step"
if HAVE_GYMNASIUM:
    _EnvBase = _gym.Env
    try:
        from gymnasium.vector import VectorEnv as _VectorBase  # type: ignore[import,no-redef]
    except ImportError:  # pragma: no cover
        pass
    try:
        from gymnasium.vector import AutoresetMode as _AutoresetMode  # type: ignore[import]

        AUTORESET_NEXT_STEP = _AutoresetMode.NEXT_STEP
    except ImportError:  # pragma: no cover - gymnasium < 1.1
        pass

_ACTIONS = ("primitive", "macro")
_OBSERVATIONS = ("full", "abstract")
_DIFFICULTY_NAMES = {int(d): d.name.lower() for d in Difficulty}


ModelLike = Union[Model, Mapping[str, float], None]


def _make_model(model: ModelLike, params: Optional[Mapping[str, float]]) -> Model:
    """A private copy of the model, with params applied."""
    if model is None:
        m = Model(params or None)
    elif isinstance(model, Model):
        m = model.copy()
        if params:
            m.update(params)
    elif isinstance(model, dict):
        merged = dict(model)
        merged.update(params or {})
        m = Model(merged)
    else:
        raise TypeError("model must be a rover_mdp.Model, a dict of parameters or None")
    return m


def _obs_bounds(model: Model) -> Tuple[List[float], List[float]]:
    low = [0.0] * _lib.OBS_SIZE
    high = [model.day_length, model.battery_capacity, model.storage_capacity, 2.0, 9.0, 2.0, 1.0]
    k = int(model.candidate_sites)
    if int(model.hidden_difficulty):  # the belief over (easy, medium, hard)
        low += [0.0] * 3
        high += [1.0] * 3
    if k > 1:  # choosing flag, then (importance, difficulty or -1, traverse time) per candidate
        low += [0.0] + [0.0, -1.0, 0.0] * k
        high += [1.0] + [9.0, 2.0, float(model.traverse_time_max)] * k
    return low, high


def _apply_variants(model: Model, candidate_sites: Optional[int], hidden_difficulty: Optional[bool]) -> None:
    """The variant keywords of the environments, over the model's parameters."""
    if candidate_sites is not None:
        model.update({"candidate_sites": operator.index(candidate_sites)})
    if hidden_difficulty is not None:
        model.update({"hidden_difficulty": 1 if hidden_difficulty else 0})


_DEFAULT_CANDIDATE_POLICY: Any = None


def _default_candidate(sim: Simulator) -> int:
    """The library's default candidate (the most important, the lowest index
    among equals) of a choosing simulator: rover_policy_candidate() of a
    policy that does not choose candidates itself (a threshold policy, one
    held for the process) returns it, so the rule stays the library's."""
    global _DEFAULT_CANDIDATE_POLICY
    from . import variants
    from .policies import ThresholdPolicy

    if _DEFAULT_CANDIDATE_POLICY is None:
        _DEFAULT_CANDIDATE_POLICY = ThresholdPolicy(10)
    return variants.policy_candidate(_DEFAULT_CANDIDATE_POLICY, sim)


def _variant_step(sim: Simulator, action: int, macro: bool) -> Tuple[float, bool]:
    """One step of a variant model's environment (RoverEnv's class doc):
    with candidate sites and primitive actions, 4 + k departs or drives to
    candidate k, and 0..3 drive to the default candidate while choosing."""
    from . import variants

    if macro:
        return sim.decide(action)
    if variants.choosing(sim):
        if action >= _lib.ACTION_COUNT:
            pick = action - _lib.ACTION_COUNT
        else:
            pick = _default_candidate(sim)
        return variants.leave_to(sim, pick)
    if action >= _lib.ACTION_COUNT:
        departed, reward, done = c_int(), c_double(), c_int()
        _lib.check(_lib.lib.rover_sim_depart(sim._handle(), byref(departed), byref(reward), byref(done)))
        return reward.value, done.value == 1
    return sim.step(action)


def _variant_obs(sim: Simulator, k: int, hidden: bool, out: np.ndarray) -> None:
    """The full observation of a variant model (RoverEnv's class doc) into out."""
    from . import variants

    sim.observe_array(out[: _lib.OBS_SIZE])
    j = _lib.OBS_SIZE
    if hidden:
        out[j : j + 3] = variants.belief(sim)
        j += 3
    if k > 1:
        out[j:] = 0.0
        if variants.choosing(sim):
            out[j] = 1.0
            flat = [x for c in variants.candidates(sim) for x in c]
            out[j + 1 : j + 1 + len(flat)] = flat


def _check_choice(name: str, value: Any, allowed: Tuple[str, ...]) -> None:
    if value not in allowed:
        raise ValueError(f"{name}={value!r}: expected one of {', '.join(map(repr, allowed))}")


def _bins_of(abstraction: Optional[Abstraction], time_bins: int) -> Tuple[int, int, int, int]:
    if abstraction is None:
        return (time_bins, 1, 1, 1)
    if not isinstance(abstraction, Abstraction):
        raise TypeError("abstraction must be a rover_mdp.Abstraction")
    return abstraction.bins


def _random_seed() -> int:
    return int.from_bytes(os.urandom(8), "little")


def _action_index(action: Any, n: int) -> int:
    """An action as a Python int in [0, n), or the binding's own error: a
    Python or NumPy integer, a bool, or a 0-d integer array is accepted;
    anything else (a float, a string, a 1-element list) is refused."""
    if type(action) is not int:
        if isinstance(action, np.ndarray) and action.shape == () and action.dtype.kind in "iub":
            action = int(action)
        else:
            try:
                action = operator.index(action)
            except TypeError:
                raise InvalidArgument(
                    None, f"action = {action!r} ({type(action).__name__}) is not an integer of Discrete({n})"
                ) from None
    if not 0 <= action < n:
        raise InvalidArgument(None, f"action = {action!r} is outside the action space Discrete({n})")
    return action


class RoverEnv(_EnvBase):
    """The rover day as a Gymnasium environment.

    Args:
        model: a Model (copied), a dict of parameters, or None for the defaults.
        params: parameter values applied over ``model``.
        actions: "primitive" (Discrete(4): 0 leave, 1 picture, 2 spectrometer,
            3 wait) or "macro" (Discrete(2): 0 leave, 1 investigate then leave;
            one step is one decision, rover_sim_decide).
        observation: "full" (Box of 7 float64: time remaining [0, day_length],
            battery [0, battery_capacity], free storage [0, storage_capacity],
            difficulty [0, 2], importance [0, 9], pictures [0, 2],
            spectrometer [0, 1]) or "abstract" (Discrete(n_states): the
            abstract state under ``abstraction``).
        candidate_sites: the model variant with K candidate next sites
            (docs/model.md, "Candidate sites"; None: the model's value). With
            K > 1 and primitive actions the action space is Discrete(4 + K):
            at a site 0..3 are the primitive actions (0 drives to the default
            candidate, the most important) and 4 + k departs, drawing the
            candidates, which the next observation shows; while choosing,
            4 + k drives to candidate k and 0..3 to the default candidate.
            The full observation gains a choosing flag [0, 1] and K x
            (importance [0, 9], difficulty [-1, 2] (-1 hidden), traverse time
            [0, traverse_time_max]), zero while not choosing. Macro actions
            stay Discrete(2) and leave to the default candidate.
        hidden_difficulty: the variant in which the rover sees only a noisy
            indication of the difficulty (docs/model.md, "Hidden difficulty";
            None: the model's value). The difficulty entry then holds the
            indication and the full observation gains the belief
            (p_easy, p_medium, p_hard), each [0, 1], after the first 7.
        time_bins: time bins of the default abstraction (paper: 6).
        abstraction: for observation="abstract", an Abstraction whose bins
            the env uses (it builds its own over its model, so the caller's
            object may be closed); default: ``time_bins`` x importance.
        max_episode_steps: if set, ``truncated`` becomes True once this many
            steps were taken in the episode, exactly as gymnasium's TimeLimit
            (which gymnasium.make applies with ``max_episode_steps=``) does:
            the step's info is the same either way. Prefer
            ``gymnasium.make(env_id, max_episode_steps=N)``.
        render_mode: None or "ansi" (render() returns one line of text).

    ``terminated`` is True when the day is over. Stepping after that raises
    StateError; call reset().
    """

    metadata: Dict[str, Any] = {"render_modes": ["ansi"], "render_fps": 4}


    def __init__(
        self,
        model: ModelLike = None,
        *,
        params: Optional[Mapping[str, float]] = None,
        actions: str = "primitive",
        observation: str = "full",
        time_bins: int = 6,
        abstraction: Optional[Abstraction] = None,
        max_episode_steps: Optional[int] = None,
        render_mode: Optional[str] = None,
        candidate_sites: Optional[int] = None,
        hidden_difficulty: Optional[bool] = None,
    ) -> None:
        _check_choice("actions", actions, _ACTIONS)
        _check_choice("observation", observation, _OBSERVATIONS)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r}: supported modes are {self.metadata['render_modes']}")
        if max_episode_steps is not None:
            max_episode_steps = operator.index(max_episode_steps)
            if max_episode_steps < 1:
                raise ValueError("max_episode_steps must be at least 1")
        self._closed = True
        self._bins = None if observation != "abstract" else _bins_of(abstraction, time_bins)
        self.render_mode = render_mode
        self.actions = actions
        self.observation = observation
        self.max_episode_steps = max_episode_steps
        self.model = _make_model(model, params)
        _apply_variants(self.model, candidate_sites, hidden_difficulty)
        self._k = int(self.model.candidate_sites)
        self._hidden = bool(int(self.model.hidden_difficulty))
        self._variant = self._k > 1 or self._hidden
        self._macro = actions == "macro"
        self._n_actions = _lib.CHOICE_COUNT if self._macro else _lib.ACTION_COUNT
        if self._k > 1 and not self._macro:
            self._n_actions += self._k
        self._abstract = observation == "abstract"
        self.abstraction: Optional[Abstraction] = None
        if self._abstract:
            # The env owns its abstraction: the same bins as the one given, over its own model.
            assert self._bins is not None
            self.abstraction = Abstraction(self.model, *self._bins)
            self.observation_space = make_discrete(self.abstraction.n_states)
        else:
            low, high = _obs_bounds(self.model)
            self.observation_space = make_box(low, high)
        self.action_space = make_discrete(self._n_actions)

        self._sim = Simulator(self.model, 0)
        self._sim_h: Any = None  # set by the first reset()
        self._abs_h = self.abstraction._h if self.abstraction is not None else None
        self._closed = False
        self._seed: Optional[int] = None
        self._episode = 0
        self._elapsed = 0
        # Preallocated outputs of the step path.
        self._reward = c_double()
        self._done = c_int()
        self._index = c_size_t()
        self._reward_p = pointer(self._reward)
        self._done_p = pointer(self._done)
        self._index_p = pointer(self._index)
        if np is not None:
            self._obs = np.zeros(_lib.OBS_SIZE, dtype=np.float64)
            self._obs_p = self._obs.ctypes.data_as(_lib.P_D)
            self._obs_copy = self._obs.copy
        else:
            self._obs = (c_double * _lib.OBS_SIZE)()
            self._obs_p = self._obs
            buf = self._obs
            self._obs_copy = lambda: tuple(buf)
        self._c_act = lib_decide if self._macro else lib_step
        # A ctypes call costs about as much as the step itself, so the mode
        # that has a fused C call (primitive actions, full observation) uses it.
        self._fused = not self._macro and not self._abstract and not self._variant
        self._c_step_observe = _lib.hot.rover_sim_step_observe
        self._c_observe = _lib.hot.rover_sim_observe
        self._c_index = _lib.hot.rover_abstraction_index_sim

    # -- the Gymnasium contract ----------------------------------------------
    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None) -> Tuple[Any, Dict[str, Any]]:
        """Start an episode; returns (observation, info).

        info holds "seed" and "episode_index": the simulator episode (seed,
        episode_index) that this episode is, so it can be replayed. (Not
        "episode": RecordEpisodeStatistics writes its statistics there.) ``seed`` may be any
        integer type (Python or NumPy), as for RoverVectorEnv.
        """
        if self._closed:
            raise ClosedError(None, "this RoverEnv is closed")
        if seed is not None:
            if isinstance(seed, (bool, float)) or not isinstance(seed, (int, np.integer)):
                raise TypeError(f"reset(seed=...) takes an integer, got {type(seed).__name__}")
            seed = _u64(seed)  # a NumPy integer becomes a Python int, as gymnasium's seeding wants
        super().reset(seed=seed)
        episode = None
        if options:
            unknown = set(options) - {"episode"}
            if unknown:
                raise ValueError(f"unknown reset options {sorted(unknown)}; supported: 'episode'")
            episode = _u64(options["episode"], "episode")
        h = self._sim._h
        if seed is not None:
            self._seed, self._episode = _u64(seed), 0 if episode is None else episode
            _lib.check(_lib.hot.rover_sim_reset(h, self._seed, self._episode))
        elif self._seed is None:
            self._seed, self._episode = _random_seed(), 0 if episode is None else episode
            _lib.check(_lib.hot.rover_sim_reset(h, self._seed, self._episode))
        elif episode is not None:
            self._episode = episode
            _lib.check(_lib.hot.rover_sim_reset(h, self._seed, self._episode))
        else:
            _lib.check(_lib.hot.rover_sim_reset_next(h))
            self._episode += 1
        self._sim_h = h  # the step path uses this cached handle; None before the first reset
        self._elapsed = 0
        return self._observe(), {"seed": self._seed, "episode_index": self._episode}


    def step(self, action: Any) -> Tuple[Any, float, bool, bool, Dict[str, Any]]:
        """Apply an action; returns (obs, reward, terminated, truncated, info).

        When the day ends (terminated) info holds "episode_return" and
        "episode_length", as RoverVectorEnv reports them. A truncated step
        (max_episode_steps) reports nothing more, as under gymnasium's
        TimeLimit; RecordEpisodeStatistics gives every episode's return.
        """
        if type(action) is not int or not 0 <= action < self._n_actions:
            action = _action_index(action, self._n_actions)
        h = self._sim_h
        if self._variant:
            if h is None:
                raise StateError(None, "call reset() before step()")
            r, d = _variant_step(self._sim, action, self._macro)
            self._reward.value, self._done.value = r, 1 if d else 0
            obs = self._observe()
        elif self._fused:
            rc = self._c_step_observe(h, action, self._reward_p, self._done_p, self._obs_p, 7)
            if rc:
                self._step_failed(rc)
            obs = self._obs_copy()
        else:
            rc = self._c_act(h, action, self._reward_p, self._done_p)
            if rc:
                self._step_failed(rc)
            if self._abstract:
                self._c_index(self._abs_h, h, self._index_p)
                obs = self._index.value  # type: ignore[assignment]
            else:
                self._c_observe(h, self._obs_p, 7)
                obs = self._obs_copy()
        self._elapsed += 1
        max_steps = self.max_episode_steps
        terminated = self._done.value == 1
        truncated = max_steps is not None and self._elapsed >= max_steps
        info: Dict[str, Any] = {}
        if terminated:
            info = {"episode_return": self._sim.total_reward, "episode_length": self._elapsed}
        return obs, self._reward.value, terminated, truncated, info

    def _step_failed(self, rc: int) -> None:
        if self._closed:
            raise ClosedError(None, "this RoverEnv is closed")
        if self._sim_h is None:
            raise StateError(None, "call reset() before step()")
        _lib.fail(rc)

    def _observe(self) -> Any:
        if self._abstract:
            _lib.check(self._c_index(self._abs_h, self._sim_h, self._index_p))
            return self._index.value
        if self._variant:
            out = np.zeros(self.observation_space.shape, dtype=np.float64)
            _variant_obs(self._sim, self._k, self._hidden, out)
            return out
        _lib.check(self._c_observe(self._sim_h, self._obs_p, 7))
        return self._obs_copy()

    def render(self) -> Optional[str]:  # type: ignore[override]
        """With render_mode="ansi", one line of text describing the state."""
        if self.render_mode != "ansi":
            return None
        if self._closed:
            raise ClosedError(None, "this RoverEnv is closed")
        o = self._sim.observe()
        done = self._sim.done
        text = (
            f"time left {o['time']:6.3f} h | battery {o['battery']:6.3f} Ah | storage {o['storage']} | "
            f"site: {_DIFFICULTY_NAMES.get(int(o['difficulty']), o['difficulty'])}, importance {o['importance']}, "
            f"pictures {o['pictures']}, spectrometer {'yes' if o['spectrometer'] else 'no'} | "
            f"return {self._sim.total_reward:.3f}"
        )
        return text + (" | day over" if done else "")

    def close(self) -> None:
        """Release the simulator. Safe to call more than once."""
        if getattr(self, "_closed", True):
            return
        self._closed = True
        self._sim_h = None
        self._abs_h = None
        self._sim.close()
        if self.abstraction is not None:
            self.abstraction.close()
        self.model.close()

    # -- extras ---------------------------------------------------------------
    @property
    def seed_value(self) -> Optional[int]:
        """Seed of the current episode (None before the first reset)."""
        return self._seed

    @property
    def episode_index(self) -> int:
        """Index of the current episode within its seed."""
        return self._episode

    @property
    def total_reward(self) -> float:
        """Return of the current episode so far."""
        return self._sim.total_reward

    def get_normalized_score(self, episode_return: float) -> Tuple[float, float]:
        """The benchmark's normalised score (low, high) of a mean return in
        this env's action set, as D4RL's envs give it: 0 at the best
        threshold policy, 100 at the optimum, over the optimum's certified
        bracket (rover_mdp.benchmarking, docs/benchmark.md). Default model
        only (MismatchError otherwise)."""
        return _normalized_score(self.model, self.actions, episode_return)

    # -- copies -----------------------------------------------------------------
    def __reduce__(self) -> Tuple[Any, ...]:
        """copy.deepcopy and pickle: the settings, the model's parameters, the
        simulator's saved state (rover_sim_save_state) and the episode
        bookkeeping, so the copy continues exactly as this env would."""
        if self._closed:
            raise ClosedError(None, "this RoverEnv is closed")
        settings = dict(
            model=self.model.to_json(),
            actions=self.actions,
            observation=self.observation,
            bins=self._bins,
            max_episode_steps=self.max_episode_steps,
            render_mode=self.render_mode,
        )
        state = dict(
            sim=self._sim.save_state(),
            started=self._sim_h is not None,
            seed=self._seed,
            episode=self._episode,
            elapsed=self._elapsed,
            np_random=getattr(self, "_np_random", None),
            np_random_seed=getattr(self, "_np_random_seed", None),
            spec=getattr(self, "spec", None),
        )
        return (_rebuild_env, (settings, state))

    def __copy__(self) -> "RoverEnv":
        """Same as copy.deepcopy: an env shares nothing it modifies."""
        fn, args = self.__reduce__()
        return fn(*args)

    def __repr__(self) -> str:
        """Shows the action and observation modes."""
        return f"<RoverEnv actions={self.actions!r} observation={self.observation!r}>"


def _normalized_score(model: Model, actions: str, episode_return: Any) -> Tuple[Any, Any]:
    from .benchmarking import _check_default_model, benchmark_reference, normalized_score

    _check_default_model(model, benchmark_reference())
    if np.ndim(episode_return) == 0:
        return normalized_score(float(episode_return), actions)
    pairs = [normalized_score(float(r), actions) for r in np.ravel(episode_return)]
    shape = np.shape(episode_return)
    return (np.array([p[0] for p in pairs]).reshape(shape), np.array([p[1] for p in pairs]).reshape(shape))


def _rebuild_env(settings: Dict[str, Any], state: Dict[str, Any]) -> RoverEnv:
    with Model.from_json(settings["model"]) as model:
        env = RoverEnv(
            model,
            actions=settings["actions"],
            observation=settings["observation"],
            abstraction=None,
            time_bins=settings["bins"][0] if settings["bins"] else 6,
            max_episode_steps=settings["max_episode_steps"],
            render_mode=settings["render_mode"],
        )
    if settings["bins"] and tuple(settings["bins"]) != env._bins:
        env.abstraction.close()  # type: ignore[union-attr]
        env._bins = tuple(settings["bins"])  # type: ignore[assignment]
        env.abstraction = Abstraction(env.model, *settings["bins"])
        env._abs_h = env.abstraction._h
    env._sim.restore_state(state["sim"])
    if state["started"]:
        env._sim_h = env._sim._h
    env._seed, env._episode, env._elapsed = state["seed"], state["episode"], state["elapsed"]
    if state["np_random"] is not None:
        env._np_random = state["np_random"]
        env._np_random_seed = state["np_random_seed"]
    if state["spec"] is not None:
        env.spec = state["spec"]
    return env


def _batch_truncate() -> Any:
    """rover_batch_truncate (rover-mdp/batch.h, experimental tier), with its
    prototype: the vector env's time limit on the C batch path."""
    fn = _lib.lib.rover_batch_truncate
    fn.restype, fn.argtypes = _PROTOTYPES["rover_batch_truncate"]
    return fn


# The experimental functions this module calls (rover-mdp/batch.h).
_PROTOTYPES = {"rover_batch_truncate": (c_int, [c_void_p, P_U8, c_size_t])}


lib_step = _lib.hot.rover_sim_step
lib_decide = _lib.hot.rover_sim_decide


class RoverVectorEnv(_VectorBase):
    """``num_envs`` rover days stepped by one library call (rover_batch_*).

    reset(seed=s) starts sub-environment i at episode (s + i, 0). step(actions)
    takes an integer array of shape (num_envs,) and returns NumPy arrays
    (obs, rewards, terminated, truncated, info). Autoreset is "next step"
    (metadata["autoreset_mode"]): the step after a sub-environment reported
    terminated resets it, ignores its action and reports reward 0 and its
    new first observation. ``truncated`` is False unless ``max_episode_steps``
    is set: then a sub-environment whose episode reaches that many steps is
    truncated and restarts at the next step, as a terminated one does
    (Gymnasium's vector time limit; gymnasium.make_vec passes the
    registration's or its own max_episode_steps here). When a
    sub-environment terminates, info holds "episode_return" and
    "episode_length" (at the indices of "_episode_return" and
    "_episode_length"); reset's info holds "seed" and "episode_index" with
    their masks.

    Outputs are fresh copies unless ``copy=False`` (then the same
    preallocated arrays are returned and overwritten by the next call).
    Needs NumPy.
    """

    metadata = {"autoreset_mode": AUTORESET_NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int,
        model: ModelLike = None,
        *,
        params: Optional[Mapping[str, float]] = None,
        actions: str = "primitive",
        observation: str = "full",
        time_bins: int = 6,
        abstraction: Optional[Abstraction] = None,
        copy: bool = True,
        max_episode_steps: Optional[int] = None,
        render_mode: Optional[str] = None,
        candidate_sites: Optional[int] = None,
        hidden_difficulty: Optional[bool] = None,
    ) -> None:
        if render_mode is not None:
            raise ValueError("RoverVectorEnv does not render (render_mode must be None)")
        _check_choice("actions", actions, _ACTIONS)
        _check_choice("observation", observation, _OBSERVATIONS)
        n = operator.index(num_envs)
        if not 1 <= n <= _lib.MAX_BATCH:
            raise ValueError(f"num_envs = {n} is outside [1, {_lib.MAX_BATCH}]")
        if max_episode_steps is not None:
            max_episode_steps = operator.index(max_episode_steps)
            if max_episode_steps < 1:
                raise ValueError("max_episode_steps must be at least 1")
        self.max_episode_steps = max_episode_steps
        self._h = None
        self.closed = True
        self.num_envs = n
        self.actions = actions
        self.observation = observation
        self.copy = bool(copy)
        self.render_mode = None
        self.spec = None
        self.model = _make_model(model, params)
        _apply_variants(self.model, candidate_sites, hidden_difficulty)
        self._k = int(self.model.candidate_sites)
        self._hidden = bool(int(self.model.hidden_difficulty))
        self._variant = self._k > 1 or self._hidden
        self._abstract = observation == "abstract"
        self.abstraction = None
        if self._abstract:
            self.abstraction = Abstraction(self.model, *_bins_of(abstraction, time_bins))
            self.single_observation_space = make_discrete(self.abstraction.n_states)
        else:
            low, high = _obs_bounds(self.model)
            self.single_observation_space = make_box(low, high)
        self._n_actions = _lib.CHOICE_COUNT if actions == "macro" else _lib.ACTION_COUNT
        if self._k > 1 and actions != "macro":
            self._n_actions += self._k
        self.single_action_space = make_discrete(self._n_actions)
        self.observation_space = batch_space(self.single_observation_space, n)
        self.action_space = make_multi_discrete([self._n_actions] * n)

        self._sims: Optional[List[Simulator]] = None
        if not self._variant:
            mode = _lib.BATCH_CHOICE if actions == "macro" else _lib.BATCH_PRIMITIVE
            h = c_void_p()
            _lib.check(
                _lib.lib.rover_batch_create(
                    byref(h), self.model._handle(), self.abstraction._handle() if self.abstraction is not None else None, n, mode
                )
            )
            self._h = h
        else:
            # The model variants step one simulator per sub-environment: their
            # choices and belief go through the experimental per-simulator calls.
            self._sims = [Simulator(self.model, 0) for _ in range(n)]
            self._h = self._sims[0]._h
        self.closed = False
        self._len = np.zeros(n, dtype=np.int64)  # steps of each sub-environment's current episode
        self._keep = np.ones(n, dtype=np.bool_)  # False: reset at the next step (next-step autoreset)
        self._pending_any = False
        self._episodes = np.zeros(n, dtype=np.uint64)

        width = _lib.OBS_SIZE if self._abstract else self.single_observation_space.shape[0]
        self._obs = np.zeros((n, width), dtype=np.float64)
        self._abs = np.zeros(n, dtype=np.int64)
        self._rew = np.zeros(n, dtype=np.float64)
        self._term = np.zeros(n, dtype=np.uint8)
        self._ret = np.zeros(n, dtype=np.float64)
        self._trunc = np.zeros(n, dtype=np.bool_)
        self._act = np.zeros(n, dtype=np.int32)
        self._term_bool = self._term.view(np.bool_)
        self._obs_p: Any = None
        self._abs_p: Any = None
        self._out: np.ndarray = self._obs
        if self._abstract:
            self._abs_p = self._abs.ctypes.data_as(_lib.P_I64)
            self._out = self._abs
        else:
            self._obs_p = self._obs.ctypes.data_as(_lib.P_D)
        self._rew_p = self._rew.ctypes.data_as(_lib.P_D)
        self._term_p = self._term.ctypes.data_as(_lib.P_U8)
        self._ret_p = self._ret.ctypes.data_as(_lib.P_D)
        self._act_p = self._act.ctypes.data_as(_lib.P_I32)
        self._c_step = _lib.lib.rover_batch_step
        self._c_truncate = _batch_truncate() if max_episode_steps is not None and self._sims is None else None
        self._trunc_u8 = self._trunc.view(np.uint8)
        self._trunc_p = self._trunc_u8.ctypes.data_as(P_U8)
        self._seed: Optional[int] = None
        self._unseeded_resets = 0

    def reset(  # type: ignore[override]
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[np.ndarray, Dict[str, Any]]:
        """Reset every sub-environment; returns (observations, info)."""
        if self.closed:
            raise ClosedError(None, "this RoverVectorEnv is closed")
        if options:
            raise ValueError(f"unknown reset options {sorted(options)}")
        if seed is not None:
            if not isinstance(seed, (int, np.integer)):
                raise TypeError("RoverVectorEnv.reset(seed=...) takes one integer base seed (sub-env i gets seed + i)")
            self._seed = _u64(seed)
            self._unseeded_resets = 0
            base = self._seed
        elif self._seed is None:
            self._seed = _random_seed()
            self._unseeded_resets = 0
            base = self._seed
        else:
            self._unseeded_resets += 1
            base = (self._seed + self._unseeded_resets * self.num_envs) % (1 << 64)
        n = self.num_envs
        if self._sims is None:
            _lib.check(
                _lib.lib.rover_batch_reset(
                    self._h, base, self._obs_p, n * _lib.OBS_SIZE if self._obs_p else 0, self._abs_p, n if self._abs_p else 0
                )
            )
        else:
            for i, sim in enumerate(self._sims):
                sim.reset((base + i) % (1 << 64), 0)
                self._observe_sim(i)
        self._base_seed = base
        self._len[:] = 0
        self._keep.fill(True)
        self._pending_any = False
        self._episodes[:] = 0
        out = self._out.copy() if self.copy else self._out
        seeds = (np.arange(n, dtype=np.uint64) + np.uint64(base)) if base < (1 << 64) - n else np.array(
            [(base + i) % (1 << 64) for i in range(n)], dtype=np.uint64
        )
        every = np.ones(n, dtype=np.bool_)
        return out, {"seed": seeds, "_seed": every, "episode_index": self._episodes.copy(), "_episode_index": every.copy()}

    @property
    def base_seed(self) -> Optional[int]:
        """Base seed of the last reset (sub-environment i started at episode
        (base_seed + i, 0)); None before the first reset."""
        return getattr(self, "_base_seed", None)

    def _observe_sim(self, i: int) -> None:
        sim = self._sims[i]  # type: ignore[index]
        if self._abstract:
            self._abs[i] = self.abstraction.index_sim(sim)  # type: ignore[union-attr]
        elif self._variant:
            _variant_obs(sim, self._k, self._hidden, self._obs[i])
        else:
            sim.observe_array(self._obs[i])

    def _step_sims(self) -> None:
        """The variants' step: one simulator per sub-environment."""
        macro = self.actions == "macro"
        for i, sim in enumerate(self._sims):  # type: ignore[arg-type]
            if not self._keep[i]:
                sim.reset_next()
                self._episodes[i] += 1
                self._rew[i] = 0.0
                self._term[i] = 0
            else:
                r, d = _variant_step(sim, int(self._act[i]), macro)
                self._rew[i] = r
                self._term[i] = 1 if d else 0
                self._ret[i] = sim.total_reward
            self._observe_sim(i)

    def step(self, actions: Any) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Dict[str, Any]]:
        """Step every sub-environment; returns (obs, rewards, terminated, truncated, info)."""
        act = self._act
        if actions is not act:
            if type(actions) is not np.ndarray:
                actions = np.asarray(actions)
            if actions.shape != act.shape:
                raise InvalidArgument(None, f"actions has shape {actions.shape}; ({self.num_envs},) is needed")
            if actions.dtype != np.int32:
                if actions.dtype.kind not in "iub":
                    raise InvalidArgument(None, f"actions must be integers, got dtype {actions.dtype}")
                if actions.dtype.itemsize >= 4 and (actions.min() < 0 or actions.max() >= self._n_actions):
                    raise InvalidArgument(None, f"actions must lie in [0, {self._n_actions - 1}]")
            np.copyto(act, actions, casting="unsafe")
        if self.closed:
            raise ClosedError(None, "this RoverVectorEnv is closed")
        if self._sims is None:
            rc = self._c_step(
                self._h, self._act_p, self.num_envs, self._obs_p, self._abs_p, self._rew_p, self._term_p, self._ret_p
            )
            if rc:
                if self.closed:
                    raise ClosedError(None, "this RoverVectorEnv is closed")
                _lib.fail(rc)
        else:
            self._step_sims()
        # Episode lengths: a sub-environment reset by this step (next-step
        # autoreset) starts a new episode of length 0; every other one moved.
        # Whole-array ufuncs: boolean indexing costs several times more.
        length = self._len
        np.add(length, 1, out=length)
        if self._pending_any:
            np.multiply(length, self._keep, out=length)
        term = self._term_bool
        trunc = self._trunc
        ended = term
        if self.max_episode_steps is not None:
            # Gymnasium's TimeLimit: truncated once the episode has this many
            # steps (terminated or not); a truncated sub-environment restarts
            # at the next step, as a terminated one does.
            np.greater_equal(length, self.max_episode_steps, out=trunc)
            if trunc.any():
                ended = term | trunc
                if self._c_truncate is not None:
                    _lib.check(self._c_truncate(self._h, self._trunc_p, self.num_envs))
        info: Dict[str, Any] = {}
        if term.any():
            mask = term.copy()
            info = {
                "episode_return": self._ret.copy(),
                "_episode_return": mask,
                "episode_length": length.copy(),
                "_episode_length": mask.copy(),
            }
        if ended.any():
            np.logical_not(ended, out=self._keep)
            self._pending_any = True
        elif self._pending_any:
            self._keep.fill(True)
            self._pending_any = False
        if self.copy:
            return self._out.copy(), self._rew.copy(), term.copy(), trunc.copy(), info
        return self._out, self._rew, term, trunc, info

    @property
    def actions_buffer(self) -> np.ndarray:
        """The preallocated int32 action array: fill it in place and pass it
        to step() to skip the conversion."""
        return self._act

    def close(self, **kwargs: Any) -> None:
        """Release the batch. Safe to call more than once."""
        h = getattr(self, "_h", None)
        if h is None:
            self.closed = True
            return
        self._h = None
        self.closed = True
        if self._sims is None:
            _lib.lib.rover_batch_destroy(h)
        else:
            for sim in self._sims:
                sim.close()
        if self.abstraction is not None:
            self.abstraction.close()
        self.model.close()

    def __del__(self) -> None:
        """Close (the fallback when close() was not called)."""
        try:
            self.close()
        except Exception:  # pragma: no cover
            pass

    def __enter__(self) -> "RoverVectorEnv":
        """Use as a context manager: closes on exit."""
        return self

    def __exit__(self, *args: Any) -> None:
        """Close."""
        self.close()

    @property
    def unwrapped(self) -> "RoverVectorEnv":
        """The environment itself."""
        return self

    def get_normalized_score(self, episode_return: Any) -> Tuple[Any, Any]:
        """As RoverEnv.get_normalized_score; an array of returns gives arrays."""
        return _normalized_score(self.model, self.actions, episode_return)

    def __reduce__(self) -> Tuple[Any, ...]:
        """Refused: the batch keeps its simulators inside the library, with no
        way to save them; copy the single environments (RoverEnv) instead."""
        raise TypeError("a RoverVectorEnv cannot be copied or pickled; RoverEnv can")

    def __repr__(self) -> str:
        """Shows the size and modes."""
        return f"<RoverVectorEnv num_envs={self.num_envs} actions={self.actions!r} observation={self.observation!r}>"
