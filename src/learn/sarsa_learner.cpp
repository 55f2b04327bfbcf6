// SARSA(lambda) (Rummery & Niranjan 1994) with replacing traces (Singh &
// Sutton 1996), undiscounted: the on-policy TD control of Sutton & Barto.
#include <cstdint>

#include "learn/learner.hpp"

namespace rover {

double Learner::episode_sarsa() {
    const unsigned na = action_count();
    // na is 2 or 4: a pair's state is its index shifted, not divided.
    const unsigned shift = na == 4 ? 2u : 1u;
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
        // Steps 3 and 4 of docs/learners.md in one pass over the list,
        // oldest first: the pairs of state s leave it (replacing traces);
        // every other pair is updated, decays and leaves below the cut-off;
        // then (s, a), the newest, with e = 1. The same updates in the same
        // order as two passes would make (alpha * delta * e is (alpha *
        // delta) * e, as written), so the values are the same to the bit.
        const double step = alpha * delta;
        std::size_t kept = 0;
        for (std::size_t i = 0, n = traces_.size(); i < n; ++i) {
            Trace t = traces_[i];
            if ((t.sa >> shift) == s) continue;
            qd[t.sa] += step * t.e;
            t.e *= lambda;
            if (t.e >= kTraceCutoff) traces_[kept++] = t;
        }
        traces_.resize(kept);
        qd[sa] += step * 1.0;
        const double e = 1.0 * lambda;
        if (e >= kTraceCutoff) traces_.push_back({sa, e});
        if (end) break;
        s = next;
        a = next_a;
    }
    return g;
}

}  // namespace rover
