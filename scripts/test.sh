#!/bin/bash
# The whole test suite, as CI runs it:
#   install dependencies, configure build/ (Release, tests on), build with
#   2 jobs, run every CTest test (2 at a time), build the Doxygen reference
#   ('docs').
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/configure.sh
cmake --build build -j"${ROVER_JOBS:-2}"
ctest --test-dir build -j"${ROVER_JOBS:-2}" --output-on-failure
cmake --build build --target docs
echo "test.sh: all tests passed and the reference documentation built (build/docs/html)"
