"""Evaluation of policies and the statistics of returns (rover_evaluate,
rover_summarize, rover_ttest, rover_compare)."""

from __future__ import annotations

from ctypes import byref, c_double
from dataclasses import dataclass
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np

from . import _lib
from ._common import _double_array, _doubles_in, _Hold, _u32, _u64
from ._lib import check, lib
from .model import Model, _model_or_default
from .policies import CallbackPolicy, Policy

__all__ = ["Summary", "EvaluationResult", "TTestResult", "evaluate", "summarize", "ttest", "compare", "t_two_sided_p"]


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
    def _from_c(cls, s: Any) -> "Summary":
        return cls(int(s.episodes), s.mean, s.sd, s.se, s.min, s.max)

    def _to_c(self) -> Any:
        episodes = _u64(self.episodes, "Summary.episodes")
        return _lib.Summary_c(episodes, self.mean, self.sd, self.se, self.min, self.max)

    def ci(self, confidence: float = 0.95) -> Tuple[float, float]:
        """Confidence interval (low, high) of the mean, from Student's t with n - 1 df."""
        lo, hi = c_double(), c_double()
        s = self._to_c()
        check(lib.rover_mean_ci(byref(s), float(confidence), byref(lo), byref(hi)))
        return lo.value, hi.value


@dataclass(frozen=True, eq=False)
class EvaluationResult(Summary):
    """Summary of an evaluation plus the per-episode returns (``returns``:
    float64 NumPy array; None when not
    asked for). Episode i of the evaluation is episode (seed, i) of a
    Simulator."""

    returns: Optional[np.ndarray] = None
    seed: int = 0

    def summary(self) -> Summary:
        """The statistics alone, as a Summary."""
        return Summary(self.episodes, self.mean, self.sd, self.se, self.min, self.max)


def _threads_for(threads: int, *policies: Policy) -> int:
    t = _u32(threads, "threads")
    if any(isinstance(p, CallbackPolicy) for p in policies):
        return 1
    return t


def evaluate(
    model: Optional[Model],
    policy: Policy,
    episodes: int,
    seed: int = 0,
    threads: int = 0,
    returns: bool = True,
    *,
    first_episode: int = 0,
) -> EvaluationResult:
    """Evaluate ``policy`` on ``episodes`` episodes (seed, first_episode + i).

    ``threads`` = 0 uses one thread per core; the result does not depend on
    it. Callback policies always run with one thread. With ``returns`` the
    per-episode returns are in ``result.returns``. ``first_episode`` moves
    the range, so a long evaluation can be split over several calls (or
    processes) and give every episode's return once (rover_evaluate_ext).
    """
    if not isinstance(policy, Policy):
        raise TypeError("evaluate(model, policy, ...): policy must be a rover_mdp.Policy")
    m, tmp = _model_or_default(model)
    try:
        episodes = _u64(episodes, "episodes")
        opts = _lib.EvaluateOptions_c()
        check(lib.rover_evaluate_options_init(byref(opts), _lib.EVALUATE_OPTIONS_VERSION))
        opts.seed = seed = _u64(seed)
        opts.threads = _threads_for(threads, policy)
        opts.first_episode = _u64(first_episode, "first_episode")
        out = _lib.Summary_c()
        buf = None
        if returns:
            if episodes > _lib.MAX_EPISODES:
                raise ValueError(f"episodes = {episodes} is above ROVER_MAX_EPISODES")
            buf, opts.returns = _double_array(episodes)
            opts.returns_len = episodes
        with _Hold(m, policy) as (mh, ph):
            rc = lib.rover_evaluate_ext(mh, ph, episodes, byref(opts), byref(out))
        policy._raise_pending()
        check(rc)
    finally:
        if tmp is not None:
            tmp.close()
    return EvaluationResult(int(out.episodes), out.mean, out.sd, out.se, out.min, out.max, buf, seed)


def summarize(values: Union[Sequence[float], np.ndarray]) -> Summary:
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
    def _from_c(cls, r: Any) -> "TTestResult":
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


def _as_sample(x: Any) -> Any:
    """A Summary, or a (keepalive, pointer, n) triple of values."""
    if isinstance(x, EvaluationResult):
        if x.returns is not None:
            return _doubles_in(x.returns, "returns")
        return x.summary()
    if isinstance(x, Summary):
        return x
    return _doubles_in(x, "values")


Sample = Union["EvaluationResult", Summary, Sequence[float], np.ndarray]


def ttest(a: Sample, b: Sample, welch: bool = False, confidence: float = 0.95) -> TTestResult:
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


def compare(
    model: Optional[Model],
    a: Policy,
    b: Policy,
    episodes: int,
    seed: int = 0,
    threads: int = 0,
    welch: bool = False,
    *,
    paired: bool = False,
    confidence: float = 0.95,
) -> TTestResult:
    """Evaluate A on episodes (seed, i) and B on (seed + 1, i) and t-test the
    difference (Student's, or Welch's with ``welch``).

    With ``paired`` both run on (seed, i), common random numbers, and the
    test is the paired t-test of the per-episode differences (n - 1 degrees
    of freedom): the variation the two policies share drops out.
    ``confidence`` is the level of the interval (rover_compare_ext).
    """
    for p in (a, b):
        if not isinstance(p, Policy):
            raise TypeError("compare(model, a, b, ...): a and b must be rover_mdp.Policy objects")
    if welch and paired:
        raise ValueError("compare(): welch and paired are different tests; give one of them")
    m, tmp = _model_or_default(model)
    try:
        out = _lib.TTestResult_c()
        opts = _lib.CompareOptions_c()
        check(lib.rover_compare_options_init(byref(opts), _lib.COMPARE_OPTIONS_VERSION))
        opts.kind = _lib.TTEST_PAIRED if paired else _lib.TTEST_WELCH if welch else _lib.TTEST_STUDENT
        opts.confidence = float(confidence)
        opts.seed = _u64(seed)
        opts.threads = _threads_for(threads, a, b)
        with _Hold(m, a, b) as (mh, ah, bh):
            rc = lib.rover_compare_ext(mh, ah, bh, _u64(episodes, "episodes"), byref(opts), byref(out))
        a._raise_pending()
        b._raise_pending()
        check(rc)
    finally:
        if tmp is not None:
            tmp.close()
    return TTestResult._from_c(out)


def t_two_sided_p(t: float, df: float) -> float:
    """P(|T| >= |t|) for Student's t with ``df`` degrees of freedom."""
    out = c_double()
    check(lib.rover_t_two_sided_p(float(t), float(df), byref(out)))
    return out.value
