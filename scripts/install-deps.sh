#!/bin/bash
# Installs the Debian packages that building, testing, documenting and
# packaging rover-mdp need. Idempotent: when everything is installed it only
# checks (no apt-get update, a second or so). Run as root (or with sudo on
# PATH). To add a package, add a line to the list below, in its group.
set -euo pipefail

packages=(
    # Build
    cmake
    g++
    make
    pkg-config
    # Libraries used by the core, the CLI and the C tests
    libeigen3-dev
    libboost-math-dev
    libpcg-cpp-dev
    nlohmann-json3-dev
    libcli11-dev
    libcmocka-dev
    # Reference documentation (the 'docs' target) and the manual pages (docs/man)
    doxygen
    scdoc
    # Bindings and their tests (scripts use /usr/bin/python3, not pyenv's)
    python3
    python3-numpy
    python3-pytest
    python3-matplotlib
    python3-setuptools
    python3-wheel
    python3-venv
    python3-pip
    mypy
    luajit
    lua5.1
    # Benchmarks (tests/bench: built by scripts/configure.sh so that ctest's
    # smoke runs keep them compiling; measured by scripts/bench.sh)
    libbenchmark-dev
    # Memory checks
    valgrind
    # Debian packages, lintian, the install test and the ABI guard
    dpkg-dev
    file
    lintian
    abigail-tools
    # rover-mdp-sweep-mpi (src/sweep-mpi) and its tests
    openmpi-bin
    libopenmpi-dev
)
# Extra packages for a one-off run: ROVER_EXTRA_PACKAGES="foo bar" bash scripts/install-deps.sh
# Optional: python3-torch (about 200 MB) for examples/python/ppo.py and its
# test, which are skipped without it; ROVER_WITH_TORCH=1 adds it.
if [ "${ROVER_WITH_TORCH:-0}" = 1 ]; then
    packages+=(python3-torch)
fi
if [ -n "${ROVER_EXTRA_PACKAGES:-}" ]; then
    # shellcheck disable=SC2206 # a space-separated list on purpose
    packages+=(${ROVER_EXTRA_PACKAGES})
fi

missing=()
for pkg in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}\n' "$pkg" 2>/dev/null | grep -qx 'install ok installed'; then
        missing+=("$pkg")
    fi
done
if [ ${#missing[@]} -eq 0 ]; then
    echo "install-deps.sh: all ${#packages[@]} Debian packages are installed"
    exit 0
fi

echo "install-deps.sh: installing ${missing[*]}"
sudo=()
if [ "$(id -u)" -ne 0 ]; then
    command -v sudo > /dev/null || { echo "install-deps.sh: run as root (or install sudo)" >&2; exit 1; }
    sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update
"${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
