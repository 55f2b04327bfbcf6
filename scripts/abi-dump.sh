#!/bin/bash
# abi-dump.sh LIBRARY OUTPUT.abi
# Writes the ABI of LIBRARY (from its DWARF) as abixml, as the baseline in
# abi/ is written: only the types of the public headers count, and no path or
# source location of the machine that built it is recorded, so the same
# library gives the same file anywhere. Exit 77 when LIBRARY has no debug
# information (configure with debug info: scripts/package.sh does).
set -euo pipefail
lib="$1" out="$2"
src="$(cd "$(dirname "$0")/.." && pwd)"
command -v abidw > /dev/null || { echo "abidw not found (Debian package abigail-tools)" >&2; exit 1; }
if ! readelf -S "$lib" | grep -q '\.debug_info'; then
    echo "abi-dump.sh: $lib has no DWARF (.debug_info): build with -g (RelWithDebInfo, Debug, or scripts/package.sh)" >&2
    exit 77
fi
# --exported-interfaces-only: describe the exported functions and the types
# they reach, not every C++ type of the core (megabytes of std:: and Eigen).
# Opaque handles then appear as declarations only, so their private contents
# can change freely. Hash type ids keep the file stable when unrelated
# types come and go.
abidw --no-corpus-path --no-comp-dir-path --no-show-locs --no-architecture \
      --type-id-style hash --exported-interfaces-only \
      --headers-dir "$src/include/rover-mdp" --drop-private-types --drop-undefined-syms \
      --out-file "$out" "$lib"
