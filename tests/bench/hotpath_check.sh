#!/usr/bin/env bash
# Hot-path review evidence, independent of timing noise (docs/performance.md):
#
#   1. every malloc of the process (valgrind memcheck's "total heap usage",
#      which counts operator new and Eigen's malloc alike) for N and 3N
#      iterations of each hot path: equal totals mean no allocation per
#      iteration;
#   2. callgrind instruction counts per iteration of each hot path, counted
#      only inside the measured_* functions of rover_bench_probe;
#   3. indirect calls (virtual dispatch, function pointers) in the compiled
#      hot loops, from the disassembly.
#
# usage: tests/bench/hotpath_check.sh [BUILD_DIR]   (default: build-bench; needs valgrind)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BUILD=${1:-$ROOT/build-bench}
PROBE=$BUILD/tests/bench/rover_bench_probe
[ -x "$PROBE" ] || { echo "hotpath_check.sh: $PROBE not built" >&2; exit 1; }
command -v valgrind >/dev/null || { echo "hotpath_check.sh: valgrind is not installed" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

heap() { valgrind "$PROBE" "$@" 2>&1 >/dev/null | sed -n 's/.*total heap usage: \([0-9,]*\) allocs.*/\1/p'; }

echo "## 1. Heap allocations (valgrind memcheck, whole process)"
echo
echo "| hot path | allocs, N = 1000 | allocs, N = 3000 | per iteration |"
echo "|---|---:|---:|---:|"
for m in step capi-step episode investigate learn batch batch-choice; do
  a=$(heap "$m" 1000); b=$(heap "$m" 3000)
  per=$(( (${b//,/} - ${a//,/}) / 2000 ))
  echo "| $m | $a | $b | $per |"
done
echo

echo "## 2. Instructions per iteration (callgrind, inside measured_*)"
echo
echo "| hot path | N | instructions | per iteration |"
echo "|---|---:|---:|---:|"
for spec in "step 200000" "capi-step 200000" "episode 5000" "investigate 50000" "learn 5000" "batch 500" "batch-choice 500"; do
  set -- $spec
  valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" --toggle-collect='*measured_*' "$PROBE" "$1" "$2" \
    >/dev/null 2>&1
  ir=$(sed -n 's/^summary: *\([0-9]*\).*/\1/p' "$tmp/cg.out")
  echo "| $1 | $2 | $ir | $(( ir / $2 )) |"
done
echo "(batch: one iteration is one rover_batch_step of 256 environments)"
echo

echo "## 3. Calls in the compiled hot loops (objdump)"
echo
objdump -d --no-show-raw-insn -C "$PROBE" > "$tmp/dis"
for f in "measured_episode" "measured_step" "measured_investigate" "rover::Learner::learn_episode()" "<rover_sim_step>"; do
  body=$(awk -v f="$f" 'index($0,f) && /^[0-9a-f]+ </ {p=1; next} p && /^$/ {p=0} p' "$tmp/dis")
  ind=$(printf '%s\n' "$body" | grep -cE 'call +\*|jmp +\*' || true)
  calls=$(printf '%s\n' "$body" | { grep -E '\bcall ' || true; } | sed 's/.*call *[0-9a-f]* //' | sort -u | tr '\n' ' ')
  echo "- $f: $ind indirect calls/jumps; direct calls: ${calls:-none}"
done
