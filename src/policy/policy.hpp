// Policies: the two-action view's threshold, tabular and user callback, the
// solver's greedy policy (either action set) and the primitive-action
// learner's tabular policy.
//
// A policy is a closed set of kinds held in a std::variant, so that the
// evaluation and learning loops dispatch once per run, not once per decision.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <variant>
#include <vector>

#include "policy/abstraction.hpp"
#include "policy/lookahead.hpp"
#include "rover-mdp/policy.h"
#include "sim/simulator.hpp"
#include "policy/solution.hpp"

namespace rover {

struct ThresholdPolicy {
    int threshold;
    Choice choose(const State &s) const { return s.importance >= threshold ? Choice::investigate : Choice::leave; }
};

struct TabularPolicy {
    Abstraction abstraction;
    std::vector<std::uint8_t> table;  // a Choice per abstract state
    Choice choose(const State &s) const { return static_cast<Choice>(table[abstraction.index(s)]); }
};

struct CallbackPolicy {
    Abstraction abstraction;
    rover_policy_fn fn;
    void *user_data;
    // Throws rover::Error(ROVER_E_CALLBACK) on a value that is not a choice.
    Choice choose(const State &s) const;
};

// The greedy policy of a solve (src/solver): it decides from the full state,
// by the cell the state lies in. A macro solution chooses on arrival; a
// primitive one chooses one of the four actions at every step, and has no
// two-action choice (choose() throws ROVER_E_INVALID_ARGUMENT).
//
// On a model variant (docs/solver.md, "The variants") it reads the belief's
// inputs (indication, failed runs, start site) from the state, and with
// K > 1 candidates it also chooses the candidate of a departure
// (candidate()): the one of largest bound on the arrival value, which the
// evaluation engine's run_episode below drives to.
//
// With `lookahead` set (rover_solver_lookahead_policy) it decides instead by
// the lookahead at the exact state (policy/lookahead.hpp); the solution
// still gives its grid and bound, and such a policy is not saved.
struct SolverPolicy {
    SolutionPtr solution;
    std::shared_ptr<const LookaheadPolicy> lookahead = nullptr;
    Choice choose(const State &s) const;
    Action act(const State &s) const;
    bool primitive() const { return solution->actions == ActionSet::primitive; }
    bool chooses_candidates() const { return solution->candidates > 1; }
    // The candidate to drive to; the caller guarantees sim.choosing().
    int candidate(const Simulator &sim) const;
};

// The greedy policy of a primitive-action learner (src/learn): a primitive
// action per abstract state and (pictures, spectrometer) local state, index
// (abstraction.index(s) * 3 + pictures) * 2 + spectrometer. It has no
// two-action choice (choose() throws ROVER_E_INVALID_ARGUMENT).
struct PrimitiveTabularPolicy {
    Abstraction abstraction;
    std::vector<std::uint8_t> table;  // an Action per learner state
    static std::size_t index(const Abstraction &a, const State &s) {
        return (a.index(s) * 3 + static_cast<std::size_t>(s.pictures)) * 2 + (s.spectrometer ? 1u : 0u);
    }
    Choice choose(const State &s) const;
    Action act(const State &s) const { return static_cast<Action>(table[index(abstraction, s)]); }
};

// The order is that of rover_policy_kind (and ROVER_POLICY_SOLVER,
// ROVER_POLICY_TABULAR_PRIMITIVE of the experimental headers).
using Policy = std::variant<ThresholdPolicy, TabularPolicy, CallbackPolicy, SolverPolicy, PrimitiveTabularPolicy>;

// The abstraction a policy depends on, if any.
const Abstraction *policy_abstraction(const Policy &p);

// Lowest importance investigated per time bin (10 when none).
std::vector<int> policy_thresholds(const Policy &p);

// The observation array of the public API.
void observe(const State &s, double *out);

}  // namespace rover
