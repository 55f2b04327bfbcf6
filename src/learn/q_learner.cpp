// Q-learning (Watkins 1989): one-step off-policy TD control, undiscounted.
#include <cstdint>

#include "learn/learner.hpp"

namespace rover {

double Learner::episode_q() {
    const unsigned na = action_count();
    const double alpha = settings.alpha;
    double *qd = q.data();
    double g = 0.0;
    std::uint32_t s = state_index(sim_.state());
    while (!sim_.done()) {
        const unsigned a = choose(s);
        const double r = take(a);
        g += r;
        const std::uint32_t sa = na * s + a;
        count_visit(sa);
        if (sim_.done()) {
            qd[sa] += alpha * (r - qd[sa]);
            break;
        }
        // The update comes before the next choice, which sees it.
        const std::uint32_t next = state_index(sim_.state());
        qd[sa] += alpha * (r + max_q(next) - qd[sa]);
        s = next;
    }
    return g;
}

}  // namespace rover
