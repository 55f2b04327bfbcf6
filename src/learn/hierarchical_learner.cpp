// The hierarchical weakly-coupled learner (the paper's future work, built in
// Bernstein & Zilberstein, ECP 2001): sites interact only through the
// resources, so the value of leaving a site is a function of the resources
// on arrival at the next one. A high-level value H over the (time, battery,
// storage) bins at arrival is learned by TD(0) from one arrival to the next;
// the low-level Q over the within-site states learns Q-learning's target
// inside a site and r + H(arrival) at its exit. docs/learners.md states the
// rule exactly.
#include <cstdint>

#include "learn/learner.hpp"

namespace rover {

double Learner::episode_hierarchical() {
    const unsigned na = action_count();
    const double alpha = settings.alpha;
    const double drive_energy = model()->traverse_energy_max;
    double *qd = q.data();
    double *hd = high.data();
    double g = 0.0;
    // The start of the day is the first arrival.
    std::uint32_t s = state_index(sim_.state());
    std::uint32_t h = resource_index(sim_.state());
    double site = 0.0;  // rewards since the arrival at h
    while (!sim_.done()) {
        const unsigned a = choose(s);
        // A macro decision always ends in a drive (or the day's end); a
        // primitive leave drives only when the battery allows it, otherwise
        // it is a wait at the same site (Simulator::step).
        const bool exits = actions_ == ActionSet::macro ||
                           (a == static_cast<unsigned>(Action::leave) && sim_.affordable(drive_energy));
        const double r = take(a);
        g += r;
        site += r;
        const std::uint32_t sa = na * s + a;
        count_visit(sa);
        if (sim_.done()) {
            qd[sa] += alpha * (r - qd[sa]);
            hd[h] += alpha * (site - hd[h]);
            count_high_visit(h);
            break;
        }
        const std::uint32_t next = state_index(sim_.state());
        if (exits) {
            // Both targets read H before either update of this arrival.
            const std::uint32_t arrival = resource_index(sim_.state());
            const double v = hd[arrival];
            qd[sa] += alpha * (r + v - qd[sa]);
            hd[h] += alpha * (site + v - hd[h]);
            count_high_visit(h);
            h = arrival;
            site = 0.0;
        } else {
            qd[sa] += alpha * (r + max_q(next) - qd[sa]);
        }
        s = next;
    }
    return g;
}

}  // namespace rover
