#!/bin/bash
# Builds the Debian packages and checks them (docs/packaging.md):
#   1. configure build-pkg/ for /usr with Debian's build flags, build;
#   2. cmake --build build-pkg --target package  ->  build-pkg/packages/*.deb;
#   3. lintian on every .deb: no error, no warning other than the ones
#      justified in docs/packaging.md;
#   4. tests/install/run.sh: unpack the .debs into a scratch root and build,
#      link and run programs against them;
#   5. scripts/abi-check.sh: the library's ABI against abi/ (the baseline).
# Usage: bash scripts/package.sh   (ROVER_PKG_BUILD_DIR, ROVER_JOBS override)
set -euo pipefail
cd "$(dirname "$0")/.."
src="$PWD"
build="${ROVER_PKG_BUILD_DIR:-build-pkg}"
jobs="${ROVER_JOBS:-2}"

step() { printf '\n== %s\n' "$*"; }

# Same input, same packages: the changelog date and file times follow the
# last commit (SOURCE_DATE_EPOCH is honoured by CMake and dpkg).
if [ -z "${SOURCE_DATE_EPOCH:-}" ]; then
    SOURCE_DATE_EPOCH=$(git -C "$src" log -1 --format=%ct 2>/dev/null || date +%s)
fi
export SOURCE_DATE_EPOCH

# Debian's own flags (hardening, -g -O2, -ffile-prefix-map=$src=.). CMake
# reads CFLAGS/CXXFLAGS/LDFLAGS but not CPPFLAGS, so that goes in front, as
# debhelper does. Build type None: these flags and nothing else.
eval "$(DEB_BUILD_MAINT_OPTIONS=hardening=+all dpkg-buildflags --export=sh)"
export CFLAGS="$CPPFLAGS $CFLAGS" CXXFLAGS="$CPPFLAGS $CXXFLAGS"

step "configure $build (prefix /usr)"
cmake -S "$src" -B "$build" \
    -DCMAKE_BUILD_TYPE=None \
    -DCMAKE_INSTALL_PREFIX=/usr \
    -DROVER_BUILD_STATIC=ON \
    -DROVER_BUILD_DOCS=ON \
    -DBUILD_TESTING=OFF
step "build"
cmake --build "$build" -j"$jobs"
# The HTML reference goes into rover-mdp-doc.
cmake --build "$build" --target docs

step "package"
rm -rf "$build/packages"
cmake --build "$build" --target package
debs=("$build"/packages/*.deb)
[ -e "${debs[0]}" ] || { echo "no .deb was produced" >&2; exit 1; }

# Multi-Arch (CPack 3.25 cannot write the field): the library and its
# development files are co-installable for several architectures (every
# file of -dev is either in the multiarch libdir or the same for every
# architecture); the command, the bindings and the documentation satisfy the
# dependencies of any architecture.
step "Multi-Arch fields"
for deb in "${debs[@]}"; do
    pkg=$(dpkg-deb -f "$deb" Package)
    case "$pkg" in
        librover-mdp[0-9]*|librover-mdp-dev) ma=same ;;
        *) ma=foreign ;;
    esac
    tree=$(mktemp -d)
    dpkg-deb -R "$deb" "$tree"
    sed -i '/^Multi-Arch:/d' "$tree/DEBIAN/control"
    sed -i "/^Architecture:/a Multi-Arch: $ma" "$tree/DEBIAN/control"
    dpkg-deb --root-owner-group -Zxz -b "$tree" "$deb" > /dev/null
    rm -rf "$tree"
    echo "$pkg: Multi-Arch: $ma"
done
for deb in "${debs[@]}"; do
    echo "--- $(basename "$deb")"
    dpkg-deb -f "$deb" Package Version Architecture Multi-Arch Depends Recommends
done

step "lintian"
# Each suppressed tag is explained in docs/packaging.md; any other warning or
# error fails.
lintian_justified=(
    maintscript-calls-ldconfig
    initial-upload-closes-no-bugs
)
lintian --fail-on error,warning --display-info --tag-display-limit 0 \
    --suppress-tags "$(IFS=,; echo "${lintian_justified[*]}")" "${debs[@]}"
echo "lintian: no errors or unjustified warnings"

step "install test"
bash "$src/tests/install/run.sh" "$build/packages"

# Installed for real and purged again (root only, on a machine without
# rover-mdp packages; ROVER_PKG_SYSTEM_TEST=0 skips it).
if [ "${ROVER_PKG_SYSTEM_TEST:-1}" != 0 ]; then
    step "system install and purge"
    rc=0
    bash "$src/tests/install/system.sh" "$build/packages" || rc=$?
    if [ "$rc" -eq 77 ]; then echo "(skipped)"; elif [ "$rc" -ne 0 ]; then exit "$rc"; fi
fi

step "ABI check"
bash "$src/scripts/abi-check.sh" "$build/src/librover-mdp.so.$(sed -n 's/^set(ROVER_ABI_VERSION \([0-9]*\)).*/\1/p' "$src/CMakeLists.txt")"
