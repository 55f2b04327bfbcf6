#!/bin/bash
# abi-check.sh LIBRARY
# Compares the ABI of LIBRARY with the committed baseline
# abi/librover-mdp.so.<ABI major>.abi (docs/abi.md). Additions (new
# functions) are reported and accepted; any change to an existing function or
# public type, and any removal, fails. Exit 77 when LIBRARY has no debug info.
set -euo pipefail
lib="$1"
src="$(cd "$(dirname "$0")/.." && pwd)"
command -v abidiff > /dev/null || { echo "abidiff not found (Debian package abigail-tools)" >&2; exit 1; }

soname=$(readelf -d "$lib" | sed -n 's/.*(SONAME).*\[\(.*\)\].*/\1/p')
[ -n "$soname" ] || { echo "abi-check.sh: $lib has no SONAME" >&2; exit 1; }
baseline="$src/abi/$soname.abi"
if [ ! -e "$baseline" ]; then
    echo "abi-check.sh: no baseline $baseline for SONAME $soname." >&2
    echo "After an ABI-major bump, write it with: bash scripts/update-abi-baseline.sh (docs/abi.md)" >&2
    exit 1
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rc=0
bash "$src/scripts/abi-dump.sh" "$lib" "$work/current.abi" || rc=$?
[ "$rc" -eq 0 ] || exit "$rc"

# abidiff's exit status is a bit mask: 1 error, 2 usage error, 4 the ABIs
# differ, 8 an incompatible change (such as a removed function). Run once
# without additions: then "differ" can only mean an existing interface
# changed. The full report, additions included, is printed either way.
strict=0
suppr=(--suppressions "$src/abi/rover-mdp.abignore")
abidiff "${suppr[@]}" --no-added-syms "$baseline" "$work/current.abi" > "$work/strict.txt" 2>&1 || strict=$?
full=0
abidiff "${suppr[@]}" "$baseline" "$work/current.abi" > "$work/full.txt" 2>&1 || full=$?
cat "$work/full.txt"

if [ $((strict & 3)) -ne 0 ] || [ $((full & 3)) -ne 0 ]; then
    echo "abi-check.sh: abidiff failed (status $strict / $full)" >&2
    exit 1
fi
if [ $((strict & 12)) -ne 0 ]; then
    echo "abi-check.sh: INCOMPATIBLE: the ABI of $soname changed against $baseline (abidiff status $strict)." >&2
    echo "Within an ABI major only additions are allowed (docs/abi.md). Undo the change, or bump" >&2
    echo "ROVER_ABI_VERSION and the release major and run scripts/update-abi-baseline.sh." >&2
    exit 1
fi
if [ $((full & 4)) -ne 0 ]; then
    echo "abi-check.sh: $soname is compatible with $baseline; it adds interfaces (listed above)."
    echo "Refresh the baseline with scripts/update-abi-baseline.sh when the release is made."
else
    echo "abi-check.sh: $soname matches $baseline."
fi
