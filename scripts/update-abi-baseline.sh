#!/bin/bash
# update-abi-baseline.sh [LIBRARY]
# Rewrites abi/librover-mdp.so.<ABI major>.abi from LIBRARY, or, without an
# argument, from a scratch build made with the flags of scripts/package.sh.
# Run it (and commit the result) when a release adds functions, or together
# with an ABI-major bump (docs/abi.md). It never runs in CI.
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
abi=$(sed -n 's/^set(ROVER_ABI_VERSION \([0-9]*\)).*/\1/p' "$src/CMakeLists.txt")
[ -n "$abi" ] || { echo "ROVER_ABI_VERSION not found in CMakeLists.txt" >&2; exit 1; }

if [ $# -ge 1 ]; then
    lib="$1"
else
    build=$(mktemp -d /tmp/rover-abi-build.XXXXXX)
    trap 'rm -rf "$build"' EXIT
    eval "$(DEB_BUILD_MAINT_OPTIONS=hardening=+all dpkg-buildflags --export=sh)"
    export CFLAGS="$CPPFLAGS $CFLAGS" CXXFLAGS="$CPPFLAGS $CXXFLAGS"
    cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=None -DBUILD_TESTING=OFF -DROVER_BUILD_CLI=OFF \
        -DROVER_BUILD_DOCS=OFF > "$build/configure.log"
    cmake --build "$build" --target rover-mdp -j"${ROVER_JOBS:-2}"
    lib="$build/src/librover-mdp.so.$abi"
fi

soname=$(readelf -d "$lib" | sed -n 's/.*(SONAME).*\[\(.*\)\].*/\1/p')
if [ "$soname" != "librover-mdp.so.$abi" ]; then
    echo "$lib has SONAME '$soname', but ROVER_ABI_VERSION is $abi" >&2
    exit 1
fi
mkdir -p "$src/abi"
out="$src/abi/$soname.abi"
old=""
[ -e "$out" ] && old=$(mktemp) && cp "$out" "$old"
bash "$src/scripts/abi-dump.sh" "$lib" "$out"
if [ -n "$old" ]; then
    echo "Changes against the previous baseline:"
    abidiff "$old" "$out" || true
    rm -f "$old"
fi
echo "wrote $out; commit it together with the change that needed it."
