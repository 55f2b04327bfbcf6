"""The Python objects held to the fault corpus's standard: copies never share
a library handle, every integer that crosses the binding is checked against
its C type, every handle argument is type-checked, and a tqdm-style bar gets
the keyword arguments docs/python.md names.

A copy used after its original is closed runs in a child interpreter, so a
crash (the defect: SIGSEGV, SIGBUS) is a failed test, not a dead runner."""

import copy
import pickle
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import rover_mdp as rm
from rover_mdp import solver as rs
from rover_mdp import variants

from conftest import subprocess_env

COARSE = dict(time_step=0.1, battery_step=0.4)

# How each handle-owning object is made, in a child interpreter as here; the
# name `obj` is the object, `model` its model. `use(o)` exercises the object
# (what a copy must still do after the original is closed) and returns a value
# to compare with the original's.
MAKERS = {
    "Model": "obj = rm.Model(day_length=9)",
    "Simulator": "obj = rm.Simulator(model, 3)",
    "Abstraction": "obj = rm.Abstraction(model, 4)",
    "ThresholdPolicy": "obj = rm.ThresholdPolicy(4)",
    "TabularPolicy": "obj = rm.TabularPolicy(rm.Abstraction(model), [i % 2 for i in range(60)])",
    "CallbackPolicy": "obj = rm.CallbackPolicy(rm.Abstraction(model), lambda o, s: int(o.importance >= 5))",
    "loaded TabularPolicy": (
        "lr = rm.Learner(model, seed=2); lr.run(300); lr.save(tmp + '/l.json'); "
        "obj = rm.load_policy(tmp + '/l.json', model)"
    ),
    "learner policy (primitive)": (
        "lr = rm.Learner(model, seed=2, actions='primitive'); lr.run(300); obj = lr.policy()"
    ),
    "solver policy": "s = rm.Solver(model, 'macro', **COARSE); s.run(); obj = s.policy(); s.close()",
    "Learner": "obj = rm.Learner(model, seed=5); obj.run(200)",
    "Solver": "obj = rm.Solver(model, 'macro', **COARSE); obj.run()",
}

USE = """
def use(o):
    if isinstance(o, rm.Model):
        return o.to_json()
    if isinstance(o, rm.Simulator):
        s = o.clone()
        return [s.step(a % 4) for a in range(30)]
    if isinstance(o, rm.Abstraction):
        return (o.bins, o.n_states)
    if isinstance(o, rm.Learner):
        return o.q.tobytes()
    if isinstance(o, rm.Solver):
        return o.upper
    if o.kind == 'tabular-primitive':
        return [rs.act(o, rm.Simulator(model, i)) for i in range(20)]
    return rm.evaluate(model, o, 300, seed=1).mean
"""

CHILD = """
import atexit, copy, pickle, shutil, sys, tempfile
import rover_mdp as rm
from rover_mdp import solver as rs
COARSE = dict(time_step=0.1, battery_step=0.4)
model = rm.Model()
tmp = tempfile.mkdtemp()
atexit.register(shutil.rmtree, tmp, True)
{use}
{make}
before = use(obj)
for how in ('copy', 'deepcopy', 'pickle'):
    try:
        c = copy.copy(obj) if how == 'copy' else copy.deepcopy(obj) if how == 'deepcopy' else pickle.loads(pickle.dumps(obj))
    except TypeError as exc:
        assert 'cannot be copied or pickled' in str(exc), exc
        print('refused')
        continue
    assert c is not obj and type(c) is type(obj)
    assert c._h is not obj._h and c._h.value != obj._h.value, 'the copy shares the library handle'
    c2 = copy.copy(c) if how == 'copy' else copy.deepcopy(c) if how == 'deepcopy' else pickle.loads(pickle.dumps(c))
    c.close()
    # the freed handle's memory is reused by new objects of the same kinds
    junk = [rm.Model(day_length=7 + i % 3) for i in range(50)] + [rm.ThresholdPolicy(i % 11) for i in range(50)]
    after = use(c2)
    assert after == before, (how, before, after)
    c2.close()
    print('copied')
"""


