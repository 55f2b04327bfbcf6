#include "learn/mc_learner.hpp"

#include <cstdint>

namespace rover {

McLearner::McLearner(ModelPtr model, const Abstraction &abstraction, std::uint64_t seed)
    : abstraction_(abstraction), sim_(std::move(model), seed), seed_(seed) {
    q = QTable::Constant(static_cast<Eigen::Index>(abstraction_.states), 2, settings.initial_q);
    visits = Visits::Zero(static_cast<Eigen::Index>(abstraction_.states), 2);
    seen_.assign(abstraction_.states * 2, 0);
    trace_.reserve(256);
}

void McLearner::reset_q(double value) {
    settings.initial_q = value;
    q.setConstant(value);
    visits.setZero();
    std::fill(seen_.begin(), seen_.end(), 0);
    episodes_ = 0;
}

double McLearner::learn_episode() {
    const std::uint64_t k = episodes_;
    const std::uint64_t stamp = k + 1;
    sim_.reset(seed_, k);
    explore_.seed(seed_, k, Stream::exploration);
    trace_.clear();
    double *qd = q.data();
    while (!sim_.done()) {
        const auto s = static_cast<std::uint32_t>(abstraction_.index(sim_.state()));
        // Greedy with ties to investigate; exploring takes the other choice.
        unsigned a = qd[2 * s + 1] >= qd[2 * s] ? 1u : 0u;
        if (explore_.uniform() < settings.epsilon) a ^= 1u;
        const double r = sim_.decide(static_cast<Choice>(a));
        const std::uint32_t sa = 2 * s + a;
        const bool first = seen_[sa] != stamp;
        seen_[sa] = stamp;
        trace_.push_back({sa, first, r});
    }
    // Returns from each decision to the end, accumulated backwards.
    const double alpha = settings.alpha;
    std::uint64_t *vd = visits.data();
    double g = 0.0;
    for (auto it = trace_.rbegin(); it != trace_.rend(); ++it) {
        g += it->reward;
        if (it->first) {
            qd[it->sa] = (1.0 - alpha) * qd[it->sa] + alpha * g;
            // Saturates: a count loaded from a file may sit at the maximum.
            if (vd[it->sa] != UINT64_MAX) ++vd[it->sa];
        }
    }
    episodes_ = k + 1;
    return g;
}

TabularPolicy McLearner::greedy() const {
    TabularPolicy p{abstraction_, std::vector<std::uint8_t>(abstraction_.states)};
    for (std::size_t s = 0; s < abstraction_.states; ++s) {
        p.table[s] = q(static_cast<Eigen::Index>(s), 1) >= q(static_cast<Eigen::Index>(s), 0) ? 1 : 0;
    }
    return p;
}

}  // namespace rover
