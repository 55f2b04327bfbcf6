#!/bin/bash
# check_generated.sh ROVER_MDP COMPLETION_FILE MAN_DIR
# The files made from the command's --help at build time: the bash
# completion completes what --help lists (subcommands at every level, every
# option of every subcommand, listed values, file names), and there is a
# manual page for the command and for each of its subcommands.
set -euo pipefail
cli="$1" completion="$2" mandir="$3"
passed=0 failed=0
ok() { passed=$((passed + 1)); }
bad() { echo "FAIL: $*" >&2; failed=$((failed + 1)); }

# shellcheck source=/dev/null
source "$completion"
complete_words() {  # the words COMPREPLY holds for a command line whose last word is being completed
    COMP_WORDS=("$@")
    COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
    COMPREPLY=()
    _rover_mdp
    echo " ${COMPREPLY[*]} "
}
subcommands_of() { "$cli" "$@" --help | sed -n '/^Subcommands:/,/^$/s/^  \([a-z][a-z0-9-]*\) .*/\1/p'; }
options_of() { "$cli" "$@" --help | sed -n '/^Options:/,/^$/s/^  \(-[-a-zA-Z0-9,]*\).*/\1/p' | tr ',' '\n'; }

check_level() {
    local words=("$@") got sub opt
    got=$(complete_words rover-mdp "${words[@]}" "")
    for sub in $(subcommands_of "${words[@]}"); do
        case "$got" in *" $sub "*) ok ;; *) bad "'rover-mdp ${words[*]} <TAB>' lacks $sub: $got" ;; esac
    done
    got=$(complete_words rover-mdp "${words[@]}" "-")
    for opt in $(options_of "${words[@]}"); do
        case "$got" in *" $opt "*) ok ;; *) bad "'rover-mdp ${words[*]} -<TAB>' lacks $opt" ;; esac
    done
    for sub in $(subcommands_of "${words[@]}"); do check_level "${words[@]}" "$sub"; done
}
check_level

got=$(complete_words rover-mdp le)
[ "$got" = " learn " ] && ok || bad "'rover-mdp le<TAB>' gives '$got'"
got=$(complete_words rover-mdp thresholds --format "")
[ "$got" = " table csv json " ] && ok || bad "'thresholds --format <TAB>' gives '$got'"
# The allowed values after an option that takes a name, as the command itself lists them.
expect_values() {  # expect_values "WORDS..." OPTION "VALUES"
    local words=($1) got
    got=$(complete_words rover-mdp "${words[@]}" "$2" "")
    [ "$got" = " $3 " ] && ok || bad "'rover-mdp $1 $2 <TAB>' gives '$got', expected ' $3 '"
}
expect_values "learn" --algorithm "mc mc-every q sarsa hierarchical"
expect_values "learn" --actions "macro primitive"
expect_values "learn" --shaping "solver"
expect_values "learn" --format "table json"
expect_values "solve" --actions "macro primitive"
expect_values "experiment learners" --actions "macro primitive both"
expect_values "evaluate" --format "table csv json"
got=$(complete_words rover-mdp learn --algorithm s)
[ "$got" = " sarsa " ] && ok || bad "'learn --algorithm s<TAB>' gives '$got'"
# Every option whose value is one of a list completes to exactly that list
# (the list the command prints when it refuses another value).
check_values() {
    local words=("$@") opt listed got
    for opt in $(options_of "${words[@]}"); do
        # --help last: the value is checked first, and nothing ever runs.
        listed=$({ "$cli" "${words[@]}" "$opt" @@@@@@@@ --help 2>&1 >/dev/null || true; } | sed -n "s/.*is not one of \([a-z0-9, -]*\).*/\1/p" | sed 's/, / /g; s/[ ,]*$//')
        [ -n "$listed" ] || continue
        got=$(complete_words rover-mdp "${words[@]}" "$opt" "")
        [ "$got" = " $listed " ] && ok || bad "'rover-mdp ${words[*]} $opt <TAB>' gives '$got', the command allows '$listed'"
    done
    local sub
    for sub in $(subcommands_of "${words[@]}"); do check_values "${words[@]}" "$sub"; done
}
for sub in $(subcommands_of); do check_values "$sub"; done

dir=$(mktemp -d)
touch "$dir/params-a.json" "$dir/params-b.json"
got=$(complete_words rover-mdp learn --params "$dir/params-")
for f in params-a.json params-b.json; do
    case "$got" in *" $dir/$f "*) ok ;; *) bad "'learn --params <TAB>' gives '$got', without $f" ;; esac
done
rm -rf "$dir"

[ -s "$mandir/rover-mdp.1.gz" ] && ok || bad "no $mandir/rover-mdp.1.gz"
for sub in $(subcommands_of); do
    page="$mandir/rover-mdp-$sub.1.gz"
    if [ -s "$page" ] && zcat "$page" | grep -q "^\.TH \"rover-mdp-$sub\""; then ok; else bad "no manual page $page"; fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
