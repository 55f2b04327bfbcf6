#!/usr/bin/env bash
# The ECP 2001 comparison (docs/learners.md, "hierarchical: measured"): the
# hierarchical learner against flat Q-learning, same abstraction, settings
# and budget, early and late on the learning curve.
#
#   scripts/hierarchical.sh [ROVER_MDP]   (default: build/src/cli/rover-mdp)
#
# For each row (abstraction, action set, epsilon) and each of q and
# hierarchical, learning seeds 1..3 with the paper's alpha (0.01): the
# learner is run to 1,000 episodes, then resumed (bit-identical to an
# uninterrupted run, docs/learners.md) to 10,000, 100,000, 1,000,000 and
# 10,000,000; at each budget its greedy policy is evaluated on the same
# 100,000 episodes (seed 1000003, one thread). Prints one line per budget:
#   SPEC ACTIONS EPSILON ALGORITHM EPISODES MEAN_SEED1 MEAN_SEED2 MEAN_SEED3
# About 10 minutes of CPU.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cli=${1:-$root/build/src/cli/rover-mdp}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ev() {
  "$cli" evaluate --policy "$1" --episodes 100000 --seed 1000003 --threads 1 --format json |
    /usr/bin/python3 -c 'import json,sys; print("%.2f" % json.load(sys.stdin)["mean"])'
}
budgets="1000 10000 100000 1000000 10000000"
while read -r spec actions eps; do
  for alg in q hierarchical; do
    declare -A means=()
    for seed in 1 2 3; do
      f=$work/$seed.json
      prev=""
      for n in $budgets; do
        if [ -z "$prev" ]; then
          "$cli" learn --algorithm "$alg" --actions "$actions" --abstraction "$spec" --epsilon "$eps" \
            --seed "$seed" --episodes "$n" --out "$f" > /dev/null
        else
          "$cli" learn --resume "$f" --episodes "$n" --out "$f.next" > /dev/null
          mv "$f.next" "$f"
        fi
        prev=$n
        means[$n]="${means[$n]:-} $(ev "$f")"
      done
    done
    for n in $budgets; do echo "$spec $actions $eps $alg $n${means[$n]}"; done
    unset means
  done
done <<'ROWS'
time=6 macro 0.3
time=12,battery=4 macro 0.3
time=24,battery=8,storage=3 macro 0.3
time=12,battery=4 primitive 0.1
ROWS
