"""Shared fixtures of the rover_mdp pytest suite.

Run from CTest (tests/python/CMakeLists.txt sets ROVER_MDP_LIBRARY and
PYTHONPATH), or by hand:

    ROVER_MDP_LIBRARY=build-py/src/librover-mdp.so.1 PYTHONPATH=bindings/python \
        /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/python
"""

import os
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
SOURCE_DIR = HERE.parents[1]
BINDINGS = SOURCE_DIR / "bindings" / "python"
if str(BINDINGS) not in sys.path and not os.environ.get("ROVER_MDP_TEST_INSTALLED"):
    sys.path.insert(0, str(BINDINGS))

import rover_mdp as rm  # noqa: E402


@pytest.fixture
def model():
    m = rm.Model()
    yield m
    m.close()


@pytest.fixture
def abstraction(model):
    a = rm.Abstraction(model)
    yield a
    a.close()


def subprocess_env(**extra):
    """Environment for a child interpreter that imports the same rover_mdp."""
    env = dict(os.environ)
    paths = [str(BINDINGS)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p]
    env["PYTHONPATH"] = os.pathsep.join(paths)
    env["ROVER_MDP_LIBRARY"] = rm.library_path
    env.update({k: v for k, v in extra.items() if v is not None})
    for k, v in extra.items():
        if v is None:
            env.pop(k, None)
    return env


def rss_bytes():
    """Resident set size of this process (Linux /proc/self/statm)."""
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE")
