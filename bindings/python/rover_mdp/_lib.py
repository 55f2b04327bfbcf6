"""Loading librover-mdp and declaring its C API for ctypes.

Lookup order of the shared library (the first that loads and has ABI 1 wins):

1. the path in the environment variable ``ROVER_MDP_LIBRARY`` (if it is set,
   nothing else is tried: a wrong path is an error, not a silent fallback);
2. a copy bundled into the package at install time (``_libs/`` next to this
   file; see the ROVER_MDP_BUNDLE_LIBRARY option in docs/python.md);
3. the installed system library: ``librover-mdp.so.1`` through the dynamic
   loader's search path, then whatever ``ctypes.util.find_library("rover-mdp")``
   finds;
4. a build tree: walking up from this package's directory, the first
   directory holding ``build*/src/librover-mdp.so.1`` (the most recently built
   one when there are several).

Nothing here depends on where the package is installed: it works from the
source tree (``PYTHONPATH=bindings/python``) and from dist-packages.

Every function of the public headers gets its ``argtypes`` and ``restype``
declared in ``_PROTOTYPES``, written to match include/rover-mdp/*.h.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
from ctypes import (
    CFUNCTYPE,
    POINTER,
    Structure,
    c_char_p,
    c_double,
    c_int,
    c_int32,
    c_int64,
    c_size_t,
    c_uint8,
    c_uint32,
    c_uint64,
    c_void_p,
)
from pathlib import Path
from typing import Any, NoReturn, Optional, Tuple

from . import errors

#: ABI major and release of the headers this binding was written against.
ABI_VERSION = 1
# 1.2.0: uses functions of ROVER_MDP_1.2 (the options calls, rover_sim_clone,
# rover_sim_save_state, rover_sim_restore_state, rover_sim_reseed); a library
# without them is refused by _declare with the name of the missing function.
HEADER_VERSION_NUMBER = 10200

OBS_SIZE = 7
ACTION_COUNT = 4
CHOICE_COUNT = 2
IMPORTANCE_LEVELS = 10
MAX_BINS = 1024
MAX_ABSTRACT_STATES = 1048576
MAX_EPISODES = 10000000000
MAX_THREADS = 256
MAX_BATCH = 1048576
LOAD_ALLOW_MODEL_MISMATCH = 1
POLICY_THRESHOLD, POLICY_TABULAR, POLICY_CALLBACK = 0, 1, 2
TTEST_STUDENT, TTEST_WELCH = 0, 1
BATCH_PRIMITIVE, BATCH_CHOICE = 0, 1


class Summary_c(Structure):
    """struct rover_summary (evaluate.h)."""

    _fields_ = [
        ("episodes", c_uint64),
        ("mean", c_double),
        ("sd", c_double),
        ("se", c_double),
        ("min", c_double),
        ("max", c_double),
    ]


class TTestResult_c(Structure):
    """struct rover_ttest_result (stats.h)."""

    _fields_ = [
        ("a", Summary_c),
        ("b", Summary_c),
        ("difference", c_double),
        ("t", c_double),
        ("df", c_double),
        ("p_value", c_double),
        ("ci_low", c_double),
        ("ci_high", c_double),
        ("confidence", c_double),
    ]


class EvaluateOptions_c(Structure):
    """struct rover_evaluate_options (evaluate.h), version 1."""

    _fields_ = [
        ("version", ctypes.c_uint),
        ("seed", c_uint64),
        ("threads", c_uint32),
        ("returns", POINTER(c_double)),
        ("returns_len", c_size_t),
        ("first_episode", c_uint64),
    ]


class CompareOptions_c(Structure):
    """struct rover_compare_options (stats.h), version 1."""

    _fields_ = [
        ("version", ctypes.c_uint),
        ("kind", c_int),
        ("confidence", c_double),
        ("seed", c_uint64),
        ("threads", c_uint32),
    ]


class LearnerOptions_c(Structure):
    """struct rover_learner_options (learner.h), version 1."""

    _fields_ = [
        ("version", ctypes.c_uint),
        ("algorithm", c_int),
        ("actions", c_int),
        ("abstraction", c_void_p),
        ("seed", c_uint64),
        ("alpha", c_double),
        ("epsilon", c_double),
        ("initial_q", c_double),
    ]


class BatchOptions_c(Structure):
    """struct rover_batch_options (batch.h), version 1."""

    _fields_ = [
        ("version", ctypes.c_uint),
        ("mode", c_int),
        ("abstraction", c_void_p),
        ("autoreset", c_int),
    ]


class BatchStepArgs_c(Structure):
    """struct rover_batch_step_args (batch.h), version 1."""

    _fields_ = [
        ("version", ctypes.c_uint),
        ("actions", POINTER(c_int32)),
        ("n", c_size_t),
        ("obs", POINTER(c_double)),
        ("abstract_states", POINTER(c_int64)),
        ("rewards", POINTER(c_double)),
        ("terminated", POINTER(c_uint8)),
        ("episode_returns", POINTER(c_double)),
        ("final_obs", POINTER(c_double)),
    ]


class LoadReport_c(Structure):
    """struct rover_load_report (policy.h), version 1."""

    _fields_ = [
        ("version", ctypes.c_uint),
        ("model_mismatch", c_int),
        ("file_fingerprint", c_uint64),
        ("model_fingerprint", c_uint64),
        ("message", ctypes.c_char * 512),
    ]


def new_load_report() -> "LoadReport_c":
    """A rover_load_report with its version set, for the *_load_ext calls."""
    r = LoadReport_c()
    r.version = LOAD_REPORT_VERSION
    return r


EVALUATE_OPTIONS_VERSION = COMPARE_OPTIONS_VERSION = LEARNER_OPTIONS_VERSION = 1
BATCH_OPTIONS_VERSION = BATCH_STEP_ARGS_VERSION = LOAD_REPORT_VERSION = 1
TTEST_PAIRED = 2
LEARNER_MC = 0
ACTIONS_MACRO, ACTIONS_PRIMITIVE = 0, 1
AUTORESET_NEXT_STEP, AUTORESET_SAME_STEP = 0, 1
SIM_STATE_WORDS = 16


class SimState_c(Structure):
    """struct rover_sim_state (sim.h, since 1.2): opaque words."""

    _fields_ = [("words", c_uint64 * SIM_STATE_WORDS)]


# typedef int (*rover_policy_fn)(const double *obs, size_t obs_len, size_t abstract_state, void *user_data);
POLICY_FN = CFUNCTYPE(c_int, POINTER(c_double), c_size_t, c_size_t, c_void_p)
# typedef int (*rover_progress_fn)(uint64_t, uint64_t, double, double, void *);
PROGRESS_FN = CFUNCTYPE(c_int, c_uint64, c_uint64, c_double, c_double, c_void_p)
# rover_evaluate_progress (experimental, rover-mdp/progress.h): episodes done, total, user data.
EVALUATE_PROGRESS_FN = CFUNCTYPE(c_int, c_uint64, c_uint64, c_void_p)

# Opaque handles are passed as void pointers.
H = c_void_p
P_H = POINTER(c_void_p)
P_D = POINTER(c_double)
P_I = POINTER(c_int)
P_SZ = POINTER(c_size_t)
P_U32 = POINTER(c_uint32)
P_U64 = POINTER(c_uint64)
P_I32 = POINTER(c_int32)
P_I64 = POINTER(c_int64)
P_U8 = POINTER(c_uint8)
P_STR = POINTER(c_char_p)
P_SUM = POINTER(Summary_c)
P_TT = POINTER(TTestResult_c)
P_SS = POINTER(SimState_c)

_PROTOTYPES = {
    # common.h
    "rover_last_error": (c_char_p, []),
    "rover_clear_error": (None, []),
    "rover_status_name": (c_char_p, [c_int]),
    "rover_version_number": (c_uint32, []),
    "rover_version_string": (c_char_p, []),
    "rover_abi_version": (c_uint32, []),
    "rover_check_version": (c_int, [c_uint32, c_uint32]),
    # model.h
    "rover_model_create": (c_int, [P_H]),
    "rover_model_create_from_json": (c_int, [P_H, c_char_p, c_size_t]),
    "rover_model_create_from_file": (c_int, [P_H, c_char_p]),
    "rover_model_clone": (c_int, [P_H, H]),
    "rover_model_destroy": (None, [H]),
    "rover_model_set": (c_int, [H, c_char_p, c_double]),
    "rover_model_get": (c_int, [H, c_char_p, P_D]),
    "rover_model_param_count": (c_size_t, []),
    "rover_model_param_info": (c_int, [c_size_t, P_STR, P_STR, P_D, P_D, P_I]),
    "rover_model_to_json": (c_int, [H, c_char_p, c_size_t, P_SZ]),
    "rover_model_save": (c_int, [H, c_char_p]),
    "rover_model_fingerprint": (c_int, [H, P_U64]),
    # sim.h
    "rover_sim_create": (c_int, [P_H, H, c_uint64]),
    "rover_sim_destroy": (None, [H]),
    "rover_sim_reset": (c_int, [H, c_uint64, c_uint64]),
    "rover_sim_reset_next": (c_int, [H]),
    "rover_sim_step": (c_int, [H, c_int, P_D, P_I]),
    "rover_sim_investigate": (c_int, [H, P_D, P_I, P_U32]),
    "rover_sim_decide": (c_int, [H, c_int, P_D, P_I]),
    "rover_sim_observe": (c_int, [H, P_D, c_size_t]),
    "rover_sim_step_observe": (c_int, [H, c_int, P_D, P_I, P_D, c_size_t]),
    "rover_sim_is_done": (c_int, [H, P_I]),
    "rover_sim_total_reward": (c_int, [H, P_D]),
    "rover_sim_step_count": (c_int, [H, P_U64]),
    "rover_sim_clone": (c_int, [P_H, H]),
    "rover_sim_save_state": (c_int, [H, P_SS]),
    "rover_sim_restore_state": (c_int, [H, P_SS]),
    "rover_sim_reseed": (c_int, [H, c_uint64, c_uint64]),
    # policy.h
    "rover_abstraction_create": (c_int, [P_H, H, c_uint32, c_uint32, c_uint32, c_uint32]),
    "rover_abstraction_destroy": (None, [H]),
    "rover_abstraction_state_count": (c_int, [H, P_SZ]),
    "rover_abstraction_bins": (c_int, [H, P_U32]),
    "rover_abstraction_index": (c_int, [H, P_D, c_size_t, P_SZ]),
    "rover_abstraction_index_sim": (c_int, [H, H, P_SZ]),
    "rover_policy_create_threshold": (c_int, [P_H, c_int]),
    "rover_policy_create_tabular": (c_int, [P_H, H, P_I32, c_size_t]),
    "rover_policy_create_callback": (c_int, [P_H, H, POLICY_FN, c_void_p]),
    "rover_policy_destroy": (None, [H]),
    "rover_policy_kind_get": (c_int, [H, P_I]),
    "rover_policy_choose": (c_int, [H, H, P_I]),
    "rover_policy_state_count": (c_int, [H, P_SZ]),
    "rover_policy_table": (c_int, [H, P_I32, c_size_t]),
    "rover_policy_thresholds": (c_int, [H, P_I32, c_size_t, P_SZ]),
    "rover_policy_abstraction": (c_int, [H, P_H]),
    "rover_policy_save": (c_int, [H, H, c_char_p]),
    "rover_policy_load": (c_int, [P_H, H, c_char_p, c_uint32]),
    # evaluate.h
    "rover_evaluate": (c_int, [H, H, c_uint64, c_uint64, c_uint32, P_SUM, P_D, c_size_t]),
    "rover_summarize": (c_int, [P_D, c_size_t, P_SUM]),
    # stats.h
    "rover_ttest_summary": (c_int, [P_SUM, P_SUM, c_int, c_double, P_TT]),
    "rover_ttest": (c_int, [P_D, c_size_t, P_D, c_size_t, c_int, c_double, P_TT]),
    "rover_mean_ci": (c_int, [P_SUM, c_double, P_D, P_D]),
    "rover_t_two_sided_p": (c_int, [c_double, c_double, P_D]),
    "rover_compare": (c_int, [H, H, H, c_uint64, c_uint64, c_uint32, c_int, P_TT]),
    # learner.h
    "rover_learner_create": (c_int, [P_H, H, H, c_uint64]),
    "rover_learner_destroy": (None, [H]),
    "rover_learner_set": (c_int, [H, c_char_p, c_double]),
    "rover_learner_get": (c_int, [H, c_char_p, P_D]),
    "rover_learner_set_progress": (c_int, [H, PROGRESS_FN, c_uint64, c_uint64, c_void_p]),
    "rover_learner_run": (c_int, [H, c_uint64]),
    "rover_learner_episodes": (c_int, [H, P_U64]),
    "rover_learner_state_count": (c_int, [H, P_SZ]),
    "rover_learner_abstraction": (c_int, [H, P_H]),
    "rover_learner_seed": (c_int, [H, P_U64]),
    "rover_learner_q": (c_int, [H, P_D, c_size_t]),
    "rover_learner_set_q": (c_int, [H, P_D, c_size_t]),
    "rover_learner_visits": (c_int, [H, P_U64, c_size_t]),
    "rover_learner_policy": (c_int, [H, P_H]),
    "rover_learner_save": (c_int, [H, c_char_p]),
    "rover_learner_load": (c_int, [P_H, H, c_char_p, c_uint32]),
    # batch.h
    "rover_batch_create": (c_int, [P_H, H, H, c_size_t, c_int]),
    "rover_batch_destroy": (None, [H]),
    "rover_batch_size": (c_int, [H, P_SZ]),
    "rover_batch_reset": (c_int, [H, c_uint64, P_D, c_size_t, P_I64, c_size_t]),
    "rover_batch_step": (c_int, [H, P_I32, c_size_t, P_D, P_I64, P_D, P_U8, P_D]),
    # ROVER_MDP_1.2: the options structs
    "rover_evaluate_options_init": (c_int, [POINTER(EvaluateOptions_c), ctypes.c_uint]),
    "rover_evaluate_ext": (c_int, [H, H, c_uint64, POINTER(EvaluateOptions_c), P_SUM]),
    "rover_evaluate_progress": (c_int, [H, H, c_uint64, POINTER(EvaluateOptions_c), EVALUATE_PROGRESS_FN, c_void_p,
                                        P_SUM]),
    "rover_compare_options_init": (c_int, [POINTER(CompareOptions_c), ctypes.c_uint]),
    "rover_compare_ext": (c_int, [H, H, H, c_uint64, POINTER(CompareOptions_c), P_TT]),
    "rover_learner_options_init": (c_int, [POINTER(LearnerOptions_c), ctypes.c_uint]),
    "rover_learner_create_ext": (c_int, [P_H, H, POINTER(LearnerOptions_c)]),
    "rover_learner_options_get": (c_int, [H, POINTER(LearnerOptions_c)]),
    "rover_learner_load_ext": (c_int, [P_H, H, c_char_p, c_uint32, POINTER(LoadReport_c)]),
    "rover_policy_load_ext": (c_int, [P_H, H, c_char_p, c_uint32, POINTER(LoadReport_c)]),
    "rover_batch_options_init": (c_int, [POINTER(BatchOptions_c), ctypes.c_uint]),
    "rover_batch_create_ext": (c_int, [P_H, H, c_size_t, POINTER(BatchOptions_c)]),
    "rover_batch_step_ext": (c_int, [H, POINTER(BatchStepArgs_c)]),
}


# Short calls of the step path that never call back into Python: they are
# also bound through ctypes.PyDLL, which keeps the GIL during the call and so
# saves the release and re-acquisition (a sizeable part of a sub-microsecond
# call). Everything else goes through CDLL and releases the GIL.
_HOT = (
    "rover_sim_step",
    "rover_sim_step_observe",
    "rover_sim_decide",
    "rover_sim_observe",
    "rover_sim_reset",
    "rover_sim_reset_next",
    "rover_abstraction_index_sim",
)


def _build_tree_candidates() -> list[Path]:
    here = Path(__file__).resolve().parent
    for directory in [here, *here.parents]:
        try:
            found = [p for p in directory.glob("build*/src/librover-mdp.so.1") if p.exists()]
        except OSError:
            continue
        if found:
            found.sort(key=lambda p: p.stat().st_mtime, reverse=True)
            return found
    return []


def _candidates() -> list[tuple[str, str]]:
    env = os.environ.get("ROVER_MDP_LIBRARY")
    if env:
        return [("ROVER_MDP_LIBRARY", env)]
    out = []
    bundled = Path(__file__).resolve().parent / "_libs" / "librover-mdp.so.1"
    if bundled.exists():
        out.append(("bundled", str(bundled)))
    out.append(("system", "librover-mdp.so.1"))
    found = ctypes.util.find_library("rover-mdp")
    if found and found != "librover-mdp.so.1":
        out.append(("find_library", found))
    out += [("build tree", str(p)) for p in _build_tree_candidates()]
    return out


def _declare(lib: Any, names: Optional[Tuple[str, ...]] = None) -> None:
    for name in names or _PROTOTYPES:
        restype, argtypes = _PROTOTYPES[name]
        fn = getattr(lib, name)
        fn.restype = restype
        fn.argtypes = argtypes


def _load() -> Tuple[Any, str]:
    tried = []
    for origin, path in _candidates():
        try:
            lib = ctypes.CDLL(path)
        except OSError as exc:
            tried.append(f"{origin}: {path}: {exc}")
            if origin == "ROVER_MDP_LIBRARY":
                break
            continue
        try:
            _declare(lib)
        except AttributeError as exc:
            tried.append(f"{origin}: {path}: missing function ({exc})")
            continue
        abi = lib.rover_abi_version()
        if abi != ABI_VERSION:
            tried.append(f"{origin}: {path}: ABI version {abi}, this binding needs {ABI_VERSION}")
            if origin == "ROVER_MDP_LIBRARY":
                break
            continue
        if lib.rover_check_version(ABI_VERSION, HEADER_VERSION_NUMBER) != 0:
            tried.append(f"{origin}: {path}: {lib.rover_last_error().decode('utf-8', 'replace')}")
            if origin == "ROVER_MDP_LIBRARY":
                break
            continue
        return lib, path
    raise ImportError(
        "rover_mdp: cannot load librover-mdp (ABI %d). Set ROVER_MDP_LIBRARY to the path of "
        "librover-mdp.so.1, install the library, or build it in a build*/ directory of the source "
        "tree. Tried:\n  %s" % (ABI_VERSION, "\n  ".join(tried) or "(nothing)")
    )


lib, library_path = _load()
#: The same library with the GIL kept during calls, for the functions in _HOT only.
hot = ctypes.PyDLL(library_path)
_declare(hot, _HOT)

_last_error = lib.rover_last_error


def last_error() -> str:
    """The calling thread's last library message."""
    return _last_error().decode("utf-8", "replace")


def fail(status: int) -> NoReturn:
    """Raise the exception of a failed call (status < 0), with the library's message."""
    raise errors.error_class(status)(status, last_error())


def check(status: int) -> None:
    """Raise unless status is ROVER_OK."""
    if status:
        fail(status)


def fspath(path: Any) -> bytes:
    """A path argument as bytes for a const char * parameter."""
    return os.fsencode(os.fspath(path))
