#!/bin/bash
# Configures build/ the way scripts/test.sh and scripts/reproduce.sh share
# it: Release, tests on, static library too, and the benchmarks (their
# smoke runs are tests, so that they keep compiling; scripts/bench.sh
# measures). Extra arguments go to cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build \
    -DCMAKE_BUILD_TYPE=Release \
    -DBUILD_TESTING=ON \
    -DROVER_BUILD_STATIC=ON \
    -DROVER_BUILD_BENCHMARKS=ON \
    "$@"
