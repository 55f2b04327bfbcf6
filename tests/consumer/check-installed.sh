#!/bin/bash
# Builds and runs programs against an installed rover-mdp the way outside
# users do, and fails on the first thing that does not work.
#
#   check-installed.sh --prefix P --libdir L --abi N --version V --source SRC --work DIR
#                      [--root R] [--cc CC] [--cmake CMAKE]
#
# The files are expected under R/P (R empty: a normal installation into P;
# R set: a tree unpacked from the .debs, where P is the prefix the files were
# built for, /usr). Used by tests/consumer (cmake --install --prefix) and
# tests/install (dpkg-deb -x).
set -euo pipefail

root="" prefix="" libdir="" abi="" version="" source="" work="" cc="${CC:-cc}" cmake="cmake"
while [ $# -gt 0 ]; do
    case "$1" in
        --root) root="$2" ;;
        --prefix) prefix="$2" ;;
        --libdir) libdir="$2" ;;
        --abi) abi="$2" ;;
        --version) version="$2" ;;
        --source) source="$2" ;;
        --work) work="$2" ;;
        --cc) cc="$2" ;;
        --cmake) cmake="$2" ;;
        *) echo "check-installed.sh: unknown argument $1" >&2; exit 2 ;;
    esac
    shift 2
done
for v in prefix libdir abi version source work; do
    if [ -z "${!v}" ]; then echo "check-installed.sh: --$v is required" >&2; exit 2; fi
done

# An absolute libdir is used as it is, a relative one is under the prefix.
case "$libdir" in
    /*) libpath="$root$libdir" ;;
    *) libpath="$root$prefix/$libdir" ;;
esac
top="$root$prefix"
example="$source/examples/c/quickstart.c"
passed=0
failed=0

ok() { echo "ok - $*"; passed=$((passed + 1)); }
fail() {
    echo "FAIL - $*" >&2
    failed=$((failed + 1))
    echo "$passed passed, $failed failed"
    exit 1
}

# quickstart prints its version line, then one line per threshold 0..10.
check_quickstart_output() {
    local out="$1" what="$2"
    grep -q "^rover-mdp $version (ABI $abi)," "$out" || fail "$what: no version line for $version (ABI $abi): $(head -1 "$out")"
    local rows
    rows=$(grep -cE '^ +([0-9]|10) +-?[0-9]+\.[0-9]+' "$out" || true)
    [ "$rows" -eq 11 ] || fail "$what: expected 11 threshold rows, got $rows"
}

# The dynamic loader must pick the library of the installation under test.
check_loaded_from() {
    local exe="$1" what="$2" ldpath="${3:-}"
    local line
    line=$(LD_LIBRARY_PATH="$ldpath" ldd "$exe" | grep "librover-mdp.so.$abi " || true)
    case "$line" in
        *"=> $libpath/librover-mdp.so.$abi "*) ;;
        *) fail "$what: librover-mdp.so.$abi resolves to '$line', not into $libpath" ;;
    esac
}

rm -rf "$work"
mkdir -p "$work"

for f in "$top/include/rover-mdp/rover.h" "$top/include/rover-mdp/version.h" \
         "$libpath/librover-mdp.so.$abi" "$libpath/librover-mdp.so" \
         "$libpath/pkgconfig/rover-mdp.pc" "$libpath/cmake/rover-mdp/rover-mdp-config.cmake"; do
    [ -e "$f" ] || fail "missing $f"
done
soname=$(readelf -d "$libpath/librover-mdp.so.$abi" | sed -n 's/.*(SONAME).*\[\(.*\)\].*/\1/p')
[ "$soname" = "librover-mdp.so.$abi" ] || fail "SONAME of the installed library is '$soname'"
ok "installed files and SONAME librover-mdp.so.$abi"

# --- pkg-config -------------------------------------------------------------
# PKG_CONFIG_LIBDIR (not _PATH) replaces the default search path, so a copy
# installed on the system cannot answer instead. Flags for /usr/include and
# /usr/lib are normally dropped as "system" paths; with a sysroot they point
# into it, so keep them.
export PKG_CONFIG_LIBDIR="$libpath/pkgconfig"
export PKG_CONFIG_PATH=""
export PKG_CONFIG_ALLOW_SYSTEM_CFLAGS=1 PKG_CONFIG_ALLOW_SYSTEM_LIBS=1
if [ -n "$root" ]; then
    export PKG_CONFIG_SYSROOT_DIR="$root"
else
    unset PKG_CONFIG_SYSROOT_DIR
fi
pc_version=$(pkg-config --modversion rover-mdp) || fail "pkg-config does not find rover-mdp in $PKG_CONFIG_LIBDIR"
[ "$pc_version" = "$version" ] || fail "pkg-config reports version $pc_version, expected $version"
cflags=$(pkg-config --cflags rover-mdp)
libs=$(pkg-config --libs rover-mdp)
case " $cflags " in *" -I$top/include "*) ;; *) fail "pkg-config --cflags is '$cflags', expected -I$top/include" ;; esac
case " $libs " in *" -L$libpath "*) ;; *) fail "pkg-config --libs is '$libs', expected -L$libpath" ;; esac
ok "pkg-config: rover-mdp $pc_version, $cflags $libs"

