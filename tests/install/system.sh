#!/bin/bash
# system.sh DEB_DIR
# Installs the packages of DEB_DIR on this machine with dpkg, uses them as a
# user would (the command, its bash completion, its manual pages, the Python
# and Lua modules), then purges them and checks that nothing they installed
# or created (byte-compiled Python files included) is left. Needs root and a
# machine with no rover-mdp package installed; otherwise it skips (exit 77).
# scripts/package.sh runs it after the unpacked-root test (tests/install/run.sh).
set -euo pipefail
debdir="$(cd "$1" && pwd)"
passed=0
ok() { echo "ok - $*"; passed=$((passed + 1)); }
fail() { echo "FAIL - $*" >&2; echo "$passed passed, 1 failed"; exit 1; }

if [ "$(id -u)" -ne 0 ]; then echo "skip: not root"; exit 77; fi
if dpkg-query -W -f '${Package} ${Status}\n' 'librover-mdp*' 'rover-mdp*' 'python3-rover-mdp' 'lua-rover-mdp' 2>/dev/null \
        | grep -q ' installed$'; then
    echo "skip: rover-mdp packages are already installed on this machine"
    exit 77
fi

debs=("$debdir"/*.deb)
pkgs=()
for deb in "${debs[@]}"; do pkgs+=("$(dpkg-deb -f "$deb" Package)"); done
cleanup() { dpkg --purge "${pkgs[@]}" > /dev/null 2>&1 || true; }
trap cleanup EXIT

# Every path the packages hold, and which of them exist already (shared
# directories such as /usr/share/man/man1): only the others must go again.
listed=$(mktemp) existed=$(mktemp)
for deb in "${debs[@]}"; do dpkg-deb -c "$deb" | awk '{ print $6 }' | sed 's|^\./|/|; s|/$||'; done \
    | grep -v '^$' | sort -u > "$listed"
while IFS= read -r path; do [ -e "$path" ] && echo "$path"; done < "$listed" > "$existed"
DEBIAN_FRONTEND=noninteractive dpkg -i "${debs[@]}" > /dev/null
ok "dpkg -i ${pkgs[*]}"

rover-mdp --version | grep -q "^rover-mdp " || fail "the installed command does not run"
rover-mdp thresholds --episodes 200 --format csv > /dev/null || fail "rover-mdp thresholds failed"
# benchmark finds the installed reference file (no --reference, no variable)
env -u ROVER_MDP_BENCHMARK_REFERENCE rover-mdp benchmark --policy threshold:3 --episodes 100 --format json \
    | grep -q '"score_low"' || fail "rover-mdp benchmark did not find the installed reference file"
man -w rover-mdp > /dev/null 2>&1 || [ -e /usr/share/man/man1/rover-mdp.1.gz ] || fail "no manual page"
for page in /usr/share/man/man1/rover-mdp*.1.gz; do
    zcat "$page" | grep -q '^\.TH ' || fail "$page is not a manual page"
done
ok "rover-mdp runs; its manual pages are installed"

completion=$(bash -c 'source /usr/share/bash-completion/completions/rover-mdp
    COMP_WORDS=(rover-mdp ""); COMP_CWORD=1; _rover_mdp; echo "${COMPREPLY[*]}"')
for sub in thresholds learn evaluate policy benchmark; do
    case " $completion " in *" $sub "*) ;; *) fail "rover-mdp <TAB> gives '$completion', without $sub" ;; esac
done
ok "rover-mdp <TAB> completes the subcommands"

# Import as root: Python may write byte-compiled files next to the modules.
if [ -x /usr/bin/python3 ]; then
    /usr/bin/python3 -c 'import rover_mdp, rover_mdp.env' || fail "import rover_mdp failed"
    ls -d /usr/lib/python3/dist-packages/rover_mdp/__pycache__ > /dev/null 2>&1 \
        || fail "postinst did not byte-compile the Python modules"
    ok "import rover_mdp (byte-compiled by postinst)"
fi
if command -v luajit > /dev/null; then
    luajit -e 'local r = require("rover_mdp"); assert(r.version())' || fail "require('rover_mdp') failed"
    ok "luajit: require('rover_mdp')"
    for m in rover_mdp_solver rover_mdp_learners rover_mdp_variants rover_mdp_benchmark; do
        luajit -e "require('$m')" || fail "require('$m') failed"
    done
    ok "luajit: require the experimental modules"
fi

trap - EXIT
dpkg --purge "${pkgs[@]}" > /dev/null
left=()
while IFS= read -r path; do
    [ -e "$path" ] || continue
    grep -qxF "$path" "$existed" && continue
    left+=("$path")
done < "$listed"
rm -f "$listed" "$existed"
for d in /usr/lib/python3/dist-packages/rover_mdp /usr/share/doc/rover-mdp-doc; do
    [ -e "$d" ] && left+=("$d")
done
[ ${#left[@]} -eq 0 ] || fail "left after dpkg --purge: ${left[*]}"
ok "dpkg --purge leaves nothing behind"
echo "$passed passed, 0 failed"
