#!/bin/bash
# `pip install ./bindings/python` offline, in a fresh virtual environment that
# sees only Debian's packages (python3-venv, python3-pip, python3-setuptools,
# python3-wheel, python3-numpy), exactly as docs/python.md says; then the
# installed package is used from outside the source tree: its metadata, its
# py.typed, Gymnasium's checks when a Gymnasium is given, copies and pickles.
# A second install bundles the library (ROVER_MDP_BUNDLE_LIBRARY) and must
# work without ROVER_MDP_LIBRARY.
#   pip_install_check.sh SOURCE_DIR LIBRARY WORK_DIR VERSION [GYMNASIUM_DIR]
set -euo pipefail
src=$1 lib=$2 work=$3 version=$4 gym=${5:-}
rm -rf "$work"
mkdir -p "$work"
# pip builds in the tree it is given: a copy keeps build/ and *.egg-info out of the source.
cp -r "$src/bindings/python" "$work/src"
/usr/bin/python3 -m venv --system-site-packages "$work/venv"
py="$work/venv/bin/python"
export PIP_NO_INDEX=1 PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_CACHE_DIR=1 PYTHONDONTWRITEBYTECODE=1
"$py" -m pip install --no-build-isolation "$work/src" > "$work/pip.log" 2>&1 || { cat "$work/pip.log"; exit 1; }
echo "ok - pip install --no-build-isolation (offline) into $work/venv"

check=$(cat <<'PY'
import copy, importlib.metadata as md, os, pickle, sys
import numpy as np
import rover_mdp as rm
version, expect_lib = sys.argv[1], sys.argv[2]
here = os.path.dirname(rm.__file__)
assert here.startswith(sys.prefix), f"rover_mdp imported from {here}, not the venv {sys.prefix}"
assert md.version("rover-mdp") == version, md.version("rover-mdp")
assert os.path.exists(os.path.join(here, "py.typed"))
assert os.path.exists(os.path.join(here, "benchmark_reference.json"))  # the benchmark's figures ship
assert rm.normalized_score(rm.benchmarking.benchmark_reference()["zero"]["mean"]) == (0.0, 0.0)
assert os.path.realpath(rm.library_path) == os.path.realpath(expect_lib), rm.library_path
env = rm.RoverEnv()
env.reset(seed=3)
env.step(1)
for c in (copy.deepcopy(env), pickle.loads(pickle.dumps(env))):
    a, b = env.step(0), c.step(0)
    assert np.array_equal(a[0], b[0]) and a[1:] == b[1:]
    env.reset(seed=3); env.step(1)
try:
    import gymnasium
except ImportError:
    print("ok - no gymnasium on the path: its checks skipped")
else:
    from gymnasium.utils.env_checker import check_env
    from gymnasium.wrappers.vector import DictInfoToList
    check_env(gymnasium.make("RoverMDP-v0").unwrapped, skip_render_check=True)
    v = DictInfoToList(gymnasium.make_vec("RoverMDP-v0", num_envs=3, max_episode_steps=10))
    v.reset(seed=1)
    for _ in range(10):
        _, _, _, trunc, infos = v.step(v.action_space.sample())
    assert trunc.all() and infos == [{}, {}, {}]  # truncated, as under TimeLimit
    print("ok - gymnasium", gymnasium.__version__, "check_env, make_vec(max_episode_steps=10), DictInfoToList")
print("ok - installed rover_mdp", md.version("rover-mdp"), "loads", rm.library_path)
PY
)
pypath=""
[ -n "$gym" ] && pypath="$gym:$gym/stubs"
(cd "$work" && env -u PYTHONPATH ${pypath:+PYTHONPATH=$pypath} ROVER_MDP_LIBRARY="$lib" "$py" -c "$check" "$version" "$lib")

# The bundling option: the package carries its own librover-mdp.so.1.
ROVER_MDP_BUNDLE_LIBRARY="$lib" "$py" -m pip install --no-build-isolation --no-deps --force-reinstall "$work/src" \
    > "$work/pip-bundle.log" 2>&1 || { cat "$work/pip-bundle.log"; exit 1; }
bundled=$(ls "$work"/venv/lib/python3*/site-packages/rover_mdp/_libs/librover-mdp.so.1)
(cd "$work" && env -u PYTHONPATH -u ROVER_MDP_LIBRARY "$py" -c "$check" "$version" "$bundled")
echo "ok - ROVER_MDP_BUNDLE_LIBRARY: the installed package loads its bundled library"
"$py" -m pip uninstall -y rover-mdp > /dev/null
echo "ok - pip uninstall"
