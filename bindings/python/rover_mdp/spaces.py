"""Observation and action spaces.

When gymnasium is importable its ``gymnasium.spaces`` classes are used (so
``RoverEnv`` passes gymnasium's own checks). Otherwise these small classes
stand in: ``Discrete``, ``Box`` and ``MultiDiscrete`` with ``n`` / ``shape``
/ ``nvec``, ``dtype``, ``sample()``, ``seed()``, ``contains()`` and ``in``.
They work with NumPy (arrays) and without it (tuples and lists).
"""

from __future__ import annotations

import operator
import random

import numpy as np

try:  # pragma: no cover - depends on the environment
    import gymnasium as _gym
    from gymnasium import spaces as _gym_spaces

    HAVE_GYMNASIUM = True
except ImportError:
    _gym = None
    _gym_spaces = None
    HAVE_GYMNASIUM = False

__all__ = ["Space", "Discrete", "Box", "MultiDiscrete", "make_discrete", "make_box", "make_multi_discrete", "batch_space"]


class Space:
    """Base of the stand-in spaces."""

    shape = None
    dtype = None

    def __init__(self, seed=None):
        self._rng = None
        if seed is not None:
            self.seed(seed)

    @property
    def np_random(self):
        if self._rng is None:
            self.seed(None)
        return self._rng

    def seed(self, seed=None):
        """Seed the space's sampler; returns [seed]."""
        self._rng = np.random.default_rng(seed) if np is not None else random.Random(seed)
        return [seed]

    def __contains__(self, x):
        return self.contains(x)

    def contains(self, x) -> bool:  # pragma: no cover - abstract
        raise NotImplementedError

    def sample(self):  # pragma: no cover - abstract
        raise NotImplementedError


def _as_int(x):
    if np is not None and isinstance(x, np.ndarray):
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

    def __init__(self, n, seed=None, start=0):
        super().__init__(seed)
        self.n = operator.index(n)
        if self.n <= 0:
            raise ValueError("n must be positive")
        self.start = operator.index(start)
        self.shape = ()
        self.dtype = np.dtype(np.int64) if np is not None else int

    def sample(self):
        rng = self.np_random
        if np is not None:
            return np.int64(self.start + rng.integers(self.n))
        return self.start + rng.randrange(self.n)

    def contains(self, x) -> bool:
        v = _as_int(x)
        return v is not None and self.start <= v < self.start + self.n

    def __eq__(self, other):
        return isinstance(other, Discrete) and (self.n, self.start) == (other.n, other.start)

    def __repr__(self):
        return f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"


class Box(Space):
    """A box of real values low <= x <= high (elementwise)."""

    def __init__(self, low, high, shape=None, dtype="float64", seed=None):
        super().__init__(seed)
        if np is not None:
            self.dtype = np.dtype(dtype)
            low = np.asarray(low, dtype=self.dtype)
            high = np.asarray(high, dtype=self.dtype)
            if shape is None:
                shape = np.broadcast(low, high).shape
            self.shape = tuple(shape)
            self.low = np.broadcast_to(low, self.shape).copy()
            self.high = np.broadcast_to(high, self.shape).copy()
        else:
            self.dtype = float
            if shape is None:
                shape = (len(low),)
            self.shape = tuple(shape)
            if len(self.shape) != 1:
                raise ValueError("without NumPy only one-dimensional boxes are supported")
            n = self.shape[0]
            self.low = tuple(float(v) for v in (low if hasattr(low, "__len__") else [low] * n))
            self.high = tuple(float(v) for v in (high if hasattr(high, "__len__") else [high] * n))

    def sample(self):
        rng = self.np_random
        if np is not None:
            return rng.uniform(self.low, self.high).astype(self.dtype)
        return [rng.uniform(lo, hi) for lo, hi in zip(self.low, self.high)]

    def contains(self, x) -> bool:
        if np is not None:
            try:
                a = np.asarray(x)
            except Exception:
                return False
            if a.shape != self.shape or a.dtype.kind not in "fiub":
                return False
            return bool(np.all(a >= self.low) and np.all(a <= self.high))
        try:
            vals = [float(v) for v in x]
        except (TypeError, ValueError):
            return False
        return len(vals) == self.shape[0] and all(lo <= v <= hi for v, lo, hi in zip(vals, self.low, self.high))

    def __eq__(self, other):
        if not isinstance(other, Box) or other.shape != self.shape:
            return False
        if np is not None:
            return bool(np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))
        return (self.low, self.high) == (other.low, other.high)

    def __repr__(self):
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"


class MultiDiscrete(Space):
    """A vector of integers, element i in 0 .. nvec[i] - 1."""

    def __init__(self, nvec, seed=None):
        super().__init__(seed)
        if np is not None:
            self.nvec = np.asarray(nvec, dtype=np.int64)
            self.dtype = np.dtype(np.int64)
        else:
            self.nvec = tuple(int(v) for v in nvec)
            self.dtype = int
        self.shape = (len(self.nvec),)

    def sample(self):
        rng = self.np_random
        if np is not None:
            return rng.integers(self.nvec).astype(np.int64)
        return [rng.randrange(n) for n in self.nvec]

    def contains(self, x) -> bool:
        if np is not None:
            a = np.asarray(x)
            if a.shape != self.shape or a.dtype.kind not in "iu":
                return False
            return bool(np.all(a >= 0) and np.all(a < self.nvec))
        try:
            vals = [operator.index(v) for v in x]
        except TypeError:
            return False
        return len(vals) == len(self.nvec) and all(0 <= v < n for v, n in zip(vals, self.nvec))

    def __eq__(self, other):
        return isinstance(other, MultiDiscrete) and list(self.nvec) == list(other.nvec)

    def __repr__(self):
        return f"MultiDiscrete({list(self.nvec)})"


def make_discrete(n):
    """gymnasium.spaces.Discrete when gymnasium is importable, else the stand-in."""
    if HAVE_GYMNASIUM:
        return _gym_spaces.Discrete(n)
    return Discrete(n)


def make_box(low, high):
    if HAVE_GYMNASIUM:
        return _gym_spaces.Box(low=np.asarray(low, np.float64), high=np.asarray(high, np.float64), dtype=np.float64)
    return Box(low, high)


def make_multi_discrete(nvec):
    if HAVE_GYMNASIUM:
        return _gym_spaces.MultiDiscrete(np.asarray(nvec, np.int64))
    return MultiDiscrete(nvec)


def batch_space(space, n):
    """The space of n stacked samples of ``space`` (Box -> (n, ...) Box,
    Discrete -> MultiDiscrete)."""
    if HAVE_GYMNASIUM:
        try:
            from gymnasium.vector.utils import batch_space as gym_batch

            return gym_batch(space, n)
        except ImportError:  # pragma: no cover
            pass
    if isinstance(space, Discrete) or (HAVE_GYMNASIUM and isinstance(space, _gym_spaces.Discrete)):
        return make_multi_discrete([int(space.n)] * n)
    low, high = space.low, space.high
    if np is None:
        raise RuntimeError("batched Box spaces need NumPy")
    low = np.broadcast_to(np.asarray(low), (n,) + tuple(space.shape)).copy()
    high = np.broadcast_to(np.asarray(high), (n,) + tuple(space.shape)).copy()
    if HAVE_GYMNASIUM:
        return _gym_spaces.Box(low=low, high=high, dtype=np.float64)
    return Box(low, high, shape=low.shape)