# shellcheck disable=SC2086 # the flags are meant to be split
"$cc" -std=c99 -Wall -Wextra -pedantic -Werror $cflags "$example" -o "$work/quickstart_pc" $libs \
    || fail "building quickstart.c with pkg-config flags"
check_loaded_from "$work/quickstart_pc" "pkg-config build" "$libpath"
LD_LIBRARY_PATH="$libpath" "$work/quickstart_pc" 200 > "$work/quickstart_pc.out" \
    || fail "quickstart (pkg-config build) exited with $?"
check_quickstart_output "$work/quickstart_pc.out" "pkg-config build"
ok "pkg-config build of examples/c/quickstart.c runs"

# A program linked statically must not need librover-mdp.so, although the
# shared library is installed beside the archive and on LD_LIBRARY_PATH.
check_no_shared_rover() {
    local exe="$1" what="$2" deps
    deps=$(LD_LIBRARY_PATH="$libpath" ldd "$exe" 2>&1 || true)
    case "$deps" in
        *librover-mdp*) fail "$what still needs librover-mdp.so: $(echo "$deps" | grep librover-mdp)" ;;
    esac
}

if [ -e "$libpath/librover-mdp.a" ]; then
    [ -e "$libpath/pkgconfig/rover-mdp-static.pc" ] || fail "librover-mdp.a is installed without rover-mdp-static.pc"
    # rover-mdp-static.pc: the archive, the rest of the program shared.
    sflags=$(pkg-config --cflags --libs rover-mdp-static) || fail "pkg-config does not find rover-mdp-static"
    # shellcheck disable=SC2086 # the flags are meant to be split
    "$cc" -std=c99 -Wall -Wextra -pedantic -Werror "$example" -o "$work/quickstart_static" $sflags \
        || fail "building quickstart.c with pkg-config --cflags --libs rover-mdp-static ($sflags)"
    check_no_shared_rover "$work/quickstart_static" "the rover-mdp-static.pc build"
    "$work/quickstart_static" 200 > "$work/quickstart_static.out" || fail "quickstart (static) exited with $?"
    check_quickstart_output "$work/quickstart_static.out" "static build"
    cmp -s "$work/quickstart_pc.out" "$work/quickstart_static.out" \
        || fail "static and shared builds print different results"
    ok "pkg-config rover-mdp-static build ($sflags) needs no librover-mdp.so and prints the same results"

    # rover-mdp.pc with --static, linked -static: a program with no shared
    # library at all (what pkg-config --static is for).
    scflags=$(pkg-config --static --cflags rover-mdp)
    slibs=$(pkg-config --static --libs rover-mdp)
    fflags="$scflags $slibs"
    # shellcheck disable=SC2086
    "$cc" -std=c99 -Wall -Wextra -pedantic -Werror $scflags "$example" -o "$work/quickstart_full_static" $slibs -static \
        > "$work/full-static.log" 2>&1 \
        || { cat "$work/full-static.log" >&2; fail "building quickstart.c with pkg-config --static --cflags --libs rover-mdp -static"; }
    check_no_shared_rover "$work/quickstart_full_static" "the pkg-config --static -static build"
    "$work/quickstart_full_static" 200 > "$work/quickstart_full_static.out" || fail "quickstart (-static) exited with $?"
    cmp -s "$work/quickstart_pc.out" "$work/quickstart_full_static.out" \
        || fail "the -static build prints different results"
    ok "pkg-config --static build linked -static ($fflags) needs no shared library and prints the same results"
fi

# --- CMake package ------------------------------------------------------------
# No LD_LIBRARY_PATH here: CMake records the imported library's directory as
# the build RPATH, so running proves the exported location is right.
"$cmake" -S "$source/tests/consumer/cmake-project" -B "$work/cmake" \
    -DCMAKE_C_COMPILER="$cc" \
    -DCMAKE_PREFIX_PATH="$top" \
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
    -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF \
    -DROVER_EXAMPLE="$example" \
    -DROVER_EXPECT_DIR="$libpath/cmake/rover-mdp" > "$work/cmake-configure.log" 2>&1 \
    || { cat "$work/cmake-configure.log" >&2; fail "configuring the find_package(rover-mdp) project"; }
"$cmake" --build "$work/cmake" > "$work/cmake-build.log" 2>&1 \
    || { cat "$work/cmake-build.log" >&2; fail "building the find_package(rover-mdp) project"; }
check_loaded_from "$work/cmake/quickstart" "CMake build"
"$work/cmake/quickstart" 200 > "$work/quickstart_cmake.out" || fail "quickstart (CMake build) exited with $?"
check_quickstart_output "$work/quickstart_cmake.out" "CMake build"
cmp -s "$work/quickstart_pc.out" "$work/quickstart_cmake.out" \
    || fail "the pkg-config and CMake builds print different results"
