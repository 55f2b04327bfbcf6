"""Compatibility module: the classes that lived here until 1.1 are now split
by object (model, simulator, policies, evaluation, learner); importing them
from ``rover_mdp`` (or from here) keeps working."""

from __future__ import annotations

from .evaluation import EvaluationResult, Summary, TTestResult, compare, evaluate, summarize, t_two_sided_p, ttest
from .learner import Learner, Progress
from .model import Model, ParamInfo, param_info
from .policies import Abstraction, CallbackPolicy, Policy, TabularPolicy, ThresholdPolicy, load_policy
from .simulator import OBS_NAMES, Action, Choice, Difficulty, Observation, Simulator, SimulatorState

#: Always True since 1.2: NumPy is required (see docs/python.md).
HAVE_NUMPY = True

__all__ = [
    "Action",
    "Choice",
    "Difficulty",
    "Observation",
    "OBS_NAMES",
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
    "HAVE_NUMPY",
]
