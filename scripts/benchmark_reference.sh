#!/usr/bin/env bash
# Regenerates the benchmark's reference figures (docs/benchmark.md),
# bindings/python/rover_mdp/benchmark_reference.json: the one file that
# `rover-mdp benchmark`, rover_mdp.benchmark() and
# RoverEnv.get_normalized_score() read (installed beside the command, and
# shipped inside the Python package).
#
#   scripts/benchmark_reference.sh [ROVER_MDP]   (default: build/src/cli/rover-mdp)
#
# Rerun it whenever the solver's bracket or the model's defaults change.
#   zero:    the best threshold policy, chosen by `thresholds` on its own
#            episodes (seed 7, 100,000 per threshold), then run on the
#            benchmark's reserved episodes;
#   optimum: per action set, the solver's upper bound at the default grid
#            (`solve`) and, as the lower end, its lookahead policy (the
#            solver's lower bound, `lookahead:SET`) run on the benchmark's
#            reserved episodes.
# EPISODES (default 100000) sets the episodes of the benchmark runs.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cli=${1:-$root/build/src/cli/rover-mdp}
episodes=${EPISODES:-100000}
out=$root/bindings/python/rover_mdp/benchmark_reference.json
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$cli" thresholds --episodes 100000 --seed 7 --format json > "$work/thresholds.json"
best=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["best_threshold"])' "$work/thresholds.json")
"$cli" benchmark --policy "threshold:$best" --episodes "$episodes" --raw --format json > "$work/zero.json"
for act in macro primitive; do
  "$cli" solve --actions "$act" --episodes 100 --seed 1 --quiet --format json > "$work/solve-$act.json"
  "$cli" benchmark --policy "lookahead:$act" --episodes "$episodes" --raw --quiet --format json > "$work/lower-$act.json"
done
version=$("$cli" --version | head -n 1)

/usr/bin/python3 - "$work" "$out" "$best" "$version" <<'PY'
import json, os, sys, tempfile
work, out, best, version = sys.argv[1:]
load = lambda name: json.load(open(os.path.join(work, name)))
zero = load("zero.json")
doc = {
    "format": "rover-mdp-benchmark-reference",
    "version": 1,
    "model_fingerprint": load("thresholds.json")["model_fingerprint"],
    "generated_by": "scripts/benchmark_reference.sh",
    "library": version,
    "episodes": zero["episodes"],
    "first_seed": zero["first_seed"],
    "streams": zero["streams"],
    "zero": {"policy": f"threshold:{best}", "mean": zero["mean"], "se": zero["se"],
             "chosen_by": "rover-mdp thresholds --episodes 100000 --seed 7"},
    "optimum": {},
}
for act in ("macro", "primitive"):
    solve, lower = load(f"solve-{act}.json"), load(f"lower-{act}.json")
    doc["optimum"][act] = {
        "upper": solve["upper"],
        "lower": lower["mean"],
        "lower_se": lower["se"],
        "grid": {"time_step": solve["grid"]["time_step"], "battery_step": solve["grid"]["battery_step"]},
    }
# The project's save rule: a new temporary beside the file, then a rename.
fd, tmp = tempfile.mkstemp(prefix=".rover-tmp.", dir=os.path.dirname(out))
try:
    with os.fdopen(fd, "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
        f.flush()
        os.fsync(f.fileno())
    os.chmod(tmp, 0o644)
    os.replace(tmp, out)
except BaseException:
    os.unlink(tmp)
    raise
print(f"wrote {out}")
PY
