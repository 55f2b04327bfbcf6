"""STAND-IN for gymnasium.vector.utils, for rover_mdp's tests only. Not gymnasium."""

import numpy as np


def batch_space(space, n=1):
    from .. import spaces

    if isinstance(space, spaces.Box):
        low = np.repeat(space.low[np.newaxis], n, axis=0)
        high = np.repeat(space.high[np.newaxis], n, axis=0)
        return spaces.Box(low=low, high=high, dtype=space.dtype)
    if isinstance(space, spaces.Discrete):
        return spaces.MultiDiscrete(np.full((n,), space.n, dtype=space.dtype), start=np.full((n,), space.start))
    raise TypeError(f"stand-in batch_space does not handle {type(space).__name__}")
