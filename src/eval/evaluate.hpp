// The evaluation engine: a policy over many episodes, in parallel, with
// results that do not depend on the number of threads.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>

#include "policy/policy.hpp"
#include "sim/simulator.hpp"

namespace rover {

// Running moments (Welford), combined in a fixed order (Chan et al.).
struct Moments {
    std::uint64_t n = 0;
    double mean = 0.0, m2 = 0.0, min = INFINITY, max = -INFINITY;

    void add(double x) {
        ++n;
        double d = x - mean;
        mean += d / static_cast<double>(n);
        m2 += d * (x - mean);
        if (x < min) min = x;
        if (x > max) max = x;
    }
    void merge(const Moments &o);
};

struct Summary {
    std::uint64_t episodes;
    double mean, sd, se, min, max;
};

Summary summarize(const Moments &m);

template <class Pol>
double run_episode(Simulator &sim, const Pol &policy, std::uint64_t seed, std::uint64_t episode) {
    sim.reset(seed, episode);
    while (!sim.done()) sim.decide(policy.choose(sim.state()));
    return sim.total_reward();
}

// A solver policy of a model with K > 1 candidates also chooses the
// candidate of each departure (SolverPolicy::candidate); every other policy
// drives to the default candidate. A leave that cannot start is depart()'s wait.
inline void solver_leave_step(Simulator &sim, const SolverPolicy &policy) {
    double r;
    if (sim.depart(&r)) sim.drive_to(policy.candidate(sim));
}

// A primitive solver policy steps the four actions; a macro one decides on arrival.
inline double run_episode(Simulator &sim, const SolverPolicy &policy, std::uint64_t seed, std::uint64_t episode) {
    sim.reset(seed, episode);
    if (policy.chooses_candidates()) {
        const double drive = sim.model().traverse_energy_max;
        while (!sim.done()) {
            if (policy.primitive()) {
                const Action a = policy.act(sim.state());
                if (a == Action::leave) solver_leave_step(sim, policy);
                else sim.step(a);
                continue;
            }
            if (policy.choose(sim.state()) == Choice::investigate) sim.investigate();
            // The two-action view's leave (Simulator::leave), to the chosen candidate.
            while (!sim.done()) {
                const bool drives = sim.affordable(drive);
                solver_leave_step(sim, policy);
                if (drives) break;
            }
        }
        return sim.total_reward();
    }
    if (policy.primitive()) {
        while (!sim.done()) sim.step(policy.act(sim.state()));
    } else {
        while (!sim.done()) sim.decide(policy.choose(sim.state()));
    }
    return sim.total_reward();
}

inline double run_episode(Simulator &sim, const PrimitiveTabularPolicy &policy, std::uint64_t seed,
                          std::uint64_t episode) {
    sim.reset(seed, episode);
    while (!sim.done()) sim.step(policy.act(sim.state()));
    return sim.total_reward();
}

// Checks that the policy's abstraction fits the model (ROVER_E_MISMATCH).
void check_fits(const Model &m, const Policy &p);

// Told the episodes done after each block of an evaluation, one call at a
// time, from whichever thread finished the block; returning false stops the
// evaluation with ROVER_E_CANCELLED. The blocks, and so the result, are
// those of an evaluation without it.
using EvalProgress = std::function<bool(std::uint64_t done, std::uint64_t total)>;

// Episodes (seed, first..first+episodes-1); returns[i] receives episode
// first + i if not null. The caller checks that the range does not wrap.
Summary evaluate(const ModelPtr &model, const Policy &policy, std::uint64_t episodes, std::uint64_t seed,
                 unsigned threads, double *returns, std::uint64_t first = 0, const EvalProgress *progress = nullptr);

// Both policies on the same episodes (common random numbers): the summaries
// of A, of B and of the per-episode differences A - B. A's and B's equal
// those of evaluate() on the same episodes, bit for bit.
struct PairedSummary {
    Summary a, b, difference;
};
PairedSummary evaluate_paired(const ModelPtr &model, const Policy &a, const Policy &b, std::uint64_t episodes,
                              std::uint64_t seed, unsigned threads, std::uint64_t first = 0);

}  // namespace rover
