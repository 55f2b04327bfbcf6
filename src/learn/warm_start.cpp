// Warm start from a policy: first-visit Monte Carlo evaluation of the policy
// (docs/learners.md, "Warm start from a policy"). The learner's own Q update
// rules are not used: Q is set to the plain mean of the first-visit returns.
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "learn/learner.hpp"
#include "rover-mdp/common.h"
#include "util/error.hpp"

namespace rover {

namespace {

// Policies that decide one of the four actions at every step, with no
// leave/investigate choice.
bool decides_primitive(const Policy &p) {
    if (std::holds_alternative<PrimitiveTabularPolicy>(p)) return true;
    const auto *s = std::get_if<SolverPolicy>(&p);
    return s && s->primitive();
}

}  // namespace

void Learner::warm_start(const Policy &policy, std::uint64_t episodes, std::uint64_t seed) {
    if (episodes_ != 0) {
        fail(ROVER_E_INVALID_ARGUMENT, "this learner has already learned " + std::to_string(episodes_) +
                                           " episodes; warm-start a new one");
    }
    if (episodes == 0) fail(ROVER_E_INVALID_ARGUMENT, "episodes = 0: a warm start needs at least one episode");
    const bool primitive_policy = decides_primitive(policy);
    if (actions_ == ActionSet::macro && primitive_policy) {
        fail(ROVER_E_MISMATCH, "the policy decides primitive actions at every step; a macro-action learner needs a "
                               "policy that chooses leave or investigate on arrival");
    }
    const unsigned na = action_count();
    const std::size_t n = value_count();
    std::vector<double> sum(n, 0.0);
    std::vector<std::uint64_t> count(n, 0), stamp(n, 0);
    const std::uint64_t max_runs = static_cast<std::uint64_t>(sim_.model().max_spectrometer_runs);
    const double spectrometer_energy = sim_.model().spectrometer_energy;
    const double drive_energy = sim_.model().traverse_energy_max;

    std::visit(
        [&](const auto &pol) {
            using P = std::decay_t<decltype(pol)>;
            for (std::uint64_t e = 0; e < episodes; ++e) {
                sim_.reset(seed, e);
                if (potential_) phi_ = potential_of(sim_.state());
                trace_.clear();
                auto act = [&](unsigned a) {
                    const std::uint32_t sa = na * state_index(sim_.state()) + a;
                    const double r = take(a);
                    const bool first = stamp[sa] != e + 1;
                    stamp[sa] = e + 1;
                    trace_.push_back({sa, first, r});
                };
                bool stepped = false;
                if constexpr (std::is_same_v<P, PrimitiveTabularPolicy> || std::is_same_v<P, SolverPolicy>) {
                    if (primitive_policy) {
                        while (!sim_.done()) act(static_cast<unsigned>(pol.act(sim_.state())));
                        stepped = true;
                    }
                }
                if (stepped) {
                    // a primitive policy's own steps, above
                } else if (actions_ == ActionSet::macro) {
                    while (!sim_.done()) act(static_cast<unsigned>(pol.choose(sim_.state())));
                } else {
                    // A two-action policy over the primitive actions: it
                    // chooses on arrival and the macro's steps carry the
                    // choice out, as Simulator::decide() takes them.
                    while (!sim_.done()) {
                        if (pol.choose(sim_.state()) == Choice::investigate) {
                            while (!sim_.done() && sim_.state().pictures < 2 && sim_.state().storage > 0) {
                                act(static_cast<unsigned>(Action::picture));
                            }
                            std::uint64_t runs = 0;
                            while (!sim_.done() && !sim_.state().spectrometer && (max_runs == 0 || runs < max_runs)) {
                                if (sim_.affordable(spectrometer_energy)) ++runs;
                                act(static_cast<unsigned>(Action::spectrometer));
                            }
                        }
                        while (!sim_.done()) {
                            const bool drives = sim_.affordable(drive_energy);
                            act(static_cast<unsigned>(Action::leave));
                            if (drives) break;
                        }
                    }
                }
                double g = 0.0;
                for (auto it = trace_.rbegin(); it != trace_.rend(); ++it) {
                    g += it->reward;
                    if (it->first) {
                        sum[it->sa] += g;
                        ++count[it->sa];
                    }
                }
            }
        },
        policy);
    double *qd = q.data();
    for (std::size_t i = 0; i < n; ++i) {
        if (count[i] != 0) qd[i] = sum[i] / static_cast<double>(count[i]);
    }
    visits.setZero();
    std::fill(seen_.begin(), seen_.end(), 0);
}

}  // namespace rover
