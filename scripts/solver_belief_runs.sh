#!/usr/bin/env bash
# The hidden-difficulty solver's bound and greedy policy against the cap N on
# the failed spectrometer runs its local state counts (SolverOptions::
# belief_runs, docs/solver.md, "Hidden difficulty"). belief_runs is an option
# of the C++ solver only (the C options keep their layout), so this script
# compiles a small driver of solve() against the static library of build/
# (bash scripts/configure.sh; cmake --build build --target rover-mdp-static).
#
#   scripts/solver_belief_runs.sh [N ...]   (default: 1 2 3 6 12)
#
# Prints a Markdown table: per action set and N, the upper bound, the greedy
# policy's mean return (100,000 episodes, seed 1) and its standard error, at
# the default grid (1/32 h x 0.1 Ah) with the difficulty hidden, 2 threads.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
runs=("$@")
[ ${#runs[@]} -gt 0 ] || runs=(1 2 3 6 12)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/driver.cpp" <<'CPP'
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "eval/evaluate.hpp"
#include "model/params.hpp"
#include "solver/solver.hpp"

using namespace rover;

int main(int argc, char **argv) {
    Params p;
    p.set(param_index("hidden_difficulty"), 1);
    const ModelPtr m = make_model(p);
    std::printf("| actions | N | upper | lower (se) | solve (s) |\n|---|---|---|---|---|\n");
    for (ActionSet a : {ActionSet::macro, ActionSet::primitive}) {
        for (int i = 1; i < argc; ++i) {
            SolverOptions o;
            o.actions = a;
            o.threads = 2;
            o.belief_runs = std::atoi(argv[i]);
            const auto t0 = std::chrono::steady_clock::now();
            auto s = std::make_shared<const Solution>(solve(*m, o));
            const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            const Summary low = evaluate(m, Policy{SolverPolicy{s}}, 100000, 1, 2, nullptr);
            std::printf("| %s | %d | %.4f | %.3f (%.3f) | %.1f |\n", a == ActionSet::macro ? "macro" : "primitive",
                        o.belief_runs, s->upper, low.mean, low.se, secs);
        }
    }
}
CPP
"${CXX:-g++}" -O2 -std=c++17 -I"$root/src" -I"$root/include" -I"$root/build/include" "$work/driver.cpp" \
  "$root/build/src/librover-mdp.a" -lpthread -o "$work/driver"
"$work/driver" "${runs[@]}"
