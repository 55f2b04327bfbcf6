// The approximate value pass of the lookahead policy (policy/lookahead.hpp):
// a dynamic programme over the nodes of a (time remaining, battery) grid,
// per free storage level and local state, whose backup at each node is the
// lookahead's one-step backup with the successors interpolated in the
// nodes already computed. Not a bound: the values only guide the policy,
// whose simulated mean is the solver's lower bound (docs/solver.md, "The
// lower bound").
#pragma once

#include <cstdint>
#include <functional>

#include "policy/lookahead.hpp"
#include "sim/model.hpp"

namespace rover {

struct ApproxOptions {
    ActionSet actions = ActionSet::primitive;
    // 0: the action set's default (default_approx_steps). A step is
    // rounded to the nearest that divides the day's length (time) or the
    // capacity (battery) exactly.
    double time_step = 0.0;
    double battery_step = 0.0;
    unsigned threads = 0;
    // Called after each time slice with the fraction done; false cancels (ROVER_E_CANCELLED).
    std::function<bool(double)> progress;
};

// The default steps per action set (h, Ah), chosen by measurement (docs/solver.md).
void default_approx_steps(ActionSet actions, double *time_step, double *battery_step);

// The grid the options give; throws ROVER_E_INVALID_ARGUMENT on steps that
// are not positive and finite, a time step longer than the shortest
// duration, or a model the lookahead does not cover.
ApproxGrid approx_grid(const Model &m, const ApproxOptions &o);

std::uint64_t approx_memory_estimate(const Model &m, const ApproxOptions &o);

ApproxValuesPtr approx_values(const ModelPtr &m, const ApproxOptions &o);

}  // namespace rover
