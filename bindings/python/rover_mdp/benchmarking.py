"""The benchmark protocol (docs/benchmark.md; experimental tier of the C API,
rover-mdp/benchmark.h): a policy of the default model scored on episodes
reserved for evaluation, normalised between two published references.

    >>> import rover_mdp as rm
    >>> r = rm.benchmark(rm.ThresholdPolicy(3))            # a library policy
    >>> r.mean, r.se, r.ci95, r.score                        # score: (low, high)
    >>> r = rm.benchmark(lambda obs: (obs[:, 4] >= 3).astype(int), actions="macro")

The episodes: ``STREAMS`` streams, the seeds ``SEED + i``, each run from its
episode 0 for episodes / STREAMS episodes; episode k of stream i is episode
(SEED + i, k) of a Simulator. ``rover-mdp learn`` refuses these seeds. A
library policy runs in rover_benchmark_evaluate; a callable receives the
batched observations of a RoverVectorEnv of STREAMS sub-environments reset
with seed SEED (the same episodes) and returns one action per row. Both
give the returns in the same order, so a callable that acts as a library
policy gets the same mean to the last bit.

The normalised score is 100 (mean - zero) / (V* - zero), where zero is the
best threshold policy's mean on these episodes and V* the optimum of the
action set, known to lie in the solver's certified bracket [lower, upper]:
the score is therefore the interval of the values it takes over that
bracket. The figures come from benchmark_reference.json (beside this
module; scripts/benchmark_reference.sh regenerates it).
"""

from __future__ import annotations

import json
import os
from ctypes import POINTER, byref, c_int, c_size_t, c_uint32, c_uint64, c_void_p
from dataclasses import dataclass
from typing import Any, Callable, Dict, Mapping, Optional, Tuple, Union

import numpy as np

from . import _lib
from ._common import _Hold, _double_array, _u32, _u64
from ._lib import check, lib
from .errors import MismatchError
from .evaluation import Summary, summarize
from .model import Model
from .policies import CallbackPolicy, Policy

__all__ = [
    "SEED",
    "STREAMS",
    "BenchmarkResult",
    "benchmark",
    "benchmark_reference",
    "normalized_score",
    "seed_is_reserved",
]

_PROTOTYPES = {
    "rover_benchmark_seeds": (c_int, [POINTER(c_uint64), POINTER(c_uint32)]),
    "rover_benchmark_reserved": (c_int, [c_uint64, POINTER(c_int)]),
    "rover_benchmark_evaluate": (
        c_int,
        [c_void_p, c_void_p, c_uint64, c_uint32, POINTER(_lib.Summary_c), _lib.P_D, c_size_t],
    ),
}
for _name, (_res, _args) in _PROTOTYPES.items():
    _fn = getattr(lib, _name)
    _fn.restype = _res
    _fn.argtypes = _args


def _seeds() -> Tuple[int, int]:
    first, count = c_uint64(), c_uint32()
    check(lib.rover_benchmark_seeds(byref(first), byref(count)))
    return first.value, count.value


SEED, STREAMS = _seeds()
"""The first reserved seed and the number of reserved seeds (streams), as
the library defines them (ROVER_BENCHMARK_SEED, ROVER_BENCHMARK_STREAMS)."""

REFERENCE_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "benchmark_reference.json")


def seed_is_reserved(seed: int) -> bool:
    """Whether ``seed`` is one of the reserved evaluation seeds."""
    out = c_int()
    check(lib.rover_benchmark_reserved(_u64(seed, "seed"), byref(out)))
    return out.value == 1


_REFERENCE_CACHE: Dict[str, Dict[str, Any]] = {}


def benchmark_reference(path: Optional[str] = None) -> Dict[str, Any]:
    """The reference figures: ``path``, else $ROVER_MDP_BENCHMARK_REFERENCE,
    else the file shipped with this package (the same file `rover-mdp
    benchmark` reads where it is installed)."""
    path = path or os.environ.get("ROVER_MDP_BENCHMARK_REFERENCE") or REFERENCE_FILE
    if path not in _REFERENCE_CACHE:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
        if not isinstance(doc, dict) or doc.get("format") != "rover-mdp-benchmark-reference":
            raise ValueError(f"{path} is not a rover-mdp-benchmark-reference JSON file")
        if doc.get("version") != 1:
            raise ValueError(f"{path} has version {doc.get('version')!r}; this binding reads version 1")
        _REFERENCE_CACHE[path] = doc
    return _REFERENCE_CACHE[path]


def _check_default_model(model: Optional[Model], doc: Mapping[str, Any]) -> None:
    """The scores are the default model's: refuse another model."""
    with Model() as default:
        want = default.fingerprint
    have = want if model is None else model.fingerprint
    ref = int(str(doc["model_fingerprint"]), 16)
    if have != ref or want != ref:
        raise MismatchError(
            None,
            f"the benchmark's reference figures are for the model of fingerprint {doc['model_fingerprint']}; "
            f"this model's is {have:016x} (scores exist for the default model only)",
        )


