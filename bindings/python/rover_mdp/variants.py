"""The model variants (experimental tier of the C API, rover-mdp/variants.h):
several candidate next sites and a hidden difficulty (docs/model.md,
"Variants").

The variants are model parameters (``candidate_sites``,
``candidate_importance_correlation``, ``hidden_difficulty``,
``difficulty_indication_accuracy``), so every Simulator, policy and
evaluation runs them; the functions here give the choice of the candidate
and the belief over the difficulty:

    >>> import rover_mdp as rm
    >>> from rover_mdp import variants
    >>> sim = rm.Simulator(rm.Model(candidate_sites=3, hidden_difficulty=1), seed=1)
    >>> variants.depart(sim)            # True: the candidates are drawn
    >>> variants.candidates(sim)        # [(importance, difficulty or -1, traverse time), ...]
    >>> variants.leave_to(sim, 2)       # (reward, done)
    >>> variants.policy_candidate(policy, sim)  # a policy's candidate, while choosing
    >>> variants.belief(sim)            # (p_easy, p_medium, p_hard)

The ctypes prototypes live here, so that the experimental family stays out
of the stable binding's table.
"""

from ctypes import POINTER, byref, c_double, c_int, c_size_t, c_uint32, c_void_p
from typing import Any, List, Tuple

from .policies import Policy
from .simulator import Simulator

from ._common import _of_type, _size
from ._lib import check, lib

MAX_CANDIDATES = 8
CANDIDATE_SIZE = 3
BELIEF_SIZE = 3

_PROTOTYPES = {
    "rover_sim_depart": (c_int, [c_void_p, POINTER(c_int), POINTER(c_double), POINTER(c_int)]),
    "rover_sim_choosing": (c_int, [c_void_p, POINTER(c_int)]),
    "rover_sim_candidates": (c_int, [c_void_p, POINTER(c_double), c_size_t, POINTER(c_size_t)]),
    "rover_sim_leave_to": (c_int, [c_void_p, c_size_t, POINTER(c_double), POINTER(c_int)]),
    "rover_sim_belief": (c_int, [c_void_p, POINTER(c_double), c_size_t]),
    "rover_sim_spectrometer_runs": (c_int, [c_void_p, POINTER(c_uint32), POINTER(c_uint32)]),
    "rover_policy_candidate": (c_int, [c_void_p, c_void_p, POINTER(c_size_t)]),
}
for _name, (_res, _args) in _PROTOTYPES.items():
    _fn = getattr(lib, _name)
    _fn.restype = _res
    _fn.argtypes = _args


def _sim(sim: Any) -> Any:
    return _of_type(sim, Simulator, "sim")


def depart(sim: Any) -> bool:
    """Start a leave (rover_sim_depart): True if the candidates were drawn and
    the rover is choosing, False if the battery could not pay and it waited."""
    departed, reward, done = c_int(), c_double(), c_int()
    check(lib.rover_sim_depart(_sim(sim), byref(departed), byref(reward), byref(done)))
    return departed.value == 1


def choosing(sim: Any) -> bool:
    """Whether the rover is choosing among candidates (rover_sim_choosing)."""
    out = c_int()
    check(lib.rover_sim_choosing(_sim(sim), byref(out)))
    return out.value == 1


def candidates(sim: Any) -> List[Tuple[int, int, float]]:
    """The candidates of the current departure: (importance, difficulty or -1
    when hidden, traversal time in hours) each (rover_sim_candidates)."""
    buf = (c_double * (MAX_CANDIDATES * CANDIDATE_SIZE))()
    n = c_size_t()
    check(lib.rover_sim_candidates(_sim(sim), buf, len(buf), byref(n)))
    return [(int(buf[3 * c]), int(buf[3 * c + 1]), buf[3 * c + 2]) for c in range(n.value)]


def candidates_into(sim: Any, out: Any) -> int:
    """rover_sim_candidates into a caller's ctypes double array; returns the count."""
    n = c_size_t()
    check(lib.rover_sim_candidates(_sim(sim), out, len(out), byref(n)))
    return n.value


def leave_to(sim: Any, candidate: int) -> Tuple[float, bool]:
    """Drive to a candidate (rover_sim_leave_to); returns (reward, done)."""
    reward, done = c_double(), c_int()
    check(lib.rover_sim_leave_to(_sim(sim), _size(candidate, "candidate"), byref(reward), byref(done)))
    return reward.value, done.value == 1


def belief(sim: Any) -> Tuple[float, float, float]:
    """The posterior over the current site's difficulty: (easy, medium, hard)
    (rover_sim_belief; hidden_difficulty models only)."""
    buf = (c_double * BELIEF_SIZE)()
    check(lib.rover_sim_belief(_sim(sim), buf, BELIEF_SIZE))
    return buf[0], buf[1], buf[2]


def spectrometer_runs(sim: Any) -> Tuple[int, int]:
    """(failed, satisfactory) completed spectrometer runs at the current site."""
    f, g = c_uint32(), c_uint32()
    check(lib.rover_sim_spectrometer_runs(_sim(sim), byref(f), byref(g)))
    return f.value, g.value


def policy_candidate(policy: Any, sim: Any) -> int:
    """The candidate a policy drives to while the rover is choosing
    (rover_policy_candidate): a solver policy's own choice with K > 1
    candidates (docs/solver.md, "Candidate sites"), else the default one."""
    out = c_size_t()
    check(lib.rover_policy_candidate(_of_type(policy, Policy, "policy"), _sim(sim), byref(out)))
    return out.value
