// Tabular control learners over an abstraction: the paper's first-visit
// Monte Carlo, every-visit Monte Carlo, Q-learning, SARSA(lambda) and the
// hierarchical weakly-coupled learner, over the two-action view (macro) or
// the four primitive actions. docs/learners.md states every update rule; each
// algorithm's episode is in its own file (mc_learner.cpp for both Monte Carlo
// variants, q_learner.cpp, sarsa_learner.cpp, hierarchical_learner.cpp), the
// warm start from a policy in warm_start.cpp and the potential in
// shaping.cpp; this class holds what they share: the tables, the state
// index, the exploration rule.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "policy/abstraction.hpp"
#include "policy/policy.hpp"
#include "policy/solution.hpp"
#include "sim/simulator.hpp"

namespace rover {

// Values are those of the public rover_learner_algorithm (learner.h, learners.h).
enum class Algorithm : int { mc = 0, mc_every = 1, q = 2, sarsa = 3, hierarchical = 4 };

inline constexpr int kAlgorithmCount = 5;

// The name used in files, on the command line and in docs/learners.md; nullptr for an unknown value.
const char *algorithm_name(Algorithm a);
// -1 when the name is not an algorithm's.
int algorithm_from_name(const char *name);

struct LearnerSettings {
    double alpha = 0.01;
    double epsilon = 0.3;
    double initial_q = 0.0;
    double lambda = 0.8;  // SARSA(lambda) only
};

// A trace of SARSA(lambda) below this is dropped (docs/learners.md).
inline constexpr double kTraceCutoff = 1e-4;

class Learner {
public:
    using QTable = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    using Visits = Eigen::Matrix<std::uint64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

    // The primitive action set learns over the abstraction's states times the
    // 3 x 2 (pictures, spectrometer) local states.
    Learner(ModelPtr model, const Abstraction &abstraction, std::uint64_t seed, Algorithm algorithm = Algorithm::mc,
            ActionSet actions = ActionSet::macro);

    // One learning episode (index episodes()) and its updates; returns the episode's return.
    double learn_episode();

    void reset_q(double value);

    // The constrained-to-relaxed transfer (docs/learners.md, "Warm start"):
    // sets this primitive learner's Q from the macro learner `from`, which
    // must have the same model and abstraction; this learner must not have
    // learned yet. Visit counts stay zero. Throws rover::Error otherwise.
    void warm_start(const Learner &from);

    // Warm start from a policy (warm_start.cpp; docs/learners.md, "Warm
    // start from a policy"): Q[x][a] = the mean return after the first visit
    // of (x, a) in `episodes` episodes (world stream (seed, i)) of `policy`,
    // shaped if a potential is set; unvisited pairs keep their value. This
    // learner must not have learned yet; visit counts stay zero. On a throw
    // (a mismatch, a callback's error) Q is unchanged.
    void warm_start(const Policy &policy, std::uint64_t episodes, std::uint64_t seed);

    // Potential-based shaping (shaping.cpp; docs/learners.md, "Shaping"):
    // from the next episode on, every decision's reward r becomes
    // r + (Phi(s') - Phi(s)), Phi(s) = the solution's arrival value of the
    // cell of s, Phi = 0 once the day is over. nullptr: no shaping. Throws
    // ROVER_E_MISMATCH for a solution of another model.
    void set_potential(SolutionPtr potential);
    const SolutionPtr &potential() const { return potential_; }
    // Phi(s) (a potential must be set).
    double potential_of(const State &s) const {
        return potential_->arrival_value[potential_->grid.cell(s.time, s.battery, s.storage)];
    }

    // The greedy policy of Q: a TabularPolicy (macro) or a PrimitiveTabularPolicy.
    Policy greedy() const;
    // The macro greedy table (ties to investigate); macro learners only.
    std::vector<std::uint8_t> greedy_choices() const;

    const Abstraction &abstraction() const { return abstraction_; }
    const ModelPtr &model() const { return sim_.model_ptr(); }
    std::uint64_t seed() const { return seed_; }
    std::uint64_t episodes() const { return episodes_; }
    void set_episodes(std::uint64_t n) { episodes_ = n; }
    Algorithm algorithm() const { return algorithm_; }
    ActionSet action_set() const { return actions_; }
    // Columns of Q: 2 (rover_choice) or 4 (rover_action).
    unsigned action_count() const { return actions_ == ActionSet::macro ? 2u : 4u; }
    // Rows of Q.
    std::size_t state_count() const { return static_cast<std::size_t>(q.rows()); }
    std::size_t value_count() const { return static_cast<std::size_t>(q.size()); }

