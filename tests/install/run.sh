#!/bin/bash
# run.sh DEB_DIR [WORK_DIR]
# Install test of the Debian packages in DEB_DIR (from
# `cmake --build <build> --target package`): checks the control fields that
# tie the packages together, unpacks every .deb with dpkg-deb -x into a
# scratch root, then builds and runs programs against that root with
# tests/consumer/check-installed.sh (pkg-config with PKG_CONFIG_SYSROOT_DIR,
# an outside CMake project with find_package(rover-mdp), the installed
# command, `import rover_mdp`, the Lua module). Nothing is installed on the
# machine itself.
set -euo pipefail
debdir="$(cd "$1" && pwd)"
src="$(cd "$(dirname "$0")/../.." && pwd)"
work="${2:-$(mktemp -d /tmp/rover-install-test.XXXXXX)}"
if [ $# -lt 2 ]; then trap 'rm -rf "$work"' EXIT; fi

passed=0
ok() { echo "ok - $*"; passed=$((passed + 1)); }
fail() { echo "FAIL - $*" >&2; echo "$passed passed, 1 failed"; exit 1; }

abi=$(sed -n 's/^set(ROVER_ABI_VERSION \([0-9]*\)).*/\1/p' "$src/CMakeLists.txt")
version=$(sed -n '/^project(rover-mdp/,/)/s/^ *VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
[ -n "$abi" ] && [ -n "$version" ] || fail "cannot read the version from CMakeLists.txt"
multiarch=$(dpkg-architecture -qDEB_HOST_MULTIARCH)

runtime="librover-mdp$abi" dev="librover-mdp-dev"
deb_of() { ls "$debdir/$1"_*.deb 2>/dev/null | head -1; }
field() { dpkg-deb -f "$1" "$2"; }

rt_deb=$(deb_of "$runtime")
dev_deb=$(deb_of "$dev")
[ -n "$rt_deb" ] || fail "no $runtime package in $debdir"
[ -n "$dev_deb" ] || fail "no $dev package in $debdir"
debver=$(field "$rt_deb" Version)
case "$debver" in "$version"-*) ;; *) fail "$runtime has version $debver, expected $version-<revision>" ;; esac
ok "$runtime $debver"

# -dev must pin the exact runtime version: its .so link and headers are only
# right for that build of the library.
field "$dev_deb" Depends | tr ',' '\n' | grep -qx " *$runtime (= $debver) *" \
    || fail "$dev Depends '$(field "$dev_deb" Depends)' lacks '$runtime (= $debver)'"
ok "$dev depends on $runtime (= $debver)"

# Every package's contents, by path; what each must and must not hold.
contents() { dpkg-deb -c "$1" | awk '{ print $6 }' | sed 's|^\./|/|'; }
# grep reads the whole list: with -q it would stop at the first match, and
# the SIGPIPE of a long listing would fail the pipeline (pipefail).
has() { contents "$1" | grep -x "$2" > /dev/null || fail "$(basename "$1") does not contain $2"; }
lacks() { if contents "$1" | grep -E "$2" > /dev/null; then fail "$(basename "$1") must not contain $2"; fi; }
# Debian's multiarch directory when the build was configured for /usr
# (scripts/package.sh); whatever GNUInstallDirs chose otherwise.
libdir=$(contents "$rt_deb" | sed -n "s|^\(.*\)/librover-mdp\.so\.$abi\$|\1|p" | head -1)
[ -n "$libdir" ] || fail "$runtime holds no librover-mdp.so.$abi"
[ "$libdir" = "/usr/lib/$multiarch" ] || echo "note - library directory is $libdir, not /usr/lib/$multiarch"
has "$rt_deb" "$libdir/librover-mdp.so.$version"
has "$rt_deb" "$libdir/librover-mdp.so.$abi"
lacks "$rt_deb" '\.so$|/include/|\.pc$|\.cmake$'
has "$dev_deb" "$libdir/librover-mdp.so"
has "$dev_deb" "/usr/include/rover-mdp/rover.h"
has "$dev_deb" "/usr/include/rover-mdp/version.h"
has "$dev_deb" "$libdir/pkgconfig/rover-mdp.pc"
has "$dev_deb" "$libdir/cmake/rover-mdp/rover-mdp-config.cmake"
has "$dev_deb" "$libdir/cmake/rover-mdp/rover-mdp-config-version.cmake"
lacks "$dev_deb" "\.so\.$abi"
for deb in "$debdir"/*.deb; do
    pkg=$(field "$deb" Package)
    has "$deb" "/usr/share/doc/$pkg/copyright"
    has "$deb" "/usr/share/doc/$pkg/changelog.Debian.gz"
    has "$deb" "/usr/share/doc/$pkg/changelog.gz"
    case "$pkg" in
        "$runtime"|"$dev") want=same ;;
        *) want=foreign ;;
    esac
    [ "$(field "$deb" Multi-Arch)" = "$want" ] || fail "$pkg: Multi-Arch '$(field "$deb" Multi-Arch)', expected $want"
    field "$deb" Maintainer | grep -qv 'example\.\(org\|invalid\|com\)' || fail "$pkg: placeholder Maintainer"
    if field "$deb" Homepage | grep -q 'example\.'; then fail "$pkg: placeholder Homepage"; fi
done
ok "package contents (runtime, dev; copyright, changelogs, Multi-Arch and a real maintainer in each)"

# The runtime package registers the library with the ldconfig trigger and
# says which package provides librover-mdp.so.N (shlibs).
ctl="$work/control"
rm -rf "$ctl" && mkdir -p "$ctl"
dpkg-deb -e "$rt_deb" "$ctl"
grep -qx 'activate-noawait ldconfig' "$ctl/triggers" || fail "$runtime has no ldconfig trigger"
grep -q "^librover-mdp $abi $runtime" "$ctl/shlibs" || fail "$runtime shlibs: $(cat "$ctl/shlibs" 2>/dev/null)"
ok "$runtime: shlibs and ldconfig trigger"

cli_deb=$(deb_of rover-mdp)
if [ -n "$cli_deb" ]; then
    field "$cli_deb" Depends | tr ',' '\n' | grep -qx " *$runtime (= $debver) *" \
        || fail "rover-mdp Depends '$(field "$cli_deb" Depends)' lacks '$runtime (= $debver)'"
    has "$cli_deb" /usr/bin/rover-mdp
    has "$cli_deb" /usr/share/man/man1/rover-mdp.1.gz
    has "$cli_deb" /usr/share/bash-completion/completions/rover-mdp
    # A manual page for every subcommand the installed command lists.
    mantmp="$work/man"
    rm -rf "$mantmp" && mkdir -p "$mantmp"
    dpkg-deb -x "$cli_deb" "$mantmp"
    dpkg-deb -x "$rt_deb" "$mantmp"
    subs=$(LD_LIBRARY_PATH="$mantmp$libdir" "$mantmp/usr/bin/rover-mdp" --help \
        | sed -n '/^Subcommands:/,/^$/s/^  \([a-z][a-z0-9-]*\) .*/\1/p')
    [ -n "$subs" ] || fail "cannot list the subcommands of the packaged rover-mdp"
    for sub in $subs; do has "$cli_deb" "/usr/share/man/man1/rover-mdp-$sub.1.gz"; done
    ok "rover-mdp package: command, depends on $runtime (= $debver), man pages for $(echo $subs | wc -w) subcommands, bash completion"
