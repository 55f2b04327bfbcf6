// Monte Carlo control: the paper's first-visit rule and the every-visit one.
#include <cstdint>

#include "learn/learner.hpp"

namespace rover {

double Learner::episode_mc(bool every_visit) {
    const std::uint64_t stamp = episodes_ + 1;
    const unsigned na = action_count();
    trace_.clear();
    while (!sim_.done()) {
        const std::uint32_t s = state_index(sim_.state());
        const unsigned a = choose(s);
        const double r = take(a);
        const std::uint32_t sa = na * s + a;
        const bool first = seen_[sa] != stamp;
        seen_[sa] = stamp;
        trace_.push_back({sa, first, r});
    }
    // Returns from each decision to the end, accumulated backwards; the
    // updates are applied in that backward order.
    const double alpha = settings.alpha;
    double *qd = q.data();
    double g = 0.0;
    for (auto it = trace_.rbegin(); it != trace_.rend(); ++it) {
        g += it->reward;
        if (every_visit || it->first) {
            qd[it->sa] = (1.0 - alpha) * qd[it->sa] + alpha * g;
            count_visit(it->sa);
        }
    }
    return g;
}

}  // namespace rover
