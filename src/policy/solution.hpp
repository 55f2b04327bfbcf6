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
#include <type_traits>
#include <utility>
#include <vector>

namespace rover {

enum class ActionSet : int { macro = 0, primitive = 1 };

// An allocator whose resize() leaves new elements default-initialised (for
// bytes: not written), so that the solver's largest table is not zeroed
// serially before its parallel sweep fills every entry; the first touch of
// its pages then happens on the threads that compute them.
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    DefaultInitAllocator() = default;
    template <class U>
    DefaultInitAllocator(const DefaultInitAllocator<U> &) noexcept {}
    template <class U>
    void construct(U *p) noexcept(std::is_nothrow_default_constructible<U>::value) {
        ::new (static_cast<void *>(p)) U;
    }
    template <class U, class... Args>
    void construct(U *p, Args &&...args) {
        ::new (static_cast<void *>(p)) U(std::forward<Args>(args)...);
    }
};

using PolicyTable = std::vector<std::uint8_t, DefaultInitAllocator<std::uint8_t>>;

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

// The same with `beliefs` belief states in place of the 3 difficulties
// (hidden difficulty: docs/solver.md, "Hidden difficulty").
inline int primitive_local(int pictures, int spectrometer, int belief, int importance, int beliefs) {
    return ((pictures * 2 + spectrometer) * beliefs + belief) * 10 + importance;
}

struct Solution {
    ActionSet actions;
    SolverGrid grid;
    std::uint64_t model_fingerprint;
    // Primitive: the Action per (k, j, s, local); macro: the Choice on
    // arrival per (k, j, s, d * 10 + i).
    PolicyTable policy;
    // Upper bound on the value at arrival at a site (before its type is
    // drawn), per (k, j, s): the weak coupling's W.
    std::vector<double> arrival_value;
    double upper;                      // the bound at the start state
    std::uint64_t memory_bytes;        // the estimate, as allocated

    // The model variant solved (docs/solver.md, "The variants"); the
    // defaults are the base model, whose solutions carry nothing more.
    int candidates = 1;      // candidate_sites K
    double importance_correlation = 0.0;  // candidate_importance_correlation rho
    bool hidden = false;     // hidden_difficulty
    double indication_accuracy = 0.0;  // difficulty_indication_accuracy (hidden only)
    // Hidden difficulty: the failed spectrometer runs the local state
    // counts (0 .. belief_runs - 1); the belief states per (p, g, i) are
    // 3 x belief_runs (indication, runs) plus 3 with the difficulty known.
    int belief_runs = 0;
    int beliefs = 3;         // belief states per (p, g, i): 3 observed difficulties, or the above
    // K > 1 or rho > 0: the upper bound on the arrival value per (k, j, s) and type
    // t = a * 10 + i (a the difficulty, or with the difficulty hidden the
    // indication), in float: only the greedy policy's choice of candidate
    // reads it, never the bound.
    std::vector<float> type_value;

    // The belief index of a site with indication (or difficulty) x, n
    // failed runs and, for the start site, the difficulty known.
    int belief_index(int x, std::uint32_t failed, bool known) const {
        if (!hidden) return x;
        if (known) return 3 * belief_runs + x;
        const int n = static_cast<int>(std::min<std::uint32_t>(failed, static_cast<std::uint32_t>(belief_runs - 1)));
        return x * belief_runs + n;
    }
};

using SolutionPtr = std::shared_ptr<const Solution>;

}  // namespace rover
