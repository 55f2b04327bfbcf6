#!/bin/bash
# Reproduces the paper's experiments: installs dependencies, builds the
# rover-mdp command in build/ and runs `rover-mdp reproduce`. Arguments are
# passed to it (see `build/src/cli/rover-mdp reproduce --help`).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/configure.sh
# grep reads the whole list (no -q), so that the pipe never breaks under pipefail.
if ! cmake --build build --target help | grep 'rover-mdp-cli' > /dev/null; then
    echo "reproduce.sh: this tree has no rover-mdp command yet (src/cli, target rover-mdp-cli)." >&2
    exit 1
fi
cmake --build build --target rover-mdp-cli -j"${ROVER_JOBS:-2}"
cli=build/src/cli/rover-mdp
if [ ! -x "$cli" ]; then
    echo "reproduce.sh: $cli was not built" >&2
    exit 1
fi
exec "$cli" reproduce "$@"
