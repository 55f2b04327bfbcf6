#include "learn/learner.hpp"

#include <algorithm>
#include <cstring>
#include <string>

#include "rover-mdp/policy.h"
#include "util/error.hpp"

namespace rover {

namespace {

constexpr const char *kNames[kAlgorithmCount] = {"mc", "mc-every", "q", "sarsa", "hierarchical"};

// Ties among the primitive actions go to the first of this order: the
// actions that gather data before those that end or idle a site, as the
// macro's ties go to investigate.
constexpr unsigned kPrimitivePreference[4] = {1, 2, 0, 3};  // picture, spectrometer, leave, wait

}  // namespace

const char *algorithm_name(Algorithm a) {
    const int i = static_cast<int>(a);
    return i >= 0 && i < kAlgorithmCount ? kNames[i] : nullptr;
}

int algorithm_from_name(const char *name) {
    for (int i = 0; i < kAlgorithmCount; ++i) {
        if (std::strcmp(name, kNames[i]) == 0) return i;
    }
    return -1;
}

Learner::Learner(ModelPtr model, const Abstraction &abstraction, std::uint64_t seed, Algorithm algorithm,
                 ActionSet actions)
    : abstraction_(abstraction), sim_(std::move(model), seed), seed_(seed), algorithm_(algorithm), actions_(actions) {
    const std::size_t rows = actions == ActionSet::macro ? abstraction_.states : abstraction_.states * 6;
    const unsigned cols = action_count();
    // The files' limit: as many values as a two-action learner at the largest abstraction.
    if (rows * cols > 2 * static_cast<std::size_t>(ROVER_MAX_ABSTRACT_STATES)) {
        fail(ROVER_E_LIMIT, "a primitive-action learner over " + std::to_string(abstraction_.states) +
                                " abstract states would have " + std::to_string(rows * cols) +
                                " Q values, over the limit of " + std::to_string(2ull * ROVER_MAX_ABSTRACT_STATES));
    }
    q = QTable::Constant(static_cast<Eigen::Index>(rows), cols, settings.initial_q);
    visits = Visits::Zero(static_cast<Eigen::Index>(rows), cols);
    seen_.assign(rows * cols, 0);
    if (algorithm == Algorithm::hierarchical) {
        high.assign(resource_count(), settings.initial_q);
        high_visits.assign(resource_count(), 0);
    }
    if (algorithm == Algorithm::sarsa) {
        trace_last_.assign(rows, 0);
        traces_.resize(256);
        trace_decay_.reserve(64);
    }
    trace_.reserve(256);
}

void Learner::reset_q(double value) {
    settings.initial_q = value;
    q.setConstant(value);
    visits.setZero();
    std::fill(seen_.begin(), seen_.end(), 0);
    episodes_ = 0;
    std::fill(high.begin(), high.end(), value);
    std::fill(high_visits.begin(), high_visits.end(), 0);
}

void Learner::warm_start(const Learner &from) {
    if (actions_ != ActionSet::primitive) {
        fail(ROVER_E_INVALID_ARGUMENT, "a warm start sets a primitive-action learner; this one has the macro actions");
    }
    if (from.actions_ != ActionSet::macro) {
        fail(ROVER_E_INVALID_ARGUMENT, "a warm start copies a macro-action learner; 'from' has the primitive actions");
    }
    if (model()->params.fingerprint() != from.model()->params.fingerprint()) {
        fail(ROVER_E_MISMATCH, "the two learners were made for different models (their fingerprints differ)");
    }
    const Abstraction &a = abstraction_, &b = from.abstraction_;
    if (!(a == b)) {
        auto bins = [](const Abstraction &x) {
            return std::to_string(x.time_bins) + " x " + std::to_string(x.battery_bins) + " x " +
                   std::to_string(x.storage_bins) + " x " + std::to_string(x.difficulty_bins);
        };
        fail(ROVER_E_MISMATCH, "the two learners have different abstractions (time x battery x storage x difficulty bins " +
                                   bins(a) + " here, " + bins(b) + " in 'from')");
    }
    if (episodes_ != 0) {
        fail(ROVER_E_INVALID_ARGUMENT, "this learner has already learned " + std::to_string(episodes_) +
                                           " episodes; warm-start a new one");
    }
    // Storage bin 0 holds storage 0 alone when one unit already moves to
    // bin 1 (index()): there a picture cannot start (it is a wait) and the
    // macro skips it.
    const bool empty_bin_exact = a.storage_bins > 1 && static_cast<std::uint64_t>(a.storage_bins) >=
                                                           static_cast<std::uint64_t>(a.storage_capacity + 1);
    const std::size_t storage_stride = 10 * a.difficulty_bins;
    for (std::size_t i = 0; i < abstraction_.states; ++i) {
        const double leave = from.q(static_cast<Eigen::Index>(i), 0);
        const double investigate = from.q(static_cast<Eigen::Index>(i), 1);
        // Strictly below both, so that the greedy table never prefers an
        // action that can gather nothing more (ties would go to picture).
        const double low = std::min(leave, investigate) - 1.0;
        const bool storage_empty = empty_bin_exact && (i / storage_stride) % a.storage_bins == 0;
        for (unsigned pictures = 0; pictures < 3; ++pictures) {
            for (unsigned spectrometer = 0; spectrometer < 2; ++spectrometer) {
                const auto x = static_cast<Eigen::Index>((i * 3 + pictures) * 2 + spectrometer);
                q(x, static_cast<Eigen::Index>(Action::leave)) = leave;
                q(x, static_cast<Eigen::Index>(Action::picture)) = pictures < 2 && !storage_empty ? investigate : low;
                q(x, static_cast<Eigen::Index>(Action::spectrometer)) = spectrometer == 0 ? investigate : low;
                q(x, static_cast<Eigen::Index>(Action::wait)) = low;
            }
        }
    }
    visits.setZero();
    std::fill(seen_.begin(), seen_.end(), 0);
}

unsigned Learner::greedy_action(std::uint32_t s) const {
    const double *row = q.data() + static_cast<std::size_t>(s) * action_count();
    if (actions_ == ActionSet::macro) return row[1] >= row[0] ? 1u : 0u;  // ties to investigate
    unsigned best = kPrimitivePreference[0];
    for (unsigned k = 1; k < 4; ++k) {
        const unsigned a = kPrimitivePreference[k];
        if (row[a] > row[best]) best = a;
    }
    return best;
}

unsigned Learner::choose(std::uint32_t s) {
    unsigned a = greedy_action(s);
    const double u = explore_.uniform();
    if (u < settings.epsilon) {
        if (actions_ == ActionSet::macro) return a ^ 1u;
        // The same draw picks one of the three other actions, in increasing
        // action order: u / epsilon is uniform on [0, 1) given u < epsilon.
        auto j = static_cast<unsigned>(u / settings.epsilon * 3.0);
        j = std::min(j, 2u);
        const unsigned other = j < a ? j : j + 1;
        return other;
    }
    return a;
}

double Learner::max_q(std::uint32_t s) const {
    const double *row = q.data() + static_cast<std::size_t>(s) * action_count();
    double m = row[0];
    for (unsigned a = 1; a < action_count(); ++a) m = std::max(m, row[a]);
    return m;
}

double Learner::learn_episode() {
    const std::uint64_t k = episodes_;
    sim_.reset(seed_, k);
    explore_.seed(seed_, k, Stream::exploration);
    if (potential_) phi_ = potential_of(sim_.state());
    double g = 0.0;
    switch (algorithm_) {
        case Algorithm::mc: g = episode_mc(false); break;
        case Algorithm::mc_every: g = episode_mc(true); break;
        case Algorithm::q: g = episode_q(); break;
        case Algorithm::sarsa: g = episode_sarsa(); break;
        case Algorithm::hierarchical: g = episode_hierarchical(); break;
    }
    episodes_ = k + 1;
    // A shaped episode's g is the shaped return: report the model's.
    return potential_ ? sim_.total_reward() : g;
}

std::vector<std::uint8_t> Learner::greedy_choices() const {
    std::vector<std::uint8_t> table(state_count());
    for (std::size_t s = 0; s < table.size(); ++s) table[s] = static_cast<std::uint8_t>(greedy_action(static_cast<std::uint32_t>(s)));
    return table;
}

Policy Learner::greedy() const {
    if (actions_ == ActionSet::macro) return TabularPolicy{abstraction_, greedy_choices()};
    return PrimitiveTabularPolicy{abstraction_, greedy_choices()};
}

}  // namespace rover
