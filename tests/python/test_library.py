"""Loading the library, versions, lookup order."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import rover_mdp as rm
from rover_mdp import _lib
from conftest import BINDINGS, subprocess_env


def test_loaded_library_is_the_requested_one():
    wanted = os.environ.get("ROVER_MDP_LIBRARY")
    if not wanted:
        pytest.skip("ROVER_MDP_LIBRARY not set")
    assert rm.library_path == wanted


def test_versions_agree_with_the_library():
    assert rm.abi_version() == _lib.ABI_VERSION == 1
    n = rm.version_number()
    major, minor, patch = (int(x) for x in rm.version().split("."))
    assert n == major * 10000 + minor * 100 + patch
    assert n >= _lib.HEADER_VERSION_NUMBER
    assert rm.__version__ == rm.version()


def test_every_prototype_is_declared():
    for name, (restype, argtypes) in _lib._PROTOTYPES.items():
        fn = getattr(_lib.lib, name)
        assert fn.argtypes == argtypes, name
        assert fn.restype is restype, name
    for name in _lib._HOT:  # the GIL-keeping bindings of the step path
        fn = getattr(_lib.hot, name)
        assert fn.argtypes == _lib._PROTOTYPES[name][1] and fn.restype is _lib._PROTOTYPES[name][0], name


def test_prototypes_cover_the_version_script():
    """Every symbol of src/rover-mdp.map has a declaration, and nothing else."""
    mapfile = Path(__file__).resolve().parents[2] / "src" / "rover-mdp.map"
    if not mapfile.exists():
        pytest.skip("source tree not available")
    names = {
        line.strip().rstrip(";")
        for line in mapfile.read_text().splitlines()
        if line.strip().startswith("rover_") and line.strip().endswith(";")
    }
    from rover_mdp import solver as _solver  # the experimental solver family declares its own
    from rover_mdp import variants as _variants  # and so does the variants family

    from rover_mdp import learner as _learner  # and so does the experimental learner family
    from rover_mdp import benchmarking as _benchmarking  # the benchmark family
    from rover_mdp import env as _env  # the batch's experimental time limit

    assert not set(_lib._PROTOTYPES) & set(_solver._PROTOTYPES)
    assert not set(_lib._PROTOTYPES) & set(_learner._PROTOTYPES)
    assert not set(_lib._PROTOTYPES) & set(_variants._PROTOTYPES)
    for extra in (_benchmarking, _env):
        assert not set(_lib._PROTOTYPES) & set(extra._PROTOTYPES)
    assert names == (set(_lib._PROTOTYPES) | set(_solver._PROTOTYPES) | set(_learner._PROTOTYPES)
                     | set(_variants._PROTOTYPES) | set(_benchmarking._PROTOTYPES) | set(_env._PROTOTYPES))


def _run(code, **env):
    return subprocess.run([sys.executable, "-c", code], env=subprocess_env(**env), capture_output=True, text=True)


def test_bad_environment_path_is_an_import_error_naming_it():
    r = _run("import rover_mdp", ROVER_MDP_LIBRARY="/nonexistent/librover-mdp.so.1")
    assert r.returncode != 0
    assert "ImportError" in r.stderr and "/nonexistent/librover-mdp.so.1" in r.stderr


def test_build_tree_fallback(tmp_path):
    """Without ROVER_MDP_LIBRARY and without a system library, the package
    finds build*/src/librover-mdp.so.1 above its own directory."""
    # Asked in a fresh process: in this one the library is loaded already, and
    # the dynamic loader would find it by its SONAME.
    probe = subprocess.run(
        [sys.executable, "-c", "import ctypes; ctypes.CDLL('librover-mdp.so.1')"],
        env=subprocess_env(LD_LIBRARY_PATH=None),
        capture_output=True,
    )
    if probe.returncode == 0:
        pytest.skip("a system librover-mdp.so.1 is installed; it takes precedence")
    root = tmp_path / "tree"
    shutil.copytree(BINDINGS / "rover_mdp", root / "bindings" / "python" / "rover_mdp")
    (root / "build-x" / "src").mkdir(parents=True)
    target = root / "build-x" / "src" / "librover-mdp.so.1"
    target.symlink_to(os.path.realpath(rm.library_path))
    env = subprocess_env(ROVER_MDP_LIBRARY=None, PYTHONPATH=str(root / "bindings" / "python"), LD_LIBRARY_PATH=None)
    env["PYTHONPATH"] = str(root / "bindings" / "python")
    r = subprocess.run(
        [sys.executable, "-c", "import rover_mdp; print(rover_mdp.library_path); print(rover_mdp.__file__)"],
        env=env,
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    path, pkg = r.stdout.split()
    assert path == str(target)
    assert pkg.startswith(str(root))


def test_status_names_come_from_the_library():
    for status in (0, -1, -2, -3, -4, -5, -6, -7, -8, -9, -100, -55):
        assert _lib.lib.rover_status_name(status).decode() == rm.errors._NAMES.get(status, "ROVER_E_UNKNOWN")
