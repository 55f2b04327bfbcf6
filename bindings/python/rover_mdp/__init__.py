"""Python binding of rover-mdp, the planetary-rover MDP of Bernstein,
Zilberstein, Washington & Bresina (2001).

ctypes over the stable C ABI (librover-mdp.so.1) and NumPy; gymnasium's base
classes and spaces are used when it is installed (stand-ins otherwise). See
docs/python.md.

    >>> import rover_mdp as rm
    >>> model = rm.Model()
    >>> result = rm.evaluate(model, rm.ThresholdPolicy(3), episodes=10000, seed=1)
    >>> result.mean, result.se

The library is found through ROVER_MDP_LIBRARY, else the installed
librover-mdp.so.1, else a build*/src/ directory above this package
(rover_mdp.library_path says which was loaded).
"""

from . import _lib
from ._lib import library_path
from .core import HAVE_NUMPY
from .evaluation import EvaluationResult, Summary, TTestResult, compare, evaluate, summarize, t_two_sided_p, ttest
from .learner import Learner, Progress
from .model import Model, ParamInfo, param_info
from .policies import Abstraction, CallbackPolicy, Policy, TabularPolicy, ThresholdPolicy, load_policy
from .simulator import OBS_NAMES, Action, Choice, Difficulty, Observation, Simulator, SimulatorState
from .solver import Solver
from .env import AUTORESET_NEXT_STEP, HAVE_GYMNASIUM, RoverEnv, RoverVectorEnv
from .benchmarking import BenchmarkResult, benchmark, normalized_score
from .errors import (
    CallbackError,
    Cancelled,
    CancelledError,
    ClosedError,
    InternalError,
    InvalidArgument,
    LimitError,
    MismatchError,
    ModelMismatchWarning,
    ParseError,
    RoverError,
    RoverIOError,
    RoverMemoryError,
    StateError,
)

__all__ = [
    "library_path",
    "version",
    "version_number",
    "abi_version",
    "HAVE_NUMPY",
    "HAVE_GYMNASIUM",
    "OBS_NAMES",
    "Action",
    "Choice",
    "Difficulty",
    "Observation",
    "ParamInfo",
    "param_info",
    "Model",
    "Simulator",
    "SimulatorState",
    "Abstraction",
    "Policy",
    "ThresholdPolicy",
    "TabularPolicy",
    "CallbackPolicy",
    "load_policy",
    "Summary",
    "EvaluationResult",
    "TTestResult",
    "evaluate",
    "summarize",
    "ttest",
    "compare",
    "t_two_sided_p",
    "Progress",
    "Learner",
    "RoverEnv",
    "RoverVectorEnv",
    "AUTORESET_NEXT_STEP",
    "benchmark",
    "BenchmarkResult",
    "normalized_score",
    "RoverError",
    "InvalidArgument",
    "ParseError",
    "RoverIOError",
    "RoverMemoryError",
    "MismatchError",
    "StateError",
    "CancelledError",
    "Cancelled",
    "CallbackError",
    "LimitError",
    "InternalError",
    "ClosedError",
    "ModelMismatchWarning",
]

__version__ = _lib.lib.rover_version_string().decode()


def version() -> str:
    """Release version of the loaded library, such as "1.0.0"."""
    return _lib.lib.rover_version_string().decode()


def version_number() -> int:
    """Release version of the loaded library as major * 10000 + minor * 100 + patch."""
    return int(_lib.lib.rover_version_number())


def abi_version() -> int:
    """ABI major of the loaded library (its SONAME suffix)."""
    return int(_lib.lib.rover_abi_version())


def _register_gymnasium_envs():
    """Register RoverMDP-v0 (primitive actions) and RoverMDPMacro-v0 (the
    two-action view) with gymnasium, once. A script that never imports
    rover_mdp names them "rover_mdp:RoverMDP-v0": gymnasium.make imports the
    module before the lookup, and the import registers them. No step cap:
    a day ends on its own; max_episode_steps of make (TimeLimit) or of
    make_vec (RoverVectorEnv's own limit) adds one."""
    import gymnasium  # type: ignore[import]

    registry = getattr(gymnasium, "registry", None)
    envs = [
        ("RoverMDP-v0", {}),
        ("RoverMDPMacro-v0", {"actions": "macro"}),
    ]
    import inspect

    try:
        vector = "vector_entry_point" in inspect.signature(gymnasium.register).parameters
    except (TypeError, ValueError):  # pragma: no cover
        vector = False
    for env_id, kwargs in envs:
        if registry is not None and env_id in registry:
            continue
        args = dict(id=env_id, entry_point="rover_mdp.env:RoverEnv", kwargs=kwargs)
        if vector:
            args["vector_entry_point"] = "rover_mdp.env:RoverVectorEnv"
        gymnasium.register(**args)


if HAVE_GYMNASIUM:
    _register_gymnasium_envs()
