#!/usr/bin/env bash
# The solver's upper bound over a grid of time and battery steps, and a fit
# of how each step adds to it (docs/solver.md, "Where the gap comes from").
#
#   scripts/solver_gap.sh [ROVER_MDP]   (default: build/src/cli/rover-mdp)
#
# Prints a Markdown table (one row per action set and grid; the primitive set
# skips the 1/256 h rows, which need over 1 GB) and then the least-squares
# fit upper = U0 + alpha h + beta a + gamma h a + delta a^2 per action set.
# One thread; the upper bounds are deterministic, the times depend on the
# machine. No lower bound is printed: a level needs at least 100,000
# episodes of a seed of its own (docs/solver.md, "Convergence"); each solve
# here simulates one episode of a coarse lookahead, only to keep it cheap.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cli=${1:-$root/build/src/cli/rover-mdp}
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
for act in macro primitive; do
  for ts in 0.03125 0.015625 0.0078125 0.00390625; do
    for bs in 0.1 0.05 0.025; do
      if [ "$act" = primitive ] && [ "$ts" = 0.00390625 ]; then continue; fi
      "$cli" solve --actions "$act" --time-step "$ts" --battery-step "$bs" --episodes 1 \
        --lookahead-time-step 0.1 --lookahead-battery-step 1 --threads 1 --format json | /usr/bin/python3 -c '
import json, sys
d = json.load(sys.stdin)
print(sys.argv[1], d["grid"]["time_step"], d["grid"]["battery_step"], repr(d["upper"]), d["seconds"],
      d["memory_bytes"])' "$act" >> "$rows"
    done
  done
done
/usr/bin/python3 - "$rows" <<'PY'
import sys
import numpy as np
rows = [line.split() for line in open(sys.argv[1])]
names = {0.03125: "1/32", 0.015625: "1/64", 0.0078125: "1/128", 0.00390625: "1/256"}
print("| actions | time step (h) | battery step (Ah) | upper | solve time (s, 1 thread) | memory MB (estimate) |")
print("|---|---|---|---|---|---|")
for r in rows:
    print(f"| {r[0]} | {names.get(float(r[1]), r[1])} | {r[2]} | {float(r[3]):.3f} | {float(r[4]):.1f} | "
          f"{int(r[5]) / 1e6:.0f} |")
print()
print("| actions | U0 | alpha | beta | gamma | delta | largest residual |")
print("|---|---|---|---|---|---|---|")
for act in ("macro", "primitive"):
    r = [x for x in rows if x[0] == act]
    h = np.array([float(x[1]) for x in r])
    a = np.array([float(x[2]) for x in r])
    u = np.array([float(x[3]) for x in r])
    A = np.c_[np.ones_like(h), h, a, h * a, a * a]
    c = np.linalg.lstsq(A, u, rcond=None)[0]
    print(f"| {act} | {c[0]:.2f} | {c[1]:.1f} | {c[2]:.2f} | {c[3]:.1f} | {c[4]:.1f} | {np.abs(A @ c - u).max():.2f} |")
PY