ok "find_package(rover-mdp CONFIG) + rover-mdp::rover-mdp build runs"
if [ -e "$libpath/librover-mdp.a" ]; then
    for t in quickstart_static quickstart_static_long; do
        [ -e "$work/cmake/$t" ] || fail "the CMake project built no $t although librover-mdp.a is installed"
        check_no_shared_rover "$work/cmake/$t" "the CMake build $t"
        "$work/cmake/$t" 200 > "$work/$t.cmake.out" || fail "$t (CMake) exited with $?"
        cmp -s "$work/quickstart_pc.out" "$work/$t.cmake.out" \
            || fail "the CMake static build $t prints different results"
    done
    ok "rover-mdp::static and rover-mdp::rover-mdp-static builds need no librover-mdp.so and print the same results"
fi

# --- doc-base ----------------------------------------------------------------------
# Installed only with the HTML reference; its paths are those of this
# installation (under R, the files' own prefix P).
docbase="$top/share/doc-base/rover-mdp-doc"
if [ -e "$docbase" ]; then
    index=$(sed -n 's/^Index: *//p' "$docbase")
    files=$(sed -n 's/^Files: *//p' "$docbase")
    case "$index" in "$prefix"/*) ;; *) fail "doc-base Index '$index' is not under the prefix $prefix" ;; esac
    [ -e "$root$index" ] || fail "doc-base Index names a missing file: $index"
    # shellcheck disable=SC2086 # Files is a glob
    set -- $root$files
    [ -e "$1" ] || fail "doc-base Files matches no file: $files"
    ok "doc-base file names $index, which is installed"
elif [ -e "$top/share/doc/rover-mdp-doc/html/index.html" ]; then
    fail "the HTML reference is installed but not registered with doc-base"
else
    echo "skip - no HTML reference installed, and no doc-base file (right)"
fi

# --- the command ----------------------------------------------------------------
if [ -e "$top/bin/rover-mdp" ]; then
    out=$(LD_LIBRARY_PATH="$libpath" "$top/bin/rover-mdp" --version) || fail "rover-mdp --version exited with $?"
    case "$out" in *"$version"*) ;; *) fail "rover-mdp --version printed '$out', not $version" ;; esac
    ok "rover-mdp --version: $out"
    if LD_LIBRARY_PATH="$libpath" "$top/bin/rover-mdp" --help | grep -qE '^ +thresholds\b'; then
        LD_LIBRARY_PATH="$libpath" "$top/bin/rover-mdp" thresholds --episodes 200 > "$work/thresholds.out" \
            || fail "rover-mdp thresholds --episodes 200 exited with $?"
        [ -s "$work/thresholds.out" ] || fail "rover-mdp thresholds printed nothing"
        ok "rover-mdp thresholds --episodes 200"
    fi
else
    echo "skip - no $top/bin/rover-mdp"
fi

# --- Python and Lua bindings ------------------------------------------------------
pydir="$top/lib/python3/dist-packages"
if [ -e "$pydir/rover_mdp/__init__.py" ]; then
    out=$(cd "$work" && PYTHONPATH="$pydir" ROVER_MDP_LIBRARY="$libpath/librover-mdp.so.$abi" \
        /usr/bin/python3 -c 'import os, rover_mdp; print(os.path.realpath(rover_mdp.__file__)); print(os.path.realpath(str(rover_mdp.library_path))); print(rover_mdp.version())') \
        || fail "import rover_mdp with /usr/bin/python3"
    mapfile -t py <<< "$out"
    [ "${py[0]}" = "$(realpath "$pydir/rover_mdp/__init__.py")" ] || fail "rover_mdp was imported from ${py[0]}"
    [ "${py[1]}" = "$(realpath "$libpath/librover-mdp.so.$abi")" ] || fail "rover_mdp loaded ${py[1]}"
    [ "${py[2]}" = "$version" ] || fail "rover_mdp.version() is ${py[2]}"
    ok "import rover_mdp (library $version from $libpath)"
    dist=$(cd "$work" && PYTHONPATH="$pydir" /usr/bin/python3 -c \
        'import importlib.metadata as m; print(m.version("rover-mdp"))') \
        || fail "importlib.metadata.version('rover-mdp') failed for the installed package"
    [ "$dist" = "$version" ] || fail "importlib.metadata.version('rover-mdp') is $dist, not $version"
    ok "importlib.metadata.version('rover-mdp'): $dist"
else
    echo "skip - no Python package in $pydir"
fi

luafile="$top/share/lua/5.1/rover_mdp.lua"
if [ -e "$luafile" ]; then
    if command -v luajit > /dev/null; then
        (cd "$work" && LUA_PATH="$top/share/lua/5.1/?.lua" ROVER_MDP_LIBRARY="$libpath/librover-mdp.so.$abi" \
            luajit -e 'local m = require("rover_mdp"); assert(type(m) == "table", "module is not a table")') \
            || fail "require('rover_mdp') with luajit"
        ok "luajit: require('rover_mdp')"
    else
        fail "$luafile is installed but luajit is missing"
    fi
else
    echo "skip - no Lua module $luafile"
fi

echo "$passed passed, $failed failed"