fi

doc_deb=$(deb_of rover-mdp-doc)
if [ -n "$doc_deb" ]; then
    has "$doc_deb" /usr/share/doc/rover-mdp-doc/html/index.html
    has "$doc_deb" /usr/share/doc-base/rover-mdp-doc
    has "$doc_deb" /usr/share/doc/rover-mdp-doc/model.md
    has "$doc_deb" /usr/share/doc/rover-mdp-doc/cli.md
    has "$doc_deb" /usr/share/doc/rover-mdp-doc/README.md
    ok "rover-mdp-doc: the HTML reference and the pages of docs/"
fi

# The packaged static library carries no debug information.
if contents "$dev_deb" | grep -qx "$libdir/librover-mdp.a"; then
    statmp="$work/static"
    rm -rf "$statmp" && mkdir -p "$statmp"
    dpkg-deb -x "$dev_deb" "$statmp"
    if objdump -h "$statmp$libdir/librover-mdp.a" | grep -q '\.debug_info'; then
        fail "librover-mdp.a in $dev is not stripped of its debug information"
    fi
    ok "$dev: librover-mdp.a stripped"
    has "$dev_deb" "$libdir/pkgconfig/rover-mdp-static.pc"
fi

# The MPI sweep runner, in its own package when MPI was found (docs/sweep.md):
# the rover-mdp package must not need MPI.
mpi_deb=$(deb_of rover-mdp-sweep-mpi)
if [ -n "$mpi_deb" ]; then
    field "$mpi_deb" Depends | tr ',' '\n' | grep -qx " *$runtime (= $debver) *" \
        || fail "rover-mdp-sweep-mpi Depends '$(field "$mpi_deb" Depends)' lacks '$runtime (= $debver)'"
    field "$mpi_deb" Depends | grep -q "openmpi-bin" || fail "rover-mdp-sweep-mpi does not depend on openmpi-bin"
    has "$mpi_deb" /usr/bin/rover-mdp-sweep-mpi
    has "$mpi_deb" /usr/share/man/man1/rover-mdp-sweep-mpi.1.gz
    ok "rover-mdp-sweep-mpi package: binary, manual page, depends on $runtime (= $debver) and openmpi-bin"
fi
if [ -n "$cli_deb" ]; then
    if field "$cli_deb" Depends | grep -qi "mpi"; then fail "rover-mdp depends on MPI: $(field "$cli_deb" Depends)"; fi
    has "$cli_deb" /usr/share/rover-mdp/sweep_plot.py
    has "$cli_deb" /usr/share/rover-mdp/experiment_plot.py
    has "$cli_deb" /usr/share/rover-mdp/benchmark_reference.json
fi

root="$work/root"
rm -rf "$root" && mkdir -p "$root"
for deb in "$debdir"/*.deb; do
    dpkg-deb -x "$deb" "$root"
done
ok "unpacked $(ls "$debdir"/*.deb | wc -l) packages into $root"
echo "control and contents checks: $passed ok"

exec bash "$src/tests/consumer/check-installed.sh" \
    --root "$root" --prefix /usr --libdir "${libdir#/usr/}" \
    --abi "$abi" --version "$version" --source "$src" --work "$work/consumer"