    LearnerSettings settings;
    QTable q;
    Visits visits;

    // The hierarchical learner's high-level value H over the resource states
    // at site arrival (hierarchical_learner.cpp); empty for the other algorithms.
    std::vector<double> high;
    std::vector<std::uint64_t> high_visits;
    // Resource states of the abstraction: its states without difficulty and importance.
    std::size_t resource_count() const { return abstraction_.states / (10 * abstraction_.difficulty_bins); }

private:
    struct Decision {
        std::uint32_t sa;  // action_count() * state + action
        bool first;
        double reward;
    };
    // An eligibility trace of SARSA(lambda): its pair's Q value and the
    // decision (index within the episode) that set it to 1; its value is
    // trace_decay_[age], age = decisions since then (sarsa_learner.cpp).
    struct Trace {
        double *q;
        std::uint32_t born;
    };

    double episode_mc(bool every_visit);
    double episode_q();
    double episode_sarsa();
    // SARSA's tables for the current lambda (sarsa_learner.cpp), and
    // trace_decay_ made to hold lambda^0 .. lambda^age.
    void prepare_trace_decay();
    void extend_trace_decay(std::uint32_t age);
    double episode_hierarchical();
    // The (time, battery, storage) bins of s: its abstract state without difficulty and importance.
    std::uint32_t resource_index(const State &s) const {
        return static_cast<std::uint32_t>(abstraction_.index(s) / (10 * abstraction_.difficulty_bins));
    }

    std::uint32_t state_index(const State &s) const {
        auto i = static_cast<std::uint32_t>(abstraction_.index(s));
        if (actions_ == ActionSet::macro) return i;
        return (i * 3 + static_cast<std::uint32_t>(s.pictures)) * 2 + (s.spectrometer ? 1u : 0u);
    }
    unsigned greedy_action(std::uint32_t s) const;
    // The behaviour policy: one exploration draw per decision.
    unsigned choose(std::uint32_t s);
    double max_q(std::uint32_t s) const;
    double take(unsigned a) {
        const double r =
            actions_ == ActionSet::macro ? sim_.decide(static_cast<Choice>(a)) : sim_.step(static_cast<Action>(a));
        return potential_ ? shaped(r) : r;
    }
    // r + (Phi(s') - Phi(s)) for the decision just taken; moves phi_ on to s'.
    double shaped(double r) {
        const double next = sim_.done() ? 0.0 : potential_of(sim_.state());
        const double f = r + (next - phi_);
        phi_ = next;
        return f;
    }
    void count_visit(std::uint32_t sa) {
        // Saturates: a count loaded from a file may sit at the maximum.
        std::uint64_t &v = visits.data()[sa];
        if (v != UINT64_MAX) ++v;
    }
    void count_high_visit(std::uint32_t h) {
        std::uint64_t &v = high_visits[h];
        if (v != UINT64_MAX) ++v;
    }

    Abstraction abstraction_;
    Simulator sim_;
    Rng explore_;
    std::uint64_t seed_;
    std::uint64_t episodes_ = 0;
    Algorithm algorithm_;
    ActionSet actions_;
    std::vector<Decision> trace_;
    std::vector<Trace> traces_;  // SARSA's trace list, oldest first, and room after it (its size is the capacity)
    // lambda^k for k = 0, 1, ... (each the one before times lambda, as a
    // trace decays), as far as traces have lived; for trace_lambda_.
    std::vector<double> trace_decay_;
    double trace_lambda_ = -1.0;
    double trace_scratch_ = 0.0;
    // SARSA: decisions taken over all episodes, and for each state the
    // count (+ 1) at its latest decision, 0 for none: where its one trace is.
    std::uint64_t trace_clock_ = 0;
    std::vector<std::uint64_t> trace_last_;
    std::vector<std::uint64_t> seen_;  // episode stamp (index + 1) of each (s, a)'s last first visit
    SolutionPtr potential_;  // shaping's Phi; null: unshaped
    double phi_ = 0.0;       // Phi of the current decision's state (shaped runs)
};

}  // namespace rover
