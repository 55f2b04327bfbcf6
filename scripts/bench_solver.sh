#!/bin/bash
# The solver's performance figures of docs/performance.md ("The solver"):
# a 1,000,000-episode learning run and the default solve of both action
# sets on 1 and 2 threads, in the same run, each twice; then the speed-up
# from alternating rounds (below).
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

# The speed-up, measured so that the machine's drift cannot favour either
# count: 1- and 2-thread solves alternate, ROUNDS times (default 9), and the
# medians of the solve's own time (the JSON "seconds") are compared. With
# taskset, the 1-thread solve is also timed pinned to each CPU: a virtual
# machine's CPUs need not run this code at the same speed, and the speed-up
# is then bounded by the slower one (docs/performance.md).
ROUNDS=${ROUNDS:-9}
# The solve's "seconds" of the command given (a solve, possibly under taskset).
secs() { "$@" --episodes 10 --format json | grep -o '"seconds": [0-9.]*' | cut -d' ' -f2; }
median() { sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }
for a in macro primitive; do
  : > "$TMP/t1"; : > "$TMP/t2"
  for _ in $(seq "$ROUNDS"); do
    secs "$R" solve --actions "$a" --threads 1 >> "$TMP/t1"
    secs "$R" solve --actions "$a" --threads 2 >> "$TMP/t2"
  done
  m1=$(median < "$TMP/t1"); m2=$(median < "$TMP/t2")
  echo "speed-up $a: 1 thread median $m1 s, 2 threads median $m2 s over $ROUNDS alternating rounds:" \
    "$(awk -v a="$m1" -v b="$m2" 'BEGIN {printf "%.2fx", a / b}')"
  if command -v taskset > /dev/null; then
    for cpu in $(seq 0 $(( $(nproc) - 1 ))); do
      : > "$TMP/tc"
      for _ in 1 2 3; do secs taskset -c "$cpu" "$R" solve --actions "$a" --threads 1 >> "$TMP/tc"; done
      echo "  1 thread pinned to CPU $cpu: median of 3 $(median < "$TMP/tc") s"
    done
  fi
done
uptime
