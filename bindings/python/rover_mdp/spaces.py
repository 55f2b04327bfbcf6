"""Observation and action spaces.

When gymnasium is importable its ``gymnasium.spaces`` classes are used (so
``RoverEnv`` passes gymnasium's own checks). Otherwise these small classes
stand in: ``Discrete``, ``Box`` and ``MultiDiscrete`` with ``n`` / ``shape``
/ ``nvec``, ``dtype``, ``sample()``, ``seed()``, ``contains()`` and ``in``.
"""

from __future__ import annotations

import operator
from typing import Any, List, Optional, Sequence, Tuple

import numpy as np

try:  # pragma: no cover - depends on the environment
    import gymnasium as _gym  # type: ignore[import]
    from gymnasium import spaces as _gym_spaces  # type: ignore[import]

    HAVE_GYMNASIUM = True
except ImportError:
    _gym = None
    _gym_spaces = None
    HAVE_GYMNASIUM = False

__all__ = ["Space", "Discrete", "Box", "MultiDiscrete", "make_discrete", "make_box", "make_multi_discrete", "batch_space"]


class Space:
    """Base of the stand-in spaces."""

    shape: Tuple[int, ...] = ()
    dtype: Any = None

    def __init__(self, seed: Optional[int] = None) -> None:
        self._rng: Optional[np.random.Generator] = None
        if seed is not None:
            self.seed(seed)

    @property
    def np_random(self) -> np.random.Generator:
        """The space's sampler (seeded from entropy on first use unless seed() was called)."""
        if self._rng is None:
            self.seed(None)
        assert self._rng is not None
        return self._rng

    def seed(self, seed: Optional[int] = None) -> List[Optional[int]]:
        """Seed the space's sampler; returns [seed]."""
        self._rng = np.random.default_rng(seed)
        return [seed]

    def __contains__(self, x: Any) -> bool:
        """Same as contains(x)."""
        return self.contains(x)

    def contains(self, x: Any) -> bool:  # pragma: no cover - abstract
        """Whether x is an element of the space."""
        raise NotImplementedError

    def sample(self) -> Any:  # pragma: no cover - abstract
        """A random element of the space."""
        raise NotImplementedError


def _as_int(x: Any) -> Optional[int]:
    if isinstance(x, np.ndarray):
        if x.shape != () or x.dtype.kind not in "iu":
            return None
        return int(x)
    if isinstance(x, bool):
        return int(x)
    try:
        return operator.index(x)
    except TypeError:
        return None


class Discrete(Space):
    """The integers start .. start + n - 1."""

    def __init__(self, n: int, seed: Optional[int] = None, start: int = 0) -> None:
        super().__init__(seed)
        self.n = operator.index(n)
        if self.n <= 0:
            raise ValueError("n must be positive")
        self.start = operator.index(start)
        self.shape = ()
        self.dtype = np.dtype(np.int64)

    def sample(self) -> np.int64:
        """A uniformly drawn element."""
        return np.int64(self.start + self.np_random.integers(self.n))

    def contains(self, x: Any) -> bool:
        """Whether x is an integer in range."""
        v = _as_int(x)
        return v is not None and self.start <= v < self.start + self.n

    def __eq__(self, other: object) -> bool:
        """Same n and start."""
        return isinstance(other, Discrete) and (self.n, self.start) == (other.n, other.start)

    def __repr__(self) -> str:
        """As gymnasium writes it."""
        return f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"


