#!/bin/bash
# run-consumer.sh CMAKE BUILD_DIR PREFIX <check-installed.sh arguments>
# Installs BUILD_DIR into an empty PREFIX, then runs check-installed.sh.
set -euo pipefail
cmake="$1" build="$2" prefix="$3"
shift 3
here="$(cd "$(dirname "$0")" && pwd)"

# A tmp-prefix install cannot move absolute install directories: they would
# go to the real system path, so there is nothing to test here.
for v in CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_INCLUDEDIR; do
    value=$(sed -n "s/^$v:[A-Z]*=//p" "$build/CMakeCache.txt")
    case "$value" in
        /*) echo "skip: $v is absolute ($value); consumer.pkgconfig_paths covers that case"; exit 77 ;;
    esac
done

rm -rf "$prefix"
"$cmake" --install "$build" --prefix "$prefix" > "$prefix.install.log" 2>&1 \
    || { cat "$prefix.install.log" >&2; echo "cmake --install failed" >&2; exit 1; }
exec bash "$here/check-installed.sh" "$@"
