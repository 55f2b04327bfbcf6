#!/usr/bin/env bash
# scripts/bench.sh: the performance table of docs/performance.md in one command.
#
#   scripts/bench.sh            configure + build build-bench (Release, benchmarks
#                               on), run everything, print the markdown table
#
# Environment:
#   ROVER_BENCH_BUILD   build directory              (default: <repo>/build-bench)
#   ROVER_BENCH_REPS    repetitions of each benchmark (default: 5; medians reported)
#   ROVER_BENCH_JOBS    build parallelism            (default: 2)
#   ROVER_BENCH_PY_EPISODES  episodes per Python reference timing (default: 20000)
#   ROVER_BENCH_REPRODUCE_ARGS  extra arguments of `rover-mdp reproduce` (default: none)
#   ROVER_BENCH_SKIP_BUILD=1    use the existing build as it is
#
# What it runs (all results land in $BUILD/bench-results/; the table is
# printed and written to $BUILD/bench-results/summary.md):
#   1. rover_bench_core and rover_bench_capi (Google Benchmark) with
#      --benchmark_repetitions=$REPS, medians;
#   2. the threshold-3 episode of the C++ core and of the pure-Python reference
#      (tests/reference/rover_reference.py, same model dumped by the library,
#      same policy and seed) alternately, $REPS pairs: median of the ratios;
#   3. rover_evaluate of 1,000,000 episodes on 1 and 2 threads, interleaved
#      $REPS pairs: median speed-up, process-CPU work ratio, identical results;
#   4. tests/python/bench_python.py if present (the bindings' benchmark);
#   5. `rover-mdp reproduce` end to end if $BUILD/src/cli/rover-mdp exists;
#   6. the allocation check and the behaviour fingerprint of the hot paths.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${ROVER_BENCH_BUILD:-$ROOT/build-bench}
REPS=${ROVER_BENCH_REPS:-5}
JOBS=${ROVER_BENCH_JOBS:-2}
PY_EPISODES=${ROVER_BENCH_PY_EPISODES:-20000}
OUT=$BUILD/bench-results
if [ -x /usr/bin/python3 ]; then PY=/usr/bin/python3; else PY=$(command -v python3); fi

log() { printf '[bench] %s\n' "$*" >&2; }

# --- 1. build -------------------------------------------------------------
if [ "${ROVER_BENCH_SKIP_BUILD:-0}" != 1 ]; then
  gen=()
  if [ ! -f "$BUILD/CMakeCache.txt" ] && command -v ninja >/dev/null; then gen=(-G Ninja); fi
  log "configuring $BUILD (Release, ROVER_BUILD_BENCHMARKS=ON)"
  cmake -S "$ROOT" -B "$BUILD" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release -DROVER_BUILD_BENCHMARKS=ON >/dev/null
  targets=(rover-mdp rover_bench_core rover_bench_capi rover_bench_probe rover_reference_helper)
  # The command (for `reproduce`) and the C side of the Python bindings'
  # benchmark, when the tree has them.
  help=$(cmake --build "$BUILD" --target help 2>/dev/null || true)
  for t in rover-mdp-cli rover-mdp-bench-evaluate; do
    if grep -qE "(^|[ :])$t([: ]|\$)" <<<"$help"; then targets+=("$t"); fi
  done
  log "building ${targets[*]} (-j$JOBS)"
  cmake --build "$BUILD" -j "$JOBS" --target "${targets[@]}" >/dev/null
fi

BIN=$BUILD/tests/bench
REF_HELPER=$BUILD/tests/reference/rover_reference_helper
REF=$ROOT/tests/reference/rover_reference.py
for f in "$BIN/rover_bench_core" "$BIN/rover_bench_capi" "$BIN/rover_bench_probe" "$REF_HELPER"; do
  [ -x "$f" ] || { echo "bench.sh: $f is missing (build failed?)" >&2; exit 1; }
done

rm -rf "$OUT"
mkdir -p "$OUT/pairs"

# --- machine state ----------------------------------------------------------
{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit: $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)$(git -C "$ROOT" diff --quiet 2>/dev/null || echo ' + uncommitted changes')"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) logical CPUs"
  echo "kernel: $(uname -sr)"
  echo "compiler: $(grep -m1 CMAKE_CXX_COMPILER: "$BUILD/CMakeCache.txt" | cut -d= -f2) $("$(grep -m1 CMAKE_CXX_COMPILER: "$BUILD/CMakeCache.txt" | cut -d= -f2)" -dumpfullversion 2>/dev/null || true), build type $(grep -m1 CMAKE_BUILD_TYPE: "$BUILD/CMakeCache.txt" | cut -d= -f2)"
  echo "python (reference): $PY $($PY -c 'import sys; print(sys.version.split()[0])')"
  echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "busiest other processes at start (%CPU command):"
  ps -eo pcpu=,comm= --sort=-pcpu | head -6 | sed 's/^/  /'
} > "$OUT/machine.txt"
cat "$OUT/machine.txt" >&2

# --- 2. the suites ----------------------------------------------------------
gbflags=(--benchmark_repetitions="$REPS" --benchmark_report_aggregates_only=true)
log "rover_bench_core, $REPS repetitions"
"$BIN/rover_bench_core" "${gbflags[@]}" --benchmark_out="$OUT/core.json" --benchmark_out_format=json \
  > "$OUT/core.txt" 2>&1
