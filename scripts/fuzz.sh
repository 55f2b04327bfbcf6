#!/usr/bin/env bash
# Build and run the libFuzzer targets (docs/hardening.md).
#
#   scripts/fuzz.sh [--build-only] [--seed] [--merge] [--merge-only] [--time SECONDS] [TARGET...]
#
# TARGET is params, files, api, sweep or solver (default: all five, one after
# the other; sweep is the sweep file reader of src/sweep, solver the
# solver-policy reader).
#   --build-only  configure and build build-fuzz (clang-14), run nothing
#   --seed        regenerate tests/fuzz/seeds/TARGET with the library
#                 (make_fuzz_seeds: valid files it wrote, plus malformed ones)
#   --time S      seconds per target (default 600)
#   --merge       after each run, minimise the grown corpus back into
#                 tests/fuzz/corpus/TARGET with -merge=1 -use_counters=0 (one
#                 input per new edge, so the saved corpus stays a few hundred
#                 small files)
#   --merge-only  only that minimisation, from build-fuzz/fuzz-corpus/TARGET
#
# FUZZ_ARGS adds libFuzzer flags to the fuzzing runs (e.g. "-len_control=0").
#
# Each run uses one core (-jobs=1 -workers=1, nice 10), starts from the saved
# corpus, the seeds and the regression inputs and writes a log to
# build-fuzz/fuzz-logs/TARGET.log, whose last "#N ... cov: ... ft: ..." line
# and stat:: lines give the executions and coverage recorded in
# docs/hardening.md. Crashes are
# written to build-fuzz/fuzz-artifacts/TARGET/; copy a reproducer into
# tests/fuzz/regressions/TARGET/ once the bug is fixed.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=${ROVER_FUZZ_BUILD:-$root/build-fuzz}
cc=${CC_FUZZ:-clang-14}
cxx=${CXX_FUZZ:-clang++-14}
seconds=600
build_only=0
seed=0
merge=0
merge_only=0
targets=()

while [ $# -gt 0 ]; do
  case $1 in
    --build-only) build_only=1 ;;
    --seed) seed=1 ;;
    --merge) merge=1 ;;
    --merge-only) merge=1; merge_only=1 ;;
    --time) seconds=$2; shift ;;
    params|files|api|sweep|solver) targets+=("$1") ;;
    -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
    *) echo "fuzz.sh: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
[ ${#targets[@]} -gt 0 ] || targets=(params files api sweep solver)

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
    -DROVER_BUILD_FUZZERS=ON -DBUILD_TESTING=ON -DROVER_BUILD_CLI=OFF
fi
make_targets=(make_fuzz_seeds)
for t in "${targets[@]}"; do make_targets+=("fuzz_$t" "replay_$t"); done
nice -n 10 cmake --build "$build" -j2 --target "${make_targets[@]}"
[ $build_only = 1 ] && exit 0

corpus=$root/tests/fuzz/corpus
seeds=$root/tests/fuzz/seeds
regress=$root/tests/fuzz/regressions
dict=$root/tests/fuzz/json.dict
logs=$build/fuzz-logs
mkdir -p "$logs"

if [ $seed = 1 ]; then
  rm -rf "$build/fuzz-seeds"
  "$build/tests/fuzz/make_fuzz_seeds" "$build/fuzz-seeds"
  for t in params files api solver; do
    rm -rf "${seeds:?}/$t" && mkdir -p "$seeds/$t"
    cp "$build/fuzz-seeds/$t/"* "$seeds/$t/"
  done
fi

# Leaks are checked per input; -rss_limit_mb guards the 16 MiB documents.
common=(-jobs=1 -workers=1 -timeout=30 -rss_limit_mb=3072 -max_len=65536 -print_final_stats=1)
# shellcheck disable=SC2206
common+=(${FUZZ_ARGS:-})

for t in "${targets[@]}"; do
  work=$build/fuzz-corpus/$t
  art=$build/fuzz-artifacts/$t
  mkdir -p "$work" "$art"
  cp -n "$corpus/$t/"* "$work/" 2>/dev/null || true
  extra=()
  [ "$t" != api ] && extra+=(-dict="$dict")
  # A solver-policy seed of the default model holds about 60 KB of payload.
  [ "$t" = solver ] && extra+=(-max_len=262144)
  if [ $merge_only = 0 ]; then
  echo "fuzz.sh: $t for ${seconds}s -> $logs/$t.log"
  start=$(date +%s)
  # With -jobs, libFuzzer writes the fuzzing job's output to ./fuzz-0.log:
  # run it in a directory of its own and keep that log as TARGET.log.
  jobdir=$logs/$t.job
  rm -rf "$jobdir" && mkdir -p "$jobdir"
  set +e
  (cd "$jobdir" &&
   ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1 \
   UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
   nice -n 10 "$build/tests/fuzz/fuzz_$t" "${common[@]}" "${extra[@]}" \
     -max_total_time="$seconds" -artifact_prefix="$art/" \
     "$work" "$seeds/$t" "$regress/$t" >"$logs/$t.driver.log" 2>&1)
  rc=$?
  set -e
  cat "$jobdir"/fuzz-*.log >"$logs/$t.log" 2>/dev/null || cp "$logs/$t.driver.log" "$logs/$t.log"
  end=$(date +%s)
  last=$(grep -aE '^#[0-9]+[[:space:]].*cov: ' "$logs/$t.log" | tail -1 || true)
  echo "fuzz.sh: $t exit $rc after $((end - start))s; last status: ${last:-none (see the log)}"
  grep -aE '^stat::' "$logs/$t.log" || true
  ls "$art" | sed 's/^/fuzz.sh:   artifact: /' || true
  fi
  if [ $merge = 1 ]; then
    rm -rf "$work.min" && mkdir -p "$work.min"
    nice -n 10 "$build/tests/fuzz/fuzz_$t" -merge=1 -use_counters=0 "${extra[@]}" -rss_limit_mb=3072 -timeout=30 \
      "$work.min" "$work" >"$logs/$t.merge.log" 2>&1
    rm -rf "${corpus:?}/$t" && mkdir -p "$corpus/$t" && cp "$work.min/"* "$corpus/$t/"
    echo "fuzz.sh: $t corpus minimised to $(ls "$corpus/$t" | wc -l) files, $(du -sb "$corpus/$t" | cut -f1) bytes"
    # Coverage of what CI replays: the saved corpus, the seeds, the regressions.
    (cd "$logs" && nice -n 10 "$build/tests/fuzz/fuzz_$t" -runs=0 "$corpus/$t" "$seeds/$t" "$regress/$t" 2>&1 |
       grep -aE '^#[0-9]+[[:space:]]+(INITED|DONE)' | tail -1 | sed "s/^/fuzz.sh: $t saved corpus replay: /") || true
  fi
done
