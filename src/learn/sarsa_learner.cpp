// SARSA(lambda) (Rummery & Niranjan 1994) with replacing traces (Singh &
// Sutton 1996), undiscounted: the on-policy TD control of Sutton & Barto.
//
// docs/learners.md states the trace list as pairs with a value e that is
// multiplied by lambda after each update. Here a trace keeps the decision
// that set it to 1 instead, and its value at age k is the k-th of the
// products 1, lambda, lambda * lambda, ... (trace_decay_, each computed once
// as the one before times lambda): the same numbers as the repeated
// multiplication, so the same updates to the bit, without writing every
// trace back at every decision. The list is in order of birth, so the
// trace that falls below the cut-off is its front, and the one trace of the
// current state (replacing traces keep at most one per state) is found from
// the state's latest decision (trace_last_), not by a pass over the list.
#include <algorithm>
#include <cstdint>

#include "learn/learner.hpp"

namespace rover {

void Learner::prepare_trace_decay() {
    if (trace_lambda_ != settings.lambda || trace_decay_.empty()) {
        trace_lambda_ = settings.lambda;
        trace_decay_.assign(1, 1.0);
    }
}

void Learner::extend_trace_decay(std::uint32_t age) {
    while (trace_decay_.size() <= age) trace_decay_.push_back(trace_decay_.back() * trace_lambda_);
}

double Learner::episode_sarsa() {
    const unsigned na = action_count();
    // na is 2 or 4: a pair's state is its index shifted, not divided.
    const unsigned shift = na == 4 ? 2u : 1u;
    const double alpha = settings.alpha;
    double *qd = q.data();
    double g = 0.0;
    prepare_trace_decay();
    trace_scratch_ = 0.0;
    // traces_ is the list's storage (its size the capacity): traces_[first,
    // n) are alive, oldest first; [0, first) fell below the cut-off.
    std::size_t first = 0, n = 0;
    const std::uint64_t start = trace_clock_;
    std::uint32_t s = state_index(sim_.state());
    unsigned a = choose(s);
    // A day has at most day_length / (shortest duration) = 10^6 decisions
    // (formats.md's ranges), so the decision index fits 32 bits.
    for (std::uint32_t now = 0;; ++now) {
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
        // Step 3. Every trace falls below the cut-off at the same age, so
        // at most one leaves a decision: the oldest. The pair of state s
        // (if it is still in the list) leaves it: most often it is the
        // newest (the decision before was in s too); else the state's
        // latest decision tells whether it is still in the list, and a
        // binary search where. The tests that go either way often are
        // written without branches. Then (s, a) joins the list at age 0.
        Trace *buf = traces_.data();
        if (n > first) {
            const std::uint32_t age = now - buf[first].born;
            if (age >= trace_decay_.size()) extend_trace_decay(age);
            first += trace_decay_[age] < kTraceCutoff ? 1u : 0u;
        }
        if (first == n) {
            first = n = 0;
        } else if (first >= 64 && 2 * first >= n) {
            std::copy(buf + first, buf + n, buf);
            n -= first;
            first = 0;
        }
        const bool back = n > first && (static_cast<std::size_t>(buf[n - 1].q - qd) >> shift) == s;
        n -= back ? 1u : 0u;
        const std::uint64_t last = trace_last_[s];
        if (!back & (n > first) & (last > start + buf[first].born)) {
            const auto born = static_cast<std::uint32_t>(last - 1 - start);
            Trace *it = std::lower_bound(buf + first, buf + n, born,
                                         [](const Trace &t, std::uint32_t b) { return t.born < b; });
            std::copy(it + 1, buf + n, it);
            --n;
        }
        trace_last_[s] = start + now + 1;
        if (n + 4 > traces_.size()) {
            traces_.resize(2 * traces_.size());
            buf = traces_.data();
        }
        buf[n++] = {qd + sa, now};
        // Step 4, oldest first: Q[p] += (alpha * delta) * e[p], as written.
        // Four traces at a time: three more after the list add to a scratch
        // value instead of Q, so the loop's length (hard for the branch
        // predictor when it changes) changes only every fourth trace.
        const double step = alpha * delta;
        const double *decay = trace_decay_.data();
        for (std::size_t i = n; i < n + 3; ++i) buf[i] = {&trace_scratch_, now};
        for (std::size_t i = first; i < n; i += 4) {
            *buf[i].q += step * decay[now - buf[i].born];
            *buf[i + 1].q += step * decay[now - buf[i + 1].born];
            *buf[i + 2].q += step * decay[now - buf[i + 2].born];
            *buf[i + 3].q += step * decay[now - buf[i + 3].born];
        }
        if (end) {
            trace_clock_ = start + now + 1;
            break;
        }
        s = next;
        a = next_a;
    }
    return g;
}

}  // namespace rover