def normalized_score(
    episode_return: float, actions: str = "macro", *, reference: Optional[str] = None
) -> Tuple[float, float]:
    """The normalised score (low, high) of a mean return in the ``actions``
    set ("macro" or "primitive"): 0 at the best threshold policy, 100 at the
    optimum, over the optimum's certified bracket."""
    if actions not in ("macro", "primitive"):
        raise ValueError(f"actions={actions!r}: expected 'macro' or 'primitive'")
    doc = benchmark_reference(reference)
    zero = float(doc["zero"]["mean"])
    opt = doc["optimum"][actions]
    lower, upper = float(opt["lower"]), float(opt["upper"])
    a = 100.0 * (float(episode_return) - zero) / (upper - zero)
    b = 100.0 * (float(episode_return) - zero) / (lower - zero)
    return (min(a, b), max(a, b))


@dataclass(frozen=True)
class BenchmarkResult:
    """A benchmark run: the statistics of the returns, the 95% interval of
    the mean, and the normalised score's interval (None without reference)."""

    summary: Summary
    actions: str
    ci95: Tuple[float, float]
    score: Optional[Tuple[float, float]]
    returns: np.ndarray

    @property
    def mean(self) -> float:
        """Mean return."""
        return self.summary.mean

    @property
    def se(self) -> float:
        """Standard error of the mean."""
        return self.summary.se

    @property
    def episodes(self) -> int:
        """Number of episodes."""
        return self.summary.episodes


def _episodes_per_stream(episodes: int) -> int:
    episodes = _u64(episodes, "episodes")
    if episodes == 0 or episodes % STREAMS:
        raise ValueError(f"episodes = {episodes} is not a positive multiple of {STREAMS} (the reserved streams)")
    return episodes // STREAMS


def _action_set_of(policy: Policy) -> str:
    from . import solver  # noqa: F401  (declares rover_policy_action_set)

    out = c_int()
    with _Hold(policy) as (ph,):
        check(lib.rover_policy_action_set(ph, byref(out)))
    return "primitive" if out.value == 1 else "macro"


def _run_policy(policy: Policy, episodes: int, threads: int) -> Tuple[np.ndarray, Summary]:
    buf, ptr = _double_array(episodes)
    out = _lib.Summary_c()
    t = 1 if isinstance(policy, CallbackPolicy) else _u32(threads, "threads")
    with Model() as m, _Hold(m, policy) as (mh, ph):
        rc = lib.rover_benchmark_evaluate(mh, ph, episodes, t, byref(out), ptr, episodes)
    policy._raise_pending()
    check(rc)
    return buf, Summary._from_c(out)


def _run_callable(fn: Callable[[np.ndarray], Any], actions: str, per_stream: int, env_kwargs: Mapping[str, Any]) -> np.ndarray:
    """The callable on a RoverVectorEnv of STREAMS sub-environments reset
    with SEED: sub-environment i runs the episodes (SEED + i, k)."""
    from .env import RoverVectorEnv

    returns = np.zeros((STREAMS, per_stream), dtype=np.float64)
    done = np.zeros(STREAMS, dtype=np.int64)
    with RoverVectorEnv(STREAMS, actions=actions, copy=False, **env_kwargs) as env:
        obs, _ = env.reset(seed=SEED)
        while done.min() < per_stream:
            obs, _, term, _, info = env.step(np.asarray(fn(obs)))
            if term.any():
                for i in np.flatnonzero(term):
                    if done[i] < per_stream:
                        returns[i, done[i]] = info["episode_return"][i]
                        done[i] += 1
    return returns.reshape(-1)


def benchmark(
    policy: Union[Policy, Callable[[np.ndarray], Any]],
    *,
    actions: Optional[str] = None,
    episodes: int = 100_000,
    threads: int = 0,
    reference: Optional[str] = None,
    score: bool = True,
    observation: str = "full",
) -> BenchmarkResult:
    """Score ``policy`` on the reserved episodes of the default model.

    Args:
        policy: a rover_mdp.Policy (threshold, tabular, solver, learner's
            greedy policy...), or a callable that takes the batched
            observations (shape (STREAMS, ...)) and returns STREAMS actions.
        actions: the action set, "macro" or "primitive": for a callable,
            its actions (default "macro"); for a Policy, read from it.
        episodes: a positive multiple of STREAMS (default 100,000).
        threads: for a Policy, the evaluation's threads (0: one per core).
        reference: the reference file (default: benchmark_reference()).
        score: False for no normalised score (no reference read).
        observation: for a callable, "full" or "abstract" (RoverVectorEnv).
    """
    per_stream = _episodes_per_stream(episodes)
    if isinstance(policy, Policy):
        have = _action_set_of(policy)
        if actions is not None and actions != have:
            raise ValueError(f"actions={actions!r}, but this policy decides in the {have} action set")
        actions = have
        returns, summary = _run_policy(policy, per_stream * STREAMS, threads)
    elif callable(policy):
        actions = actions or "macro"
        if actions not in ("macro", "primitive"):
            raise ValueError(f"actions={actions!r}: expected 'macro' or 'primitive'")
        returns = _run_callable(policy, actions, per_stream, {"observation": observation})
        summary = summarize(returns)
    else:
        raise TypeError("benchmark(policy): expected a rover_mdp.Policy or a callable(observations) -> actions")
    ci = summary.ci(0.95) if summary.episodes >= 2 else (summary.mean, summary.mean)
    interval = None
    if score:
        _check_default_model(None, benchmark_reference(reference))
        interval = normalized_score(summary.mean, actions, reference=reference)
    return BenchmarkResult(summary, actions, ci, interval, returns)
