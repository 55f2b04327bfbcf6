// The solution of a solve of the full model (src/solver produces it): the
// grid over time remaining and battery, the decision per cell and local
// state, and the bound-carrying values. It lives in the policy layer
// because a solver policy (policy.hpp) decides from it; the solver, above,
// only fills it in.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace rover {

enum class ActionSet : int { macro = 0, primitive = 1 };

// The grid: time cell k covers time remaining (k h, min((k+1) h, L)],
// battery cell j covers [j a, min((j+1) a, capacity)) (the last one closed).
struct SolverGrid {
    double time_step, battery_step;
    int time_cells, battery_cells, storage_levels;
    int locals;  // local states per (cell, storage): 180 primitive, 30 macro (arrival decisions)

    int time_cell(double t) const {
        int k = static_cast<int>(std::ceil(t / time_step)) - 1;
        return std::clamp(k, 0, time_cells - 1);
    }
    int battery_cell(double b) const {
        int j = static_cast<int>(std::floor(b / battery_step));
        return std::clamp(j, 0, battery_cells - 1);
    }
    std::size_t index(int k, int j, int s) const {
        return (static_cast<std::size_t>(k) * battery_cells + j) * storage_levels + s;
    }
    // The cell of a continuous state (free storage clamped to the levels):
    // the rule of the solver policy and of the learners' potential.
    std::size_t cell(double time, double battery, int storage) const {
        return index(time_cell(time), battery_cell(battery), std::clamp(storage, 0, storage_levels - 1));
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

}  // namespace rover
