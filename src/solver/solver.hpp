// A finite-horizon dynamic-programming solver of the full rover model that
// computes a certified upper bound on the optimal value and a greedy policy
// (docs/solver.md states the model of the solver and the bound's argument).
//
// Time remaining and battery are split into cells; every stored value is an
// upper bound on the true optimal value over its whole cell. The solver
// reads the immutable Model and produces a Solution (policy/solution.hpp),
// the table a solver policy decides from: it depends on the simulator and
// policy layers only.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "policy/solution.hpp"
#include "sim/model.hpp"
#include "sim/simulator.hpp"

namespace rover {

struct SolverOptions {
    ActionSet actions = ActionSet::primitive;
    // Binary fractions keep the cell edges and the 0.25 h wait exact.
    double time_step = 1.0 / 32.0;  // h
    double battery_step = 0.1;      // Ah
    unsigned threads = 0;           // 0: one per core
    std::uint64_t memory_limit = 2000000000ull;  // bytes; refused before allocation above it
    // Hidden difficulty: the failed spectrometer runs the local state counts
    // before the bound reveals the difficulty (docs/solver.md, "Hidden
    // difficulty"); more is tighter and costs 3 belief states per run.
    int belief_runs = 6;
    // Called after each time slice with the fraction done; returning false cancels (ROVER_E_CANCELLED).
    std::function<bool(double)> progress;
};

// The solver's named grids (docs/solver.md, "Presets"): standard is the
// default grid (SolverOptions' steps), fine a finer one chosen by
// measurement for a tighter bracket within minutes and about 1.4 GB.
enum class Precision { standard = 0, fine = 1 };
struct GridSteps {
    double time_step;     // h
    double battery_step;  // Ah
};
GridSteps solver_preset(ActionSet actions, Precision precision);

// The (time, battery, storage) cells of the solve's grid (its files hold a
// value per cell); validates as solver_memory_estimate does.
std::uint64_t solver_cells(const Model &m, const SolverOptions &o);

// Bytes the solve would allocate; throws ROVER_E_INVALID_ARGUMENT on steps
// that are not positive and finite, a time step longer than the shortest
// action duration, or a model the solver does not cover.
std::uint64_t solver_memory_estimate(const Model &m, const SolverOptions &o);

// Throws ROVER_E_LIMIT (with the estimate) before allocating when the
// estimate exceeds o.memory_limit, ROVER_E_CANCELLED when progress says stop.
Solution solve(const Model &m, const SolverOptions &o);

// Throws what export_mdp() would refuse before it writes anything:
// ROVER_E_INVALID_ARGUMENT (macro set, a model variant, bad steps) and
// ROVER_E_LIMIT (more than max_states cell states).
void check_export(const Model &m, const SolverOptions &o, std::uint64_t max_states);

// Receives the export's text in pieces, in order.
using ExportSink = std::function<void(const char *data, std::size_t size)>;

// The optimistic MDP whose value iteration gives exactly the primitive
// solve's values (docs/solver.md, "The exported MDP"), as sparse text
// streamed to `out` a line at a time (a first pass counts the states that
// the header names), so that its memory does not grow with the grid. The
// checks of check_export() come first; a transition whose probability or
// reward is not finite throws ROVER_E_INTERNAL before anything is written.
void export_mdp(const Model &m, const SolverOptions &o, std::uint64_t max_states, const ExportSink &out);

}  // namespace rover
