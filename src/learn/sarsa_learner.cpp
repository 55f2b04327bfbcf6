// SARSA(lambda) (Rummery & Niranjan 1994) with replacing traces (Singh &
// Sutton 1996), undiscounted: the on-policy TD control of Sutton & Barto.
#include <cstdint>

#include "learn/learner.hpp"

namespace rover {

double Learner::episode_sarsa() {
    const unsigned na = action_count();
    const double alpha = settings.alpha, lambda = settings.lambda;
    double *qd = q.data();
    double g = 0.0;
    traces_.clear();
    std::uint32_t s = state_index(sim_.state());
    unsigned a = choose(s);
    while (true) {
        const double r = take(a);
        g += r;
        const std::uint32_t sa = na * s + a;
        count_visit(sa);
        const bool end = sim_.done();
        std::uint32_t next = 0;
        unsigned next_a = 0;
        double delta = r - qd[sa];
        if (!end) {
            next = state_index(sim_.state());
            next_a = choose(next);
            delta += qd[na * next + next_a];
        }
        // Replacing traces: the visited pair's trace is set to 1 and those of
        // the other actions of its state to 0.
        std::size_t kept = 0;
        for (std::size_t i = 0; i < traces_.size(); ++i) {
            if (traces_[i].sa / na != s) traces_[kept++] = traces_[i];
        }
        traces_.resize(kept);
        traces_.push_back({sa, 1.0});
        // Oldest first; traces that fall below the cutoff are dropped.
        kept = 0;
        for (std::size_t i = 0; i < traces_.size(); ++i) {
            Trace t = traces_[i];
            qd[t.sa] += alpha * delta * t.e;
            t.e *= lambda;
            if (t.e >= kTraceCutoff) traces_[kept++] = t;
        }
        traces_.resize(kept);
        if (end) break;
        s = next;
        a = next_a;
    }
    return g;
}

}  // namespace rover