class Box(Space):
    """A box of real values low <= x <= high (elementwise)."""

    def __init__(
        self, low: Any, high: Any, shape: Optional[Sequence[int]] = None, dtype: Any = "float64", seed: Optional[int] = None
    ) -> None:
        super().__init__(seed)
        self.dtype = np.dtype(dtype)
        lo = np.asarray(low, dtype=self.dtype)
        hi = np.asarray(high, dtype=self.dtype)
        self.shape = tuple(shape) if shape is not None else np.broadcast(lo, hi).shape
        self.low = np.broadcast_to(lo, self.shape).copy()
        self.high = np.broadcast_to(hi, self.shape).copy()

    def sample(self) -> np.ndarray:
        """A uniformly drawn point."""
        return self.np_random.uniform(self.low, self.high).astype(self.dtype)

    def contains(self, x: Any) -> bool:
        """Whether x has the shape and lies inside the bounds."""
        try:
            a = np.asarray(x)
        except Exception:
            return False
        if a.shape != self.shape or a.dtype.kind not in "fiub":
            return False
        return bool(np.all(a >= self.low) and np.all(a <= self.high))

    def __eq__(self, other: object) -> bool:
        """Same shape and bounds."""
        if not isinstance(other, Box) or other.shape != self.shape:
            return False
        return bool(np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))

    def __repr__(self) -> str:
        """Bounds, shape and dtype."""
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"


class MultiDiscrete(Space):
    """A vector of integers, element i in 0 .. nvec[i] - 1."""

    def __init__(self, nvec: Sequence[int], seed: Optional[int] = None) -> None:
        super().__init__(seed)
        self.nvec = np.asarray(nvec, dtype=np.int64)
        self.dtype = np.dtype(np.int64)
        self.shape = (len(self.nvec),)

    def sample(self) -> np.ndarray:
        """A uniformly drawn element."""
        return self.np_random.integers(self.nvec).astype(np.int64)

    def contains(self, x: Any) -> bool:
        """Whether x is an integer vector in range."""
        a = np.asarray(x)
        if a.shape != self.shape or a.dtype.kind not in "iu":
            return False
        return bool(np.all(a >= 0) and np.all(a < self.nvec))

    def __eq__(self, other: object) -> bool:
        """Same nvec."""
        return isinstance(other, MultiDiscrete) and list(self.nvec) == list(other.nvec)

    def __repr__(self) -> str:
        """As gymnasium writes it."""
        return f"MultiDiscrete({list(self.nvec)})"


def make_discrete(n: int) -> Any:
    """gymnasium.spaces.Discrete when gymnasium is importable, else the stand-in."""
    if HAVE_GYMNASIUM:
        return _gym_spaces.Discrete(n)
    return Discrete(n)


def make_box(low: Any, high: Any) -> Any:
    """A float64 gymnasium.spaces.Box when gymnasium is importable, else the stand-in."""
    if HAVE_GYMNASIUM:
        return _gym_spaces.Box(low=np.asarray(low, np.float64), high=np.asarray(high, np.float64), dtype=np.float64)
    return Box(low, high)


def make_multi_discrete(nvec: Sequence[int]) -> Any:
    """gymnasium.spaces.MultiDiscrete when gymnasium is importable, else the stand-in."""
    if HAVE_GYMNASIUM:
        return _gym_spaces.MultiDiscrete(np.asarray(nvec, np.int64))
    return MultiDiscrete(nvec)


def batch_space(space: Any, n: int) -> Any:
    """The space of n stacked samples of ``space`` (Box -> (n, ...) Box,
    Discrete -> MultiDiscrete)."""
    if HAVE_GYMNASIUM:
        try:
            from gymnasium.vector.utils import batch_space as gym_batch  # type: ignore[import]

            return gym_batch(space, n)
        except ImportError:  # pragma: no cover
            pass
    if isinstance(space, Discrete) or (HAVE_GYMNASIUM and isinstance(space, _gym_spaces.Discrete)):
        return make_multi_discrete([int(space.n)] * n)
    low = np.broadcast_to(np.asarray(space.low), (n,) + tuple(space.shape)).copy()
    high = np.broadcast_to(np.asarray(space.high), (n,) + tuple(space.shape)).copy()
    if HAVE_GYMNASIUM:
        return _gym_spaces.Box(low=low, high=high, dtype=np.float64)
    return Box(low, high, shape=low.shape)
