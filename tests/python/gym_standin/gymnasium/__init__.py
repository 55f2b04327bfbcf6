"""STAND-IN for gymnasium, for rover_mdp's tests only (see ../README.md). Not gymnasium."""

import importlib

import numpy as np

from . import spaces, vector  # noqa: F401

__version__ = "0.0-standin"
IS_STANDIN = True


class Env:
    """Imitates gymnasium.Env: metadata, render_mode, spec, np_random, reset seeding, unwrapped, close."""

    metadata = {"render_modes": []}
    render_mode = None
    spec = None
    action_space = None
    observation_space = None
    _np_random = None
    _np_random_seed = None

    def step(self, action):
        raise NotImplementedError

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._np_random = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))
            self._np_random_seed = seed

    def render(self):
        raise NotImplementedError

    def close(self):
        pass

    @property
    def unwrapped(self):
        return self

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random = np.random.default_rng()
        return self._np_random

    def __enter__(self):
        return self

    def __exit__(self, *args):
        self.close()
        return False


class EnvSpec:
    def __init__(self, id, entry_point, kwargs=None, max_episode_steps=None, vector_entry_point=None):
        self.id = id
        self.entry_point = entry_point
        self.kwargs = dict(kwargs or {})
        self.max_episode_steps = max_episode_steps
        self.vector_entry_point = vector_entry_point


registry = {}


def register(id, entry_point=None, kwargs=None, max_episode_steps=None, vector_entry_point=None, **_ignored):
    if id in registry:
        import warnings

        warnings.warn(f"Overriding environment {id} already in registry.")
    registry[id] = EnvSpec(id, entry_point, kwargs, max_episode_steps, vector_entry_point)


def _load(entry_point):
    mod, _, attr = entry_point.partition(":")
    return getattr(importlib.import_module(mod), attr)


def make(id, **kwargs):
    spec = registry[id]
    args = dict(spec.kwargs)
    args.update(kwargs)
    env = _load(spec.entry_point)(**args)
    env.spec = spec
    return env


def make_vec(id, num_envs=1, vectorization_mode=None, **kwargs):
    spec = registry[id]
    if spec.vector_entry_point is None:
        raise ValueError("no vector entry point")
    args = dict(spec.kwargs)
    args.update(kwargs)
    return _load(spec.vector_entry_point)(num_envs=num_envs, **args)
