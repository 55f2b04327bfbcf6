#!/usr/bin/env bash
# Warm start against a cold start (docs/learners.md, "Warm start").
#
#   scripts/warm_start.sh [ROVER_MDP]   (default: build/src/cli/rover-mdp)
#
# For the paper's abstraction (time=6) and the same with one storage bin per
# value (time=6,storage=5): a macro mc learner of 1,000,000 episodes (seed
# 1), then primitive mc learners of the same abstraction, seeds 1..3, with
# epsilon 0.3 and 0.1, warm-started from it or not, at budgets 1 to
# 1,000,000 episodes. Each greedy policy is evaluated on the same 100,000
# episodes (seed 1000003, one thread). Prints one line per row:
#   SPEC EPSILON EPISODES cold|warm MEAN_SEED1 MEAN_SEED2 MEAN_SEED3
# (and SPEC macro - - MEAN for the macro learner). About 1 minute of CPU.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cli=${1:-$root/build/src/cli/rover-mdp}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ev() {
  "$cli" evaluate --policy "$1" --episodes 100000 --seed 1000003 --threads 1 --format json |
    /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["mean"])'
}
for spec in time=6 time=6,storage=5; do
  macro=$work/macro.json
  "$cli" learn --seed 1 --episodes 1000000 --abstraction "$spec" --out "$macro" > /dev/null
  echo "$spec macro - - $(ev "$macro")"
  for eps in 0.3 0.1; do
    for n in 1 10000 100000 1000000; do
      for mode in cold warm; do
        extra=()
        if [ "$mode" = warm ]; then extra=(--warm-start "$macro"); fi
        line="$spec $eps $n $mode"
        for seed in 1 2 3; do
          "$cli" learn --seed "$seed" --episodes "$n" --epsilon "$eps" --abstraction "$spec" --actions primitive \
            "${extra[@]}" --out "$work/p.json" > /dev/null
          line="$line $(ev "$work/p.json")"
        done
        echo "$line"
      done
    done
  done
done
