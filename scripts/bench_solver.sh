#!/bin/bash
# The solver's performance figures of docs/performance.md ("The solver"):
# a 1,000,000-episode learning run and the default solve of both action
# sets on 1 and 2 threads, in the same run, each twice.
# Usage: scripts/bench_solver.sh [BUILD_DIR]   (default: build)
set -euo pipefail
BUILD=${1:-build}
R=$BUILD/src/cli/rover-mdp
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
uptime
for rep in 1 2; do
  s=$(date +%s.%N)
  "$R" learn --episodes 1000000 --seed 1 --out "$TMP/learn.json" --format json > /dev/null
  e=$(date +%s.%N)
  echo "learn 1000000 episodes (rep $rep): $(echo "$e - $s" | bc) s wall"
  for t in 1 2; do
    for a in macro primitive; do
      /usr/bin/time -f "%e s wall, peak RSS %M KB" "$R" solve --actions "$a" --threads "$t" --episodes 100000 \
        --format json > "$TMP/solve.json" 2> "$TMP/time"
      echo "solve $a, $t thread(s) (rep $rep): $(grep -o '"seconds": [0-9.]*' "$TMP/solve.json") (the solve);" \
        "$(grep -o '"upper": [0-9.]*' "$TMP/solve.json"); whole command $(cat "$TMP/time")"
    done
  done
  uptime
done