log "rover_bench_capi, $REPS repetitions"
"$BIN/rover_bench_capi" "${gbflags[@]}" --benchmark_out="$OUT/capi.json" --benchmark_out_format=json \
  > "$OUT/capi.txt" 2>&1

# --- 3. C++ vs the Python reference, side by side ---------------------------
"$REF_HELPER" params > "$OUT/params.json"
log "threshold episode: C++ core vs Python reference, $REPS alternating pairs"
for i in $(seq 1 "$REPS"); do
  "$BIN/rover_bench_core" --benchmark_filter='^BM_Core_ThresholdEpisode/3$' --benchmark_min_time=0.5 \
    --benchmark_format=json > "$OUT/pairs/cpp_$i.json" 2>/dev/null
  "$PY" "$REF" bench --params "$OUT/params.json" --threshold 3 --episodes "$PY_EPISODES" --repetitions 1 \
    > "$OUT/pairs/py_$i.json"
done

# --- 4. parallel evaluation -------------------------------------------------
log "rover_evaluate 1M episodes, 1 vs 2 threads, $REPS interleaved pairs"
"$BIN/rover_bench_probe" speedup "$REPS" 1000000 > "$OUT/speedup.json" || true

# --- 5. Python bindings' benchmark ------------------------------------------
if [ -f "$ROOT/tests/python/bench_python.py" ]; then
  log "tests/python/bench_python.py"
  cbench=()
  [ -x "$BUILD/tests/python/rover-mdp-bench-evaluate" ] && cbench=(--c-bench "$BUILD/tests/python/rover-mdp-bench-evaluate")
  ROVER_MDP_LIBRARY="$BUILD/src/librover-mdp.so.1" PYTHONPATH="$ROOT/bindings/python${PYTHONPATH:+:$PYTHONPATH}" \
    "$PY" "$ROOT/tests/python/bench_python.py" "${cbench[@]}" --repeats "$REPS" --json "$OUT/python_bindings.json" \
    > "$OUT/python_bindings.txt" 2>&1 || echo "(bench_python.py exited with status $?)" >> "$OUT/python_bindings.txt"
fi

# --- 6. rover-mdp reproduce end to end --------------------------------------
CLI=$BUILD/src/cli/rover-mdp
if [ -x "$CLI" ]; then
  log "rover-mdp reproduce ${ROVER_BENCH_REPRODUCE_ARGS:-} x $REPS"
  walls=() cpus=() codes=()
  tmp=$(mktemp -d)
  for i in $(seq 1 "$REPS"); do
    TIMEFORMAT='%R %U %S'
    set +e
    # (no exec in the subshell: bash then loses the timing)
    { time (cd "$tmp" && "$CLI" reproduce ${ROVER_BENCH_REPRODUCE_ARGS:-} > "$OUT/reproduce_$i.txt" 2>&1); } \
      2> "$OUT/reproduce_$i.time"
    code=$?
    set -e
    real=nan user=0 sys=0
    read -r real user sys < "$OUT/reproduce_$i.time" || true
    walls+=("$real")
    cpus+=("$("$PY" -c "print($user + $sys)")")
    codes+=("$code")
  done
  rm -rf "$tmp"
  "$PY" - "$OUT/reproduce.json" "rover-mdp reproduce ${ROVER_BENCH_REPRODUCE_ARGS:-}" "${walls[*]}" "${cpus[*]}" \
    "${codes[*]}" <<'EOF'
import json, sys
out, cmd, walls, cpus, codes = sys.argv[1:6]
json.dump({"command": cmd.strip(), "wall": [float(x) for x in walls.split()],
           "cpu": [float(x) for x in cpus.split()], "exit": [int(x) for x in codes.split()]}, open(out, "w"))
EOF
else
  echo "{\"skipped\": \"$CLI not built\"}" > "$OUT/reproduce.json"
fi

# --- 7. hot-path checks -----------------------------------------------------
log "allocation check and behaviour fingerprint"
"$BIN/rover_bench_probe" alloc > "$OUT/alloc.txt" 2>&1 || true
"$BIN/rover_bench_probe" fingerprint > "$OUT/fingerprint.txt" 2>&1 || true
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$OUT/machine.txt"

# --- the table --------------------------------------------------------------
{
  echo "## rover-mdp performance (scripts/bench.sh, $REPS repetitions, medians)"
  echo
  echo '```'
  cat "$OUT/machine.txt"
  echo '```'
  echo
  "$PY" "$ROOT/tests/bench/report.py" "$OUT"
  echo
  echo "### Allocation check (rover_bench_probe alloc)"
  echo
  cat "$OUT/alloc.txt"
  echo
  echo "### Thread-count invariance and behaviour fingerprint (rover_bench_probe fingerprint)"
  echo
  echo '```'
  cat "$OUT/fingerprint.txt"
  echo '```'
  if [ -f "$OUT/python_bindings.txt" ]; then
    echo
    echo "### Python bindings (tests/python/bench_python.py)"
    echo
    echo '```'
    cat "$OUT/python_bindings.txt"
    echo '```'
  fi
  echo
  echo "Raw results: $OUT (Google Benchmark JSON, per-pair timings, reproduce output)."
} > "$OUT/summary.md"
cat "$OUT/summary.md"
