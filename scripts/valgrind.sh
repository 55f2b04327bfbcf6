#!/usr/bin/env bash
# The C tests under valgrind memcheck (docs/hardening.md).
#
#   scripts/valgrind.sh [BUILD_DIR] [--full] [--no-build]
#
# BUILD_DIR is a configured, non-sanitized gcc build with tests on (default:
# build, the one scripts/test.sh makes; it is brought up to date here unless
# --no-build). Not a clang build: valgrind 3.19 (Debian 12) cannot read the
# DWARF 5 debug information of clang 14 and gives up. Every CTest test labelled c, fuzz-replay or hardening (and not
# statistical, unless --full) is run as
#
#   valgrind --leak-check=full --errors-for-leak-kinds=definite --error-exitcode=1 ...
#
# with its CTest working directory and environment. A definite leak, an
# invalid read/write or a use of uninitialised memory fails the test.
# Logs: BUILD_DIR/valgrind/<test>.log. Prints "N passed, N failed".
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build
full=0
nobuild=0
for a in "$@"; do
  case $a in
    --full) full=1 ;;
    --no-build) nobuild=1 ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) build=$(cd "$a" && pwd) ;;
  esac
done
command -v valgrind >/dev/null || { echo "valgrind.sh: valgrind is not installed (apt-get install valgrind)" >&2; exit 2; }
if grep -q 'ROVER_SANITIZE:STRING=.\+' "$build/CMakeCache.txt" 2>/dev/null; then
  echo "valgrind.sh: $build is a sanitizer build; valgrind needs a plain one" >&2
  exit 2
fi
if grep -q 'CMAKE_C_COMPILER_ID:.*=Clang\|CMAKE_C_COMPILER:.*clang' "$build/CMakeCache.txt" 2>/dev/null; then
  echo "valgrind.sh: $build is a clang build; valgrind cannot read its DWARF 5 (use a gcc build)" >&2
  exit 2
fi
[ -f "$build/CMakeCache.txt" ] || cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=ON
[ $nobuild = 1 ] || cmake --build "$build" -j"${ROVER_JOBS:-2}"

mkdir -p "$build/valgrind"
ctest --test-dir "$build" --show-only=json-v1 >"$build/valgrind/tests.json"
FULL=$full BUILD=$build exec /usr/bin/python3 - <<'EOF'
import json, os, re, subprocess, sys, time
build = os.environ["BUILD"]
full = os.environ["FULL"] == "1"
want = {"c", "fuzz-replay", "hardening"}
tests = json.load(open(os.path.join(build, "valgrind", "tests.json")))["tests"]
vg = ["valgrind", "--leak-check=full", "--errors-for-leak-kinds=definite", "--error-exitcode=1",
      "--show-leak-kinds=definite", "--num-callers=30", "--fair-sched=yes"]
passed = failed = 0
for t in tests:
    props = {p["name"]: p["value"] for p in t.get("properties", [])}
    labels = set(props.get("LABELS", []))
    if not labels & want or ("statistical" in labels and not full):
        continue
    env = dict(os.environ)
    for kv in props.get("ENVIRONMENT", []):
        k, _, v = kv.partition("=")
        env[k] = v
    cwd = props.get("WORKING_DIRECTORY", os.path.dirname(t["command"][0]))
    log = os.path.join(build, "valgrind", re.sub(r"[^A-Za-z0-9_.-]", "_", t["name"]) + ".log")
    start = time.time()
    with open(log, "w") as out:
        rc = subprocess.call(vg + ["--log-fd=1"] + t["command"], cwd=cwd, env=env, stdout=out,
                             stderr=subprocess.STDOUT, timeout=3600)
    took = time.time() - start
    summary = ""
    for line in open(log, errors="replace"):
        if "ERROR SUMMARY" in line or "definitely lost:" in line:
            summary = line.split("==", 2)[-1].strip()
    ok = rc == 0
    passed += ok
    failed += not ok
    print(f"{'ok  ' if ok else 'FAIL'} {t['name']:40s} {took:7.1f} s  {summary}", flush=True)
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
EOF
