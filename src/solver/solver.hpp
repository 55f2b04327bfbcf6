// A finite-horizon dynamic-programming solver of the full rover model that
// computes a certified upper bound on the optimal value and a greedy policy
// (docs/solver.md states the model of the solver and the bound's argument).
//
// Time remaining and battery are split into cells; every stored value is an
// upper bound on the true optimal value over its whole cell. The solver
// reads the immutable Model and produces a Solution; it depends on the
// simulator layer only (for the Model and the action and state types).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/model.hpp"
#include "sim/simulator.hpp"

namespace rover {

enum class ActionSet : int { macro = 0, primitive = 1 };

struct SolverOptions {
    ActionSet actions = ActionSet::primitive;
    // Binary fractions keep the cell edges and the 0.25 h wait exact.
    double time_step = 1.0 / 32.0;  // h
    double battery_step = 0.1;      // Ah
    unsigned threads = 0;           // 0: one per core
    std::uint64_t memory_limit = 2000000000ull;  // bytes; refused before allocation above it
    // Called after each time slice with the fraction done; returning false cancels (ROVER_E_CANCELLED).
    std::function<bool(double)> progress;
};

// The grid: time cell k covers time remaining (k h, min((k+1) h, L)],
// battery cell j covers [j a, min((j+1) a, capacity)) (the last one closed).
struct SolverGrid {
    double time_step, battery_step;
    int time_cells, battery_cells, storage_levels;
    int locals;  // local states per (cell, storage): 180 primitive, 30 macro (arrival decisions)

    int time_cell(double t) const;
    int battery_cell(double b) const;
    std::size_t index(int k, int j, int s) const {
        return (static_cast<std::size_t>(k) * battery_cells + j) * storage_levels + s;
    }
};

// Local state of the primitive problem: l = ((p * 2 + g) * 3 + d) * 10 + i.
inline int primitive_local(int pictures, int spectrometer, int difficulty, int importance) {
    return ((pictures * 2 + spectrometer) * 3 + difficulty) * 10 + importance;
}

struct Solution {
    ActionSet actions;
    SolverGrid grid;
    std::uint64_t model_fingerprint;
    // Primitive: the Action per (k, j, s, local); macro: the Choice on
    // arrival per (k, j, s, d * 10 + i).
    std::vector<std::uint8_t> policy;
    // Upper bound on the value at arrival at a site (before its type is
    // drawn), per (k, j, s): the weak coupling's W.
    std::vector<double> arrival_value;
    double upper;                      // the bound at the start state
    std::uint64_t memory_bytes;        // the estimate, as allocated
};

using SolutionPtr = std::shared_ptr<const Solution>;

// Bytes the solve would allocate; throws ROVER_E_INVALID_ARGUMENT on steps
// that are not positive and finite, a time step longer than the shortest
// action duration, or a model the solver does not cover.
std::uint64_t solver_memory_estimate(const Model &m, const SolverOptions &o);

// Throws ROVER_E_LIMIT (with the estimate) before allocating when the
// estimate exceeds o.memory_limit, ROVER_E_CANCELLED when progress says stop.
Solution solve(const Model &m, const SolverOptions &o);

// The optimistic MDP whose value iteration gives exactly the primitive
// solve's values (docs/solver.md, "The exported MDP"), as sparse text.
// Throws ROVER_E_LIMIT when it would have more than max_states cell states.
std::string export_mdp(const Model &m, const SolverOptions &o, std::uint64_t max_states);

}  // namespace rover
