#!/usr/bin/env bash
# Shaping and warm starts from a policy, measured (docs/learners.md,
# "Shaping and warm start from a policy: measured").
#
#   scripts/shaping.sh [ROVER_MDP]   (default: build/src/cli/rover-mdp)
#
# The primitive solve at the default grid (1/32 h x 0.1 Ah) is saved once;
# its arrival values are the potential and its greedy policy one of the warm
# starts. Learners over the primitive actions at the paper's abstraction
# (time=6) and settings (alpha 0.01, epsilon 0.3), seeds 1..3:
#   part 1: q and sarsa, unshaped or shaped (--potential), at 10^4, 10^5, 10^6 episodes;
#   part 2: q, cold or warm-started from threshold:3 (the best threshold of
#           release 1.1) or from the solver's policy (100,000 evaluation
#           episodes, seed = learning seed + 1), at 1, 10^4, 10^5, 10^6 episodes;
#   part 3: part 2 with one storage bin per value (time=6,storage=5; the
#           rows are tagged ALGORITHM@storage=5).
# Each greedy policy is evaluated on the same 100,000 episodes (seed
# 1000003, one thread). Prints one line per row:
#   ALGORITHM MODE EPISODES MEAN_SEED1 MEAN_SEED2 MEAN_SEED3
# and the solver policy's and threshold 3's own scores on those episodes.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cli=${1:-$root/build/src/cli/rover-mdp}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ev() {  # a policy file, or --threshold K
  if [ "$1" = --threshold ]; then set -- --threshold "$2"; else set -- --policy "$1"; fi
  "$cli" evaluate "$@" --episodes 100000 --seed 1000003 --threads 1 --format json |
    /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["mean"])'
}
solver=$work/primitive.solver
"$cli" solve --actions primitive --episodes 1000 --threads 1 --out "$solver" > /dev/null
echo "solver-policy - - $(ev "$solver")"
echo "threshold:3 - - $(ev --threshold 3)"
row() {  # ALGORITHM[@storage=5] MODE EPISODES -- extra learn arguments
  local alg=${1%@*} mode=$2 n=$3 ab=time=6
  [ "$1" = "$alg" ] || ab=time=6,${1#*@}
  local line="$1 $mode $n"
  shift 4
  for seed in 1 2 3; do
    "$cli" learn --seed "$seed" --episodes "$n" --algorithm "$alg" --actions primitive --abstraction "$ab" "$@" \
      --out "$work/l.json" > /dev/null
    line="$line $(ev "$work/l.json")"
  done
  echo "$line"
}
for alg in q sarsa; do
  for n in 10000 100000 1000000; do
    row "$alg" unshaped "$n" --
    row "$alg" shaped "$n" -- --potential "$solver"
  done
done
for alg in q q@storage=5; do
  for n in 1 10000 100000 1000000; do
    row "$alg" cold "$n" --
    row "$alg" warm-threshold:3 "$n" -- --warm-start-policy threshold:3
    row "$alg" warm-solver "$n" -- --warm-start-policy "$solver"
  done
done
