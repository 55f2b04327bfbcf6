// Policies of the two-action view: threshold, tabular and user callback.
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
struct SolverPolicy {
    SolutionPtr solution;
    Choice choose(const State &s) const;
    Action act(const State &s) const;
    bool primitive() const { return solution->actions == ActionSet::primitive; }
};

using Policy = std::variant<ThresholdPolicy, TabularPolicy, CallbackPolicy, SolverPolicy>;

// The abstraction a policy depends on, if any.
const Abstraction *policy_abstraction(const Policy &p);

// Lowest importance investigated per time bin (10 when none).
std::vector<int> policy_thresholds(const Policy &p);

// The observation array of the public API.
void observe(const State &s, double *out);

}  // namespace rover
