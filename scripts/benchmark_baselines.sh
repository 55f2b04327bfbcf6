#!/usr/bin/env bash
# The baselines table of docs/benchmark.md: every learner of `experiment
# learners` (its default list, over both action sets) learned with `learn`
# (seed 1, 1,000,000 episodes, the library's defaults otherwise), the best
# threshold policy and the solver's greedy and lookahead policies, each scored by
# `rover-mdp benchmark` on 100,000 reserved episodes.
#
#   scripts/benchmark_baselines.sh [ROVER_MDP] [WORK_DIR]   (default: build/src/cli/rover-mdp)
#
# Prints one Markdown row per policy with the commands that rerun it.
# EPISODES (default 1000000) sets the learning episodes, THREADS the
# benchmark's threads (results do not depend on them).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cli=${1:-$root/build/src/cli/rover-mdp}
work=${2:-$(mktemp -d)}
mkdir -p "$work"
episodes=${EPISODES:-1000000}
threads=${THREADS:-2}
export ROVER_MDP_BENCHMARK_REFERENCE=${ROVER_MDP_BENCHMARK_REFERENCE:-$root/bindings/python/rover_mdp/benchmark_reference.json}

row() {  # NAME ACTIONS LEARN_COMMAND_OR_DASH POLICY
  "$cli" benchmark --policy "$4" --threads "$threads" --format json > "$work/b.json"
  /usr/bin/python3 - "$work/b.json" "$1" "$2" "$3" "$(basename "$4")" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
name, actions, learn, policy = sys.argv[2:]
rerun = (f"`{learn}` then " if learn != "-" else "") + f"`rover-mdp benchmark --policy {policy}`"
print(f"| {name} | {actions} | {d['mean']:.3f} ({d['se']:.3f}) | {d['score_low']:.1f} to {d['score_high']:.1f} | {rerun} |")
PY
}

best=$(/usr/bin/python3 -c 'import json, os; print(json.load(open(os.environ["ROVER_MDP_BENCHMARK_REFERENCE"]))["zero"]["policy"])')
row "best threshold ($best)" macro - "$best"
for act in macro primitive; do
  "$cli" solve --actions "$act" --episodes 100 --seed 1 --out "$work/solver-$act.json" --format json > /dev/null
  row "solver's greedy policy (default grid)" "$act" "rover-mdp solve --actions $act --out solver-$act.json" \
    "$work/solver-$act.json"
done
# The solver's lookahead policy: its lower bound, the lower end of the
# reference's bracket (scripts/benchmark_reference.sh), so its score starts at 100.
for act in macro primitive; do
  row "solver's lookahead policy (its lower bound)" "$act" - "lookahead:$act"
done
for act in macro primitive; do
  for alg in mc mc-every q sarsa hierarchical; do
    out="$work/$alg-$act.json"
    cmd="rover-mdp learn --algorithm $alg --actions $act --episodes $episodes --seed 1 --out $alg-$act.json"
    if "$cli" learn --algorithm "$alg" --actions "$act" --episodes "$episodes" --seed 1 --out "$out" > /dev/null 2> "$work/err"; then
      row "$alg" "$act" "$cmd" "$out"
    else
      echo "| $alg | $act | refused: $(head -c 200 "$work/err" | tr '\n' ' ') | | \`$cmd\` |"
    fi
  done
done
out="$work/mc-primitive-480.json"
cmd="rover-mdp learn --algorithm mc --actions primitive --abstraction time=12,battery=4 --epsilon 0.1 --episodes $episodes --seed 1 --out mc-primitive-480.json"
"$cli" learn --algorithm mc --actions primitive --abstraction time=12,battery=4 --epsilon 0.1 --episodes "$episodes" \
  --seed 1 --out "$out" > /dev/null
row "mc(time=12,battery=4,epsilon=0.1)" primitive "$cmd" "$out"