def run_child(maker):
    code = CHILD.format(use=USE, make=MAKERS[maker])
    r = subprocess.run([sys.executable, "-c", code], env=subprocess_env(), capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, f"{maker}: exit {r.returncode}\n{r.stdout}\n{r.stderr}"
    return tuple(r.stdout.split())


# What each class does with a copy: a real copy (a new handle through the C
# API) or a refusal with TypeError; never a shared handle.
EXPECTED = {
    "Model": ("copied", "copied", "copied"),
    "Simulator": ("copied", "copied", "copied"),
    "Abstraction": ("refused", "refused", "refused"),
    "ThresholdPolicy": ("copied", "copied", "copied"),
    "TabularPolicy": ("copied", "copied", "refused"),  # pickling needs the model, which it does not know
    "CallbackPolicy": ("copied", "copied", "refused"),
    "loaded TabularPolicy": ("copied", "copied", "copied"),
    "learner policy (primitive)": ("copied", "copied", "copied"),
    "solver policy": ("copied", "copied", "copied"),
    "Learner": ("refused", "refused", "refused"),
    "Solver": ("refused", "refused", "refused"),
}


@pytest.mark.parametrize("maker", sorted(MAKERS))
def test_copies_never_share_a_handle(maker):
    assert run_child(maker) == EXPECTED[maker]


REFUSALS = """
import copy, pickle, re
import rover_mdp as rm
COARSE = dict(time_step=0.1, battery_step=0.4)
model = rm.Model()
def refused(fn, obj, pattern):
    try:
        fn(obj)
    except TypeError as exc:
        assert re.search(pattern, str(exc)), (pattern, str(exc))
        return
    raise AssertionError(f"{fn.__name__}({type(obj).__name__}) was not refused")
refused(copy.copy, rm.Learner(model), r"Learner cannot be copied or pickled.*Learner.load")
refused(pickle.dumps, rm.Solver(model, "macro", **COARSE), r"Solver cannot be copied or pickled.*policy\\(\\)")
refused(pickle.dumps, rm.TabularPolicy(rm.Abstraction(model), [0] * 60), r"save\\(path, model\\)")
refused(copy.deepcopy, rm.Abstraction(model), r"Abstraction\\(model, \\*bins\\)")
refused(pickle.dumps, rm.CallbackPolicy(rm.Abstraction(model), lambda o, s: 0), r"code, not data")
print("ok")
"""


def test_refusals_say_what_to_do():
    r = subprocess.run([sys.executable, "-c", REFUSALS], env=subprocess_env(), capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0 and r.stdout.strip() == "ok", f"exit {r.returncode}\n{r.stdout}\n{r.stderr}"


def test_solver_policy_pickle_is_its_file(model):
    with rm.Solver(model, "primitive", **COARSE) as s:
        s.run()
        p = s.policy()
    q = pickle.loads(pickle.dumps(p))
    assert q.kind == "solver" and rs.policy_grid(q) == rs.policy_grid(p)
    sim_a, sim_b = rm.Simulator(model, 4), rm.Simulator(model, 4)
    for _ in range(50):
        a = rs.act(p, sim_a)
        assert rs.act(q, sim_b) == a
        sim_a.step(a)
        sim_b.step(a)
        if sim_a.done:
            break
    # a copy of a copy, after both are closed
    r = copy.deepcopy(q)
    p.close()
    q.close()
    assert rm.evaluate(model, r, 200, seed=2).mean == rm.evaluate(model, copy.copy(r), 200, seed=2).mean


def test_altered_policy_pickles_are_refused(model, tmp_path, monkeypatch):
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))  # where the copies' temporary folders go
    lr = rm.Learner(model, seed=3)
    lr.run(200)
    p = lr.policy()
    fn, (model_json, data) = p.__reduce__()
    assert fn(model_json, data).table.tolist() == p.table.tolist()
    with rm.Model(day_length=9) as other:
        with pytest.raises(rm.MismatchError):
            fn(other.to_json(), data)
    with pytest.raises(rm.ParseError):
        fn(model_json, data[: len(data) // 2])
    with pytest.raises(TypeError):
        fn(model_json, "not bytes")
    assert list(tmp_path.iterdir()) == []  # every temporary folder was removed, after failures too


# -- integers ----------------------------------------------------------------


@pytest.fixture(scope="module")
def solved():
    with rm.Model() as m, rm.Solver(m, "macro", **COARSE) as s:
        s.run()
        yield s


@pytest.mark.parametrize(
    "kwargs, error, text",
    [
        ({"threads": 2**32 + 1}, ValueError, "threads = 4294967297 is outside"),
        ({"threads": -1}, ValueError, "threads = -1"),
        ({"threads": 2.0}, TypeError, "threads must be an integer"),
        ({"threads": True}, TypeError, "not a bool"),
        ({"memory_limit": -1}, ValueError, "memory_limit = -1"),
        ({"memory_limit": 2**64}, ValueError, "uint64_t"),
        ({"memory_limit": 1e9}, TypeError, "memory_limit must be an integer"),
        ({"belief_runs": 2**32 + 6}, ValueError, "belief_runs = 4294967302"),
        ({"belief_runs": 6.0}, TypeError, "belief_runs"),
        ({"time_step": "0.1"}, TypeError, "time_step must be a number"),
    ],
)
def test_solver_options_are_checked(model, kwargs, error, text):
    with pytest.raises(error, match=text):
        rm.Solver(model, "macro", **dict(COARSE, **kwargs))


@pytest.mark.parametrize(
    "kwargs, error, text",
    [
        ({"episodes": 2**64 + 5}, ValueError, "episodes = 18446744073709551621 is outside"),
        ({"episodes": 2.5}, TypeError, "episodes must be an integer"),
        ({"episodes": True}, TypeError, "not a bool"),
        ({"seed": -1}, ValueError, "seed = -1"),
        ({"seed": 1.0}, TypeError, "seed"),
        ({"threads": 2**32}, ValueError, "threads"),
    ],
)
def test_lower_arguments_are_checked(solved, kwargs, error, text):
    with pytest.raises(error, match=text):
        solved.lower(**dict({"episodes": 10}, **kwargs))


def test_numpy_integers_are_integers(model, solved):
    assert solved.lower(episodes=np.int64(20), seed=np.uint8(1)).episodes == 20
    with rm.Solver(model, "macro", threads=np.uint32(1), memory_limit=np.int64(10**9), **COARSE):
        pass


def test_leave_to_refuses_a_wrapping_candidate():
    with rm.Model(candidate_sites=3) as m:
        sim = rm.Simulator(m, seed=1)
        assert variants.depart(sim)
        for bad, error in ((2**64, ValueError), (-1, ValueError), (1.0, TypeError), (True, TypeError)):
            with pytest.raises(error, match="candidate"):
                variants.leave_to(sim, bad)
        assert variants.choosing(sim)  # nothing was driven to
        variants.leave_to(sim, np.int64(2))


def test_every_integer_argument_refuses_bools_and_floats(model):
    checks = [
        lambda v: rm.Simulator(model, v),
        lambda v: rm.Simulator(model).reset(1, v),
        lambda v: rm.Abstraction(model, v),
        lambda v: rm.ThresholdPolicy(v),
        lambda v: rm.Learner(model, seed=v),
        lambda v: rm.Learner(model).run(v),
        lambda v: rm.evaluate(model, rm.ThresholdPolicy(3), v),
        lambda v: rm.evaluate(model, rm.ThresholdPolicy(3), 10, seed=v),
        lambda v: rm.compare(model, rm.ThresholdPolicy(3), rm.ThresholdPolicy(4), v),
        lambda v: rm.Simulator(model).step(v),
        lambda v: rm.Simulator(model).decide(v),
    ]
    for i, call in enumerate(checks):
        for bad in (True, 2.0, "2", None):
            with pytest.raises(TypeError):
                call(bad)
                pytest.fail(f"check {i} accepted {bad!r}")
    with pytest.raises(ValueError, match="uint32_t"):
        rm.Abstraction(model, 2**32 + 6)
    with pytest.raises(ValueError, match="uint64_t"):
        rm.ttest(rm.Summary(2**64 + 3, 1.0, 1.0, 0.1, 0.0, 2.0), rm.Summary(10, 1.0, 1.0, 0.3, 0.0, 2.0))


# -- handle arguments ----------------------------------------------------------


def test_wrong_objects_are_type_errors(model, solved):
    sim = rm.Simulator(model)
    pol = solved.policy()
    lr = rm.Learner(model, actions="primitive")
    calls = {
        "variants.depart(None)": lambda: variants.depart(None),
        "variants.choosing(model)": lambda: variants.choosing(model),
        "variants.candidates(1)": lambda: variants.candidates(1),
        "variants.leave_to(None, 0)": lambda: variants.leave_to(None, 0),
        "variants.belief(pol)": lambda: variants.belief(pol),
        "variants.spectrometer_runs(None)": lambda: variants.spectrometer_runs(None),
        "variants.policy_candidate(None, sim)": lambda: variants.policy_candidate(None, sim),
        "variants.policy_candidate(pol, None)": lambda: variants.policy_candidate(pol, None),
        "solver.act(1, 2)": lambda: rs.act(1, 2),
        "solver.act(pol, model)": lambda: rs.act(pol, model),
        "memory_estimate(None)": lambda: rs.memory_estimate(None),
        "policy_grid(None)": lambda: rs.policy_grid(None),
        "policy_grid(sim)": lambda: rs.policy_grid(sim),
        "Learner.warm_start(None)": lambda: lr.warm_start(None),
        "Learner.warm_start(policy)": lambda: lr.warm_start(pol),
        "Policy.choose(None)": lambda: pol.choose(None),
        "Abstraction.index_sim(model)": lambda: rm.Abstraction(model).index_sim(model),
        "Solver(None)": lambda: rm.Solver(None),
    }
    for name, call in calls.items():
        with pytest.raises(TypeError, match="must be a rover_mdp") as info:
            call()
        assert "_handle" not in str(info.value), name


# -- docs/python.md's progress bar ------------------------------------------------


def test_bar_with_keyword_only_set_postfix(model):
    """docs/python.md: set_postfix(mean_return=..., eval_mean=...) is called."""

    class Bar:
        def __init__(self):
            self.n, self.postfix = 0, []

        def update(self, n=1):
            self.n += n

        def set_postfix(self, **kw):
            self.postfix.append(kw)

    bar = Bar()
    rm.Learner(model, seed=9).run(1000, progress=bar, every=250, eval_episodes=20)
    assert bar.n == 1000 and len(bar.postfix) == 4
    assert all(set(p) == {"mean_return", "eval_mean"} for p in bar.postfix)
    bar = Bar()
    rm.Learner(model, seed=9).run(500, progress=bar, every=250)
    assert [set(p) for p in bar.postfix] == [{"mean_return"}] * 2


def test_python_md_progress_example_runs():
    """The progress example of docs/python.md, extracted and run as written
    (with a stand-in tqdm when tqdm is not installed)."""
    import re
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[2] / "docs" / "python.md").read_text()
    m = re.search(r"<!-- progress-example -->\s*```python\n(.*?)```", doc, re.S)
    assert m, "docs/python.md has no progress example marked <!-- progress-example -->"
    code = textwrap.dedent(m.group(1))
    r = subprocess.run([sys.executable, "-c", code], env=subprocess_env(), capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
