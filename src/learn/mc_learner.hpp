// First-visit Monte Carlo control over an abstraction (the paper's learner).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "policy/abstraction.hpp"
#include "policy/policy.hpp"
#include "sim/simulator.hpp"

namespace rover {

struct LearnerSettings {
    double alpha = 0.01;
    double epsilon = 0.3;
    double initial_q = 0.0;
};

class McLearner {
public:
    using QTable = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
    using Visits = Eigen::Matrix<std::uint64_t, Eigen::Dynamic, 2, Eigen::RowMajor>;

    McLearner(ModelPtr model, const Abstraction &abstraction, std::uint64_t seed);

    // One learning episode (index episodes()) and its update; returns the episode's return.
    double learn_episode();

    void reset_q(double value);

    TabularPolicy greedy() const;

    const Abstraction &abstraction() const { return abstraction_; }
    const ModelPtr &model() const { return sim_.model_ptr(); }
    std::uint64_t seed() const { return seed_; }
    std::uint64_t episodes() const { return episodes_; }
    void set_episodes(std::uint64_t n) { episodes_ = n; }

    LearnerSettings settings;
    QTable q;
    Visits visits;

private:
    struct Decision {
        std::uint32_t sa;  // 2 * state + choice
        bool first;
        double reward;
    };

    Abstraction abstraction_;
    Simulator sim_;
    Rng explore_;
    std::uint64_t seed_;
    std::uint64_t episodes_ = 0;
    std::vector<Decision> trace_;
    std::vector<std::uint64_t> seen_;  // episode stamp (index + 1) of each (s, a)'s last first visit
};

}  // namespace rover
