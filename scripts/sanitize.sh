#!/usr/bin/env bash
# Sanitizer runs of the test suite (docs/hardening.md).
#
#   scripts/sanitize.sh [asan] [tsan] [--full] [--bindings]   (default: asan tsan)
#
# asan  configures build-asan with -DROVER_SANITIZE=address,undefined
#       (RelWithDebInfo, tests on, gcc) and runs every test that executes the
#       library's code in a sanitized process: labels c, fuzz-replay,
#       hardening, cli, reference and sweep (build-asan is configured
#       without rover-mdp-sweep-mpi: Open MPI's own allocations would be
#       reported as leaks, so the sweep tests run without their MPI parts). The "statistical" reproduction runs of
#       the paper's tables are left out unless --full is given (long Monte
#       Carlo runs over the code paths the unit tests already cover).
#       python and lua tests load the library into a non-sanitized
#       interpreter: they run only with --bindings, with the ASan runtime and
#       libstdc++ preloaded (LD_PRELOAD), leak detection off (the interpreters
#       keep memory at exit) and the quarantine off (the Python memory-growth
#       tests measure RSS); python-bench-smoke is left out. bench, package,
#       install, consumer, abi, symbols, headers and docs test build
#       products, not memory behaviour, and are left out.
# tsan  configures build-tsan with -DROVER_SANITIZE=thread and runs the tests
#       labelled "threads" (tests/c/test_threads.c and
#       tests/fuzz/stress_threads.c).
#
# Both stop at the first report: ASAN_OPTIONS=detect_leaks=1:abort_on_error=1,
# UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1, TSAN_OPTIONS=halt_on_error=1.
# ROVER_JOBS (default 2) sets the build and test parallelism.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
jobs=${ROVER_JOBS:-2}
full=0
bindings=0
runs=()
for a in "$@"; do
  case $a in
    asan|tsan) runs+=("$a") ;;
    --full) full=1 ;;
    --bindings) bindings=1 ;;
    -h|--help) sed -n '2,28p' "$0"; exit 0 ;;
    *) echo "sanitize.sh: unknown argument $a" >&2; exit 2 ;;
  esac
done
[ ${#runs[@]} -gt 0 ] || runs=(asan tsan)

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1

configure() { # dir sanitizers
  cmake -S "$root" -B "$1" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=ON \
    -DROVER_SANITIZE="$2" -DROVER_BUILD_STATIC=OFF -DROVER_BUILD_BENCHMARKS=OFF \
    -DROVER_BUILD_FUZZERS=OFF -DROVER_BUILD_SWEEP_MPI=OFF >/dev/null
}

# Build only what the selected tests run: the targets named by their commands
# (an executable of the build tree, or the CLI a script test drives).
# Build only what the selected tests run: the executables their commands
# name (read from the generated CTestTestfile.cmake files, since CTest shows
# no command for a test whose executable is not built yet), plus the library
# and, for script tests, the CLI and the reference helper.
build_for_tests() { # dir label-regex exclude-regex
  local list
  list=$(/usr/bin/python3 - "$1" "$2" "$3" <<'PY'
import os, re, subprocess, sys
build, want, skip = sys.argv[1], re.compile(sys.argv[2]), re.compile(sys.argv[3])
exes, labels = {}, {}
for dirpath, _, files in os.walk(build):
    if "CTestTestfile.cmake" not in files:
        continue
    text = open(os.path.join(dirpath, "CTestTestfile.cmake")).read()
    for m in re.finditer(r'add_test\(\[=\[(.*?)\]=\] "([^"]+)"|add_test\((\S+) "([^"]+)"', text):
        name, exe = (m.group(1), m.group(2)) if m.group(1) else (m.group(3), m.group(4))
        exes[name] = exe
    for m in re.finditer(r'set_tests_properties\((?:\[=\[(.*?)\]=\]|(\S+)) PROPERTIES .*?LABELS "([^"]*)"', text):
        labels[m.group(1) or m.group(2)] = m.group(3).split(";")
help_text = subprocess.run(["cmake", "--build", build, "--target", "help"], capture_output=True, text=True).stdout
known = set(re.findall(r"^\.\.\. (\S+)", help_text, re.M))
targets = {"rover-mdp"}
for name, exe in exes.items():
    ls = labels.get(name, [])
    if any(want.search(l) for l in ls) and not any(skip.search(l) for l in ls):
        base = os.path.basename(exe)
        if base in known:
            targets.add(base)
        elif exe.endswith("python3"):
            targets.update(t for t in ("rover-mdp-cli", "rover_reference_helper") if t in known)
print(" ".join(sorted(targets)))
PY
)
  echo "sanitize.sh: building $list"
  # shellcheck disable=SC2086
  cmake --build "$1" -j"$jobs" --target $list
}

for r in "${runs[@]}"; do
  start=$(date +%s)
  if [ "$r" = asan ]; then
    dir=$root/build-asan
    labels='^(c|fuzz-replay|hardening|cli|reference|sweep)$'
    exclude='^(python|lua|bench|statistical|generated)$'
    [ $full = 1 ] && exclude='^(python|lua|bench|generated)$'
    configure "$dir" address,undefined
  else
    dir=$root/build-tsan
    labels='^threads$'
    exclude='^(python|lua)$'
    configure "$dir" thread
  fi
  build_for_tests "$dir" "$labels" "$exclude"
  ctest --test-dir "$dir" -L "$labels" -LE "$exclude" -j"$jobs" --output-on-failure
  if [ "$r" = asan ] && [ $bindings = 1 ]; then
    preload="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libstdc++.so)"
    LD_PRELOAD="$preload" \
    ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:quarantine_size_mb=0:thread_local_quarantine_size_kb=0 \
      ctest --test-dir "$dir" -L '^(python|lua)$' -LE '^bench$' -j"$jobs" --output-on-failure
  fi
  echo "sanitize.sh: $r passed in $(( $(date +%s) - start )) s"
done
